"""``unitachand_multihead_mlp``: a shared MLP trunk and one head per action dimension (ObjectLocating).

Appendix C table: tactile only -> 2-DoF end-effector (X, Y) chunk of 64, hidden [512, 256], batch 32,
lr 1e-3. Each head maps the trunk's 256 features to that coordinate's whole chunk.
"""

from dataclasses import dataclass, field

from lerobot.configs import PreTrainedConfig

from .tactile_config import TactilePolicyConfig


@PreTrainedConfig.register_subclass("unitachand_multihead_mlp")
@dataclass
class MultiHeadMLPConfig(TactilePolicyConfig):
    chunk_size: int = 64
    n_action_steps: int = 64
    hidden_dims: list[int] = field(default_factory=lambda: [512, 256])
    use_state: bool = False
