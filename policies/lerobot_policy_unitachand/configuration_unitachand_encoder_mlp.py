"""``unitachand_encoder_mlp``: a tactile encoder MLP and a policy MLP (CompliantControl).

Appendix C table: tactile only, hidden 256, chunk 1, batch 32, lr 1e-3. The table gives output dim 3 while
the task table and text give (dX, dY); the action width is taken from the dataset, and our CompliantControl
data and env use the 2-D (dX, dY) of the task definition. Encoder: D_tac -> 256 -> 256 embedding;
policy: 256 (+ proprio) -> 256 -> chunk x action.
"""

from dataclasses import dataclass

from lerobot.configs import PreTrainedConfig

from .tactile_config import TactilePolicyConfig


@PreTrainedConfig.register_subclass("unitachand_encoder_mlp")
@dataclass
class EncoderMLPConfig(TactilePolicyConfig):
    chunk_size: int = 1
    n_action_steps: int = 1
    hidden_dim: int = 256
    use_state: bool = False
