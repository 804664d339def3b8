"""What every UniTacHand policy shares: dataset binding, the tactile and proprioception inputs, the action
queue over a predicted chunk, and the masked chunk loss.

Subclasses build their network after ``super().__init__`` and implement ``predict(batch) -> (B, chunk, A)``
(normalised actions) and ``forward``.
"""

import contextvars
from collections import deque

import torch
import torch.nn.functional as F  # noqa: N812
from lerobot.policies.pretrained import PreTrainedPolicy
from lerobot.utils.constants import OBS_STATE
from torch import Tensor

from lerobot_unitachand.processor.tactile_domains import TACTILE_KEY
from lerobot_unitachand.processor.tactile_encoder import TactileLatent

from .tactile_config import TactilePolicyConfig

# Set while from_pretrained builds a policy: its weights then come from model.safetensors, so files named in
# the config (backbone weights, encoder folder) are not read and need not exist on this machine.
_LOADING_CHECKPOINT = contextvars.ContextVar("unitachand_loading_checkpoint", default=False)


def loading_checkpoint() -> bool:
    return _LOADING_CHECKPOINT.get()


class TactilePolicy(PreTrainedPolicy):
    config_class = TactilePolicyConfig
    name = "unitachand_tactile_base"  # not registered; each subclass names its own type

    def __init__(self, config: TactilePolicyConfig, dataset_meta=None, **kwargs):
        super().__init__(config)
        if dataset_meta is not None:
            config.bind_dataset(dataset_meta)
        config.validate_features()
        self.config = config
        self.tactile_latent = None
        if config.tactile_representation == "unitachand" and config.encoder_trainable:
            self.tactile_latent = TactileLatent(config.encoder_spec)
            if not loading_checkpoint():
                self.tactile_latent.load_weights(config.encoder_path)
        self.reset()

    @classmethod
    def from_pretrained(cls, *args, **kwargs):
        token = _LOADING_CHECKPOINT.set(True)
        try:
            return super().from_pretrained(*args, **kwargs)
        finally:
            _LOADING_CHECKPOINT.reset(token)

    # -- inputs -------------------------------------------------------------------------------------------
    def tactile(self, batch: dict[str, Tensor]) -> Tensor | None:
        """(B, D) tactile representation; a trainable encoder turns its packed inputs into z here."""
        if self.config.tactile_representation == "none":
            return None
        x = batch[TACTILE_KEY]
        return self.tactile_latent.forward_packed(x) if self.tactile_latent is not None else x

    @property
    def tactile_features(self) -> int:
        """Width of :meth:`tactile`'s output (0 without tactile input)."""
        if self.config.tactile_representation == "none":
            return 0
        if self.tactile_latent is not None:
            return self.tactile_latent.latent_dim
        return self.config.input_features[TACTILE_KEY].shape[0]

    def proprio(self, batch: dict[str, Tensor]) -> Tensor | None:
        if not self.config.use_state:
            return None
        state = batch[OBS_STATE]
        return state[:, self.config.state_indices] if self.config.state_indices is not None else state

    def vector_inputs(self, batch: dict[str, Tensor]) -> Tensor:
        """Tactile and proprioception side by side, for the MLP policies."""
        return torch.cat([x for x in (self.tactile(batch), self.proprio(batch)) if x is not None], dim=1)

    # -- acting -------------------------------------------------------------------------------------------
    def predict(self, batch: dict[str, Tensor]) -> Tensor:
        raise NotImplementedError

    def reset(self):
        self._queue = deque(maxlen=self.config.n_action_steps)

    @torch.no_grad()
    def predict_action_chunk(self, batch: dict[str, Tensor], **kwargs) -> Tensor:
        self.eval()
        return self.predict(batch)

    @torch.no_grad()
    def select_action(self, batch: dict[str, Tensor], **kwargs) -> Tensor:
        """Run the network when the queue of the last chunk's first ``n_action_steps`` actions is empty."""
        self.eval()
        if not self._queue:
            self._queue.extend(self.predict_action_chunk(batch)[:, : self.config.n_action_steps].transpose(0, 1))
        return self._queue.popleft()

    def get_optim_params(self) -> list:
        return [p for p in self.parameters() if p.requires_grad]


def chunk_loss(pred: Tensor, target: Tensor, is_pad: Tensor | None) -> Tensor:
    """L1 over the (B, chunk, A) actions, ignoring steps past the episode end (``action_is_pad``)."""
    err = F.l1_loss(pred, target, reduction="none")
    if is_pad is None:
        return err.mean()
    valid = ~is_pad.unsqueeze(-1)
    return (err * valid).sum() / (valid.sum() * err.shape[-1]).clamp_min(1)
