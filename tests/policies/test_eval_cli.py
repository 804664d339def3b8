"""lerobot-eval of policies trained on human data, on the simulated robot task envs (zero-shot transfer).

The env types ``unitachand_<task>`` (``--env.domain=human|robot``) come with the plugin, registered by
``lerobot_unitachand.sim.tasks.registration``; the test skips while a type is not registered.
"""

import json

import pytest

import lerobot_policy_unitachand  # noqa: F401  (registers policies and task envs, as LeRobot's discovery does)
from lerobot_cli import checkpoint, run, train
from policy_data import write_task_dataset

IMAGE_SIZE = 64


def env_features(env_type: str) -> dict:
    from lerobot.envs.configs import EnvConfig

    assert env_type in EnvConfig.get_known_choices(), f"env type {env_type!r} is not registered (lerobot_unitachand.sim.tasks)"
    return EnvConfig.get_choice_class(env_type)(image_size=IMAGE_SIZE).features


@pytest.mark.parametrize("env_type, policy", [
    ("unitachand_softhard", ["--policy.type=unitachand_gumbel_mlp", "--policy.tactile_representation=uv",
                             "--policy.hidden_dim=32"]),
    pytest.param("unitachand_oneshot", ["--policy.type=unitachand_act", "--policy.tactile_representation=patchmatch"],
                 marks=pytest.mark.slow),
])
def test_lerobot_eval_on_the_robot_env_after_training_on_human_data(paired_dataset, tmp_path, env_type, policy):
    features = env_features(env_type)
    cameras = {k.split("/", 1)[1]: {"shape": tuple(f.shape), "dtype": "image"} for k, f in features.items()
               if k.startswith("pixels/")}
    data = write_task_dataset(tmp_path / "human", paired_dataset, "human", n=2, cameras=cameras or None,
                              action_dim=features["action"].shape[0], state_dim=features["agent_pos"].shape[0])
    train(data, tmp_path / "train", *policy)
    run("lerobot-eval", f"--policy.path={checkpoint(tmp_path / 'train')}", "--policy.device=cpu", f"--env.type={env_type}",
        "--env.domain=robot", f"--env.image_size={IMAGE_SIZE}", "--eval.n_episodes=1", "--eval.batch_size=1",
        "--eval.use_async_envs=false", f"--output_dir={tmp_path / 'eval'}")
    info = json.loads((tmp_path / "eval" / "eval_info.json").read_text())
    assert info["overall"]["n_episodes"] == 1 and 0.0 <= info["overall"]["pc_success"] <= 100.0
