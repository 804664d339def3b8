"""``unitachand_multihead_mlp``: see the configuration module."""

import torch
from lerobot.utils.constants import ACTION
from torch import nn

from lerobot_unitachand.alignment.layers import mlp

from .configuration_unitachand_multihead_mlp import MultiHeadMLPConfig
from .tactile_policy import TactilePolicy, chunk_loss


class MultiHeadMLPPolicy(TactilePolicy):
    config_class = MultiHeadMLPConfig
    name = "unitachand_multihead_mlp"

    def __init__(self, config: MultiHeadMLPConfig, **kwargs):
        super().__init__(config, **kwargs)
        self.trunk = nn.Sequential(mlp(self.tactile_features + config.state_dim, config.hidden_dims), nn.ReLU())
        self.heads = nn.ModuleList(nn.Linear(config.hidden_dims[-1], config.chunk_size) for _ in range(config.action_dim))

    def predict(self, batch):
        h = self.trunk(self.vector_inputs(batch))
        return torch.stack([head(h) for head in self.heads], dim=-1)  # (B, chunk, A)

    def forward(self, batch):
        loss = chunk_loss(self.predict(batch), batch[ACTION], batch.get("action_is_pad"))
        return loss, {"l1_loss": loss.item()}
