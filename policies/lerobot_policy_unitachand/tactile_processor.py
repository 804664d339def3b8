"""The pre/post-processor pipelines of every UniTacHand policy type.

LeRobot's default scaffold (Rename -> Batch -> Device -> Normalize | Unnormalize -> Device(cpu); its step
names are what ``lerobot-train --policy.path`` and ``lerobot-eval`` override) with the tactile steps before
the normalizer: they read raw device readings, as the encoders were trained on, and ``observation.tactile``
has no dataset stats, so the normalizer passes it through.
"""

from lerobot.processor import make_default_policy_processor_steps, make_policy_processor_pipelines

from lerobot_unitachand.processor import StateSplitStep, tactile_steps

from .tactile_config import TactilePolicyConfig


def make_tactile_pre_post_processors(config: TactilePolicyConfig, dataset_stats=None):
    s = make_default_policy_processor_steps(config, dataset_stats)
    tactile = tactile_steps(config)
    if tactile and config.tactile_source == "state":
        tactile = [StateSplitStep(indices=config.state_split or {}), *tactile]
    return make_policy_processor_pipelines(
        input_steps=[s.rename_observations, s.add_batch_dim, s.to_device, *tactile, s.normalize],
        output_steps=[s.unnormalize, s.to_cpu],
    )
