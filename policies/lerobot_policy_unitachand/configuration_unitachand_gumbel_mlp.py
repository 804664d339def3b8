"""``unitachand_gumbel_mlp``: MLP experts chosen by a Gumbel-softmax router (SoftHardPickPlace).

Appendix C table: tactile + 3-DoF end-effector position -> 3-DoF end-effector chunk of 16, hidden 512,
batch 20, lr 1e-3. The router picks one of ``n_experts`` (default 2: soft and hard objects go to different
baskets, so the trajectories are two modes) with a straight-through hard Gumbel-softmax in training and an
argmax at inference; each expert is an MLP of two hidden layers.
"""

from dataclasses import dataclass

from lerobot.configs import PreTrainedConfig

from .tactile_config import TactilePolicyConfig


@PreTrainedConfig.register_subclass("unitachand_gumbel_mlp")
@dataclass
class GumbelMLPConfig(TactilePolicyConfig):
    chunk_size: int = 16
    n_action_steps: int = 16
    hidden_dim: int = 512
    n_experts: int = 2
    gumbel_tau: float = 1.0

    def __post_init__(self):
        super().__post_init__()
        if self.n_experts < 1 or self.gumbel_tau <= 0:
            raise ValueError(f"n_experts >= 1 and gumbel_tau > 0 expected, got {self.n_experts} and {self.gumbel_tau}")
