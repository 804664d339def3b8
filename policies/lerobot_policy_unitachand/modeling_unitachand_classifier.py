"""``unitachand_classifier``: see the configuration module."""

import torch.nn.functional as F  # noqa: N812
from lerobot.utils.constants import ACTION

from lerobot_unitachand.alignment.layers import mlp

from .configuration_unitachand_classifier import TactileClassifierConfig
from .tactile_policy import TactilePolicy


class TactileClassifierPolicy(TactilePolicy):
    config_class = TactileClassifierConfig
    name = "unitachand_classifier"

    def __init__(self, config: TactileClassifierConfig, **kwargs):
        super().__init__(config, **kwargs)
        self.net = mlp(self.tactile_features + config.state_dim, [*config.hidden_dims, config.n_classes])

    def predict(self, batch):
        return self.net(self.vector_inputs(batch)).softmax(-1).unsqueeze(1)  # (B, 1, n_classes) probabilities

    def forward(self, batch):
        logits = self.net(self.vector_inputs(batch))
        target = batch[ACTION][:, 0].argmax(-1)
        loss = F.cross_entropy(logits, target)
        return loss, {"ce_loss": loss.item(), "accuracy": (logits.argmax(-1) == target).float().mean().item()}
