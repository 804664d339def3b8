"""Batch augmentation (paper §3.2, A.3), vectorised over the batch.

Paired interpolation: a convex combination of two paired frames is again a valid pair, so frame i is mixed
with a partner j (a random permutation of the batch) — tactile fields of both domains with one λ1, poses of
both domains with one λ2, λ ~ U(0, 1) per sample — either on the whole frame or only on the indices of a
random non-empty subset of fingers (``finger_groups``; tactile and pose of those fingers together). Indices
left alone keep sample i's values bit for bit.

Corruption (Gaussian noise, sensor dropout = reading 0) touches only the encoders' tactile inputs, never the
reconstruction targets and never the poses. Noise is not clipped, so it stays zero-mean on the many idle
(zero) taxels.
"""

from functools import partial

import torch

from lerobot_unitachand.alignment.config import AugConfig
from lerobot_unitachand.alignment.data import FINGERS, AlignStructure, check_indices

TACTILE_FIELDS = ("glove", "robot", "uv_human", "uv_robot", "uvmap_human", "uvmap_robot")  # mixed with λ1
POSE_FIELDS = ("human_pose", "robot_pose")  # mixed with λ2
INPUT_TACTILE_FIELDS = ("glove", "robot", "uvmap_human", "uvmap_robot")  # what the encoders read
_GROUP_KEY = {"glove": "glove", "human_pose": "human_pose", "robot": "robot", "robot_pose": "robot_pose",
              "uv_human": "uv", "uv_robot": "uv", "uvmap_human": "uvmap", "uvmap_robot": "uvmap"}


class PairAugmenter:
    """``interpolate`` then ``corrupt``; ``uvmap_size`` is S when the batches carry (B, S, S) UV images."""

    def __init__(self, cfg: AugConfig, structure: AlignStructure, uvmap_size: int | None = None):
        self.cfg = cfg
        self.dims = structure.dims(uvmap_size)
        self.fingers = [f for f in FINGERS if f in structure.finger_groups]
        self.finger_masks: dict[str, torch.Tensor] = {}  # field -> (n_fingers, F) float indicator
        if cfg.p_interp_fingers > 0:
            if not self.fingers:
                raise ValueError("AugConfig.p_interp_fingers > 0 needs AlignStructure.finger_groups (got none)")
            for name, size in self.dims.items():
                key = _GROUP_KEY[name]
                ind = torch.zeros(len(self.fingers), size)
                for k, finger in enumerate(self.fingers):
                    where = f"AlignStructure.finger_groups[{finger!r}][{key!r}]"
                    if key not in structure.finger_groups[finger]:
                        raise ValueError(f"{where} is missing, needed to interpolate {name} per finger")
                    check_indices(where, structure.finger_groups[finger][key], size, allow_empty=True)
                    ind[k, structure.finger_groups[finger][key]] = 1.0
                self.finger_masks[name] = ind

    def __call__(self, batch: dict[str, torch.Tensor], generator: torch.Generator | None = None):
        """(mixed batch = clean targets, corrupted copy = encoder inputs)."""
        mixed = self.interpolate(batch, generator)
        return mixed, self.corrupt(mixed, generator)

    def interpolate(self, batch: dict[str, torch.Tensor], generator: torch.Generator | None = None) -> dict[str, torch.Tensor]:
        cfg = self.cfg
        if cfg.p_interp_full == 0 and cfg.p_interp_fingers == 0:
            return dict(batch)
        first = next(iter(batch.values()))
        b, device = first.shape[0], first.device
        rand = partial(torch.rand, generator=generator, device=device)
        u = rand(b)
        full = u < cfg.p_interp_full
        by_finger = ~full & (u < cfg.p_interp_full + cfg.p_interp_fingers)
        partner = torch.randperm(b, generator=generator, device=device)
        mixed = (full | by_finger).float()
        # per-sample share 1 - λ taken from the partner (uniform, as λ is); 0 keeps sample i
        share = {"tactile": rand(b) * mixed, "pose": rand(b) * mixed}
        chosen = None  # (B, n_fingers) 0/1, non-zero only for finger-subset samples
        if self.fingers and by_finger.any():
            chosen = rand(b, len(self.fingers)) < cfg.finger_prob
            always = torch.randint(len(self.fingers), (b,), generator=generator, device=device)  # non-empty subset
            chosen[torch.arange(b, device=device), always] = True
            chosen = (chosen & by_finger[:, None]).float()
        out = dict(batch)
        for name, x in batch.items():
            if name not in TACTILE_FIELDS and name not in POSE_FIELDS:
                continue
            flat = x.flatten(1)
            coef = share["tactile" if name in TACTILE_FIELDS else "pose"][:, None]
            if chosen is not None:  # which indices each sample mixes: all (full) or its fingers' (subset)
                coef = (chosen @ self.finger_masks[name].to(device) + full[:, None]).clamp_(max=1.0) * coef
            out[name] = torch.addcmul(flat, coef, flat.index_select(0, partner) - flat).view_as(x)
        return out

    def corrupt(self, batch: dict[str, torch.Tensor], generator: torch.Generator | None = None) -> dict[str, torch.Tensor]:
        cfg = self.cfg
        out = dict(batch)
        for name in INPUT_TACTILE_FIELDS:
            if name not in batch:
                continue
            x = batch[name]
            per_sample = (x.shape[0],) + (1,) * (x.dim() - 1)
            rand = partial(torch.rand, generator=generator, device=x.device)
            if cfg.p_noise > 0 and cfg.noise_std > 0:
                noise = torch.randn(x.shape, generator=generator, device=x.device) * cfg.noise_std
                x = x + noise * (rand(per_sample) < cfg.p_noise)
            if cfg.p_dropout > 0 and cfg.dropout_rate > 0:
                dead = (rand(x.shape) < cfg.dropout_rate) & (rand(per_sample) < cfg.p_dropout)
                x = x.masked_fill(dead, 0.0)
            out[name] = x
        return out
