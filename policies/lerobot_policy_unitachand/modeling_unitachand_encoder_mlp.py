"""``unitachand_encoder_mlp``: see the configuration module."""

import torch
from lerobot.utils.constants import ACTION
from torch import nn

from lerobot_unitachand.alignment.layers import mlp

from .configuration_unitachand_encoder_mlp import EncoderMLPConfig
from .tactile_policy import TactilePolicy, chunk_loss


class EncoderMLPPolicy(TactilePolicy):
    config_class = EncoderMLPConfig
    name = "unitachand_encoder_mlp"

    def __init__(self, config: EncoderMLPConfig, **kwargs):
        super().__init__(config, **kwargs)
        h = config.hidden_dim
        self.tactile_encoder = nn.Sequential(mlp(self.tactile_features, [h, h]), nn.ReLU())
        self.head = mlp(h + config.state_dim, [h, config.chunk_size * config.action_dim])

    def predict(self, batch):
        parts = [self.tactile_encoder(self.tactile(batch)), self.proprio(batch)]
        out = self.head(torch.cat([p for p in parts if p is not None], dim=1))
        return out.view(len(out), self.config.chunk_size, self.config.action_dim)

    def forward(self, batch):
        loss = chunk_loss(self.predict(batch), batch[ACTION], batch.get("action_is_pad"))
        return loss, {"l1_loss": loss.item()}
