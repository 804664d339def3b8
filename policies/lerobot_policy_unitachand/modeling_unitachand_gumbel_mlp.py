"""``unitachand_gumbel_mlp``: see the configuration module."""

import torch
import torch.nn.functional as F  # noqa: N812
from lerobot.utils.constants import ACTION
from torch import Tensor, nn

from lerobot_unitachand.alignment.layers import mlp

from .configuration_unitachand_gumbel_mlp import GumbelMLPConfig
from .tactile_policy import TactilePolicy, chunk_loss


class GumbelMLPPolicy(TactilePolicy):
    config_class = GumbelMLPConfig
    name = "unitachand_gumbel_mlp"

    def __init__(self, config: GumbelMLPConfig, **kwargs):
        super().__init__(config, **kwargs)
        in_dim, h = self.tactile_features + config.state_dim, config.hidden_dim
        out_dim = config.chunk_size * config.action_dim
        self.router = mlp(in_dim, [h, config.n_experts])
        self.experts = nn.ModuleList(mlp(in_dim, [h, h, out_dim]) for _ in range(config.n_experts))

    def _routed(self, batch: dict[str, Tensor]) -> tuple[Tensor, Tensor]:
        x = self.vector_inputs(batch)
        logits = self.router(x)
        if self.training:
            weights = F.gumbel_softmax(logits, tau=self.config.gumbel_tau, hard=True)
        else:
            weights = F.one_hot(logits.argmax(1), self.config.n_experts).to(x.dtype)
        out = (weights.unsqueeze(-1) * torch.stack([e(x) for e in self.experts], 1)).sum(1)
        return out.view(len(x), self.config.chunk_size, self.config.action_dim), weights

    def predict(self, batch):
        return self._routed(batch)[0]

    def forward(self, batch):
        actions, weights = self._routed(batch)
        loss = chunk_loss(actions, batch[ACTION], batch.get("action_is_pad"))
        return loss, {"l1_loss": loss.item(), "expert0_share": weights[:, 0].mean().item()}
