"""The configuration every UniTacHand policy shares: which tactile representation it reads, and the checks of
the training dataset that must fail before training starts rather than in the first batch.

The dataset-derived fields (``projection``, ``projection_fingerprint``, ``encoder_spec``, ``state_split``,
``state_indices``) are filled by :meth:`TactilePolicyConfig.bind_dataset` when ``lerobot-train`` builds the
policy, and travel in ``config.json``: evaluation, fine-tuning and resuming check against them.
"""

import logging
from dataclasses import dataclass, field
from pathlib import Path

from lerobot.configs import FeatureType, NormalizationMode, PolicyFeature, PreTrainedConfig
from lerobot.optim import AdamWConfig
from lerobot.utils.constants import ACTION, OBS_STATE

from lerobot_unitachand.datasets.meta import META_FILE, portable_projection_config
from lerobot_unitachand.processor.representations import (REPRESENTATIONS, required_keys, resolved_encoder_spec,
                                                          tactile_dim)
from lerobot_unitachand.processor.state_split import KEYPOINTS, POSE, state_split_plan
from lerobot_unitachand.processor.tactile_domains import RAW_KEYS, TACTILE_KEY
from lerobot_unitachand.processor.tactile_encoder import check_encoder_projection
from lerobot_unitachand.tactile.canonical import ProjectionConfig, get_projector

log = logging.getLogger(__name__)
TACTILE_SOURCES = ("keys", "state")


@dataclass
class TactilePolicyConfig(PreTrainedConfig):
    """Base of the UniTacHand policy configs (not registered itself)."""

    chunk_size: int = 16
    n_action_steps: int = 16
    normalization_mapping: dict[str, NormalizationMode] = field(default_factory=lambda: {
        "VISUAL": NormalizationMode.MEAN_STD, "STATE": NormalizationMode.MEAN_STD, "ACTION": NormalizationMode.MEAN_STD})

    # Tactile input (see lerobot_unitachand.processor.representations): none | raw | patchmatch | uv | unitachand
    tactile_representation: str = "uv"
    raw_domain: str = "inspire"  # the one domain of `raw`: "inspire" (1062) or "glove" (137)
    encoder_path: str | None = None  # `unitachand`: encoder folder from `unitachand align train`
    encoder_trainable: bool = False  # `unitachand`: fine-tune the encoder with the policy (else frozen)
    # "keys": tactile/pose in their own dataset keys; "state": named entries of observation.state (stock
    # lerobot-record data, names as in lerobot_unitachand.datasets.convert.default_name_map)
    tactile_source: str = "keys"
    use_state: bool = True  # proprioception (observation.state, minus tactile entries) as an input

    # Filled from the training dataset by bind_dataset (kept in config.json).
    projection: dict = field(default_factory=dict)
    projection_fingerprint: str | None = None
    encoder_spec: dict | None = None
    state_split: dict[str, list[int]] | None = None
    state_indices: list[int] | None = None

    optimizer_lr: float = 1e-3
    optimizer_weight_decay: float = 0.0

    requires_tactile = True  # class attributes, not config: whether the policy can run without tactile input
    uses_images = False

    def __post_init__(self):
        super().__post_init__()
        for name, choices in (("tactile_representation", REPRESENTATIONS), ("raw_domain", tuple(RAW_KEYS)),
                              ("tactile_source", TACTILE_SOURCES)):
            if getattr(self, name) not in choices:
                raise ValueError(f"{name}: expected one of {list(choices)}, got {getattr(self, name)!r}")
        if self.requires_tactile and self.tactile_representation == "none":
            raise ValueError(f"tactile_representation: the {self.type} policy reads tactile input, got 'none'")
        if self.n_obs_steps != 1:
            raise ValueError(f"n_obs_steps: expected 1 (single-frame policies), got {self.n_obs_steps}")
        if not 1 <= self.n_action_steps <= self.chunk_size:
            raise ValueError(f"n_action_steps: expected 1 <= n_action_steps <= chunk_size = {self.chunk_size}, "
                             f"got {self.n_action_steps}")

    # -- training preset and delta indices ----------------------------------------------------------------
    def get_optimizer_preset(self) -> AdamWConfig:
        return AdamWConfig(lr=self.optimizer_lr, weight_decay=self.optimizer_weight_decay)

    def get_scheduler_preset(self) -> None:
        return None

    @property
    def observation_delta_indices(self) -> None:
        return None

    @property
    def action_delta_indices(self) -> list[int]:
        return list(range(self.chunk_size))

    @property
    def reward_delta_indices(self) -> None:
        return None

    # -- features -----------------------------------------------------------------------------------------
    @property
    def state_dim(self) -> int:
        """Width of the proprioception the policy reads (0 without ``use_state``)."""
        if not self.use_state:
            return 0
        return len(self.state_indices) if self.state_indices is not None else self.input_features[OBS_STATE].shape[0]

    @property
    def action_dim(self) -> int:
        return self.output_features[ACTION].shape[0]

    def validate_features(self) -> None:
        """Keep the inputs the policy reads (cameras if it has a backbone, ``observation.state``) and add
        ``observation.tactile``, which the preprocessor writes. Idempotent: it runs again on every reload."""
        inputs = self.input_features or {}
        kept = {k: f for k, f in inputs.items()
                if (f.type is FeatureType.VISUAL and self.uses_images) or (k == OBS_STATE and self.use_state)}
        if self.tactile_representation == "unitachand" and self.encoder_spec is None:
            self.encoder_spec = resolved_encoder_spec(self)
        dim = tactile_dim(self)
        if dim is not None:
            kept[TACTILE_KEY] = PolicyFeature(type=FeatureType.STATE, shape=(dim,))
        self.input_features = kept
        if ACTION not in (self.output_features or {}):
            raise ValueError(f"output_features: the {self.type} policy needs an 'action' feature, got "
                             f"{sorted(self.output_features or {})}")
        if self.use_state and OBS_STATE not in kept:
            raise ValueError(f"use_state: the {self.type} policy reads observation.state, which the data lacks; pass "
                             "--policy.use_state=false or record the proprioception")

    # -- the training dataset -----------------------------------------------------------------------------
    def bind_dataset(self, ds_meta) -> None:
        """Check the training dataset against this config and record its projection (and, for ``tactile_source
        = "state"``, where the tactile entries sit in ``observation.state``). Raises ``ValueError`` naming the
        missing keys or the mismatching projection."""
        root = Path(ds_meta.root)
        projection = _dataset_projection(root)
        if self.projection_fingerprint not in (None, projection["fingerprint"]):
            raise ValueError(f"dataset {root}: projection fingerprint {projection['fingerprint']!r}, but this policy was "
                             f"trained on data projected with {self.projection_fingerprint!r}")
        self.projection, self.projection_fingerprint = projection["projection_config"], projection["fingerprint"]
        if self.tactile_representation == "none":
            return
        available = set(ds_meta.features)
        if self.tactile_source == "state":
            names = (ds_meta.features.get(OBS_STATE) or {}).get("names")
            if not names:
                raise ValueError(f"dataset {root}: tactile_source='state' needs a named observation.state, got "
                                 f"{ds_meta.features.get(OBS_STATE)}")
            plan, rest = state_split_plan(list(names), get_projector(ProjectionConfig.from_dict(self.projection)))
            if self.state_split is not None and (plan, rest) != (self.state_split, self.state_indices):
                raise ValueError(f"dataset {root}: observation.state is laid out differently from the data this policy "
                                 "was trained on (other tactile/pose/proprioception entries or order)")
            self.state_split, self.state_indices = plan, rest
            available = set(self.state_split) | ({POSE} if KEYPOINTS in self.state_split else set())
        self._check_tactile_keys(root, available)
        if self.tactile_representation == "unitachand" and self.encoder_spec is None:
            spec = resolved_encoder_spec(self)  # a missing or malformed encoder folder fails here
            check_encoder_projection(self.encoder_path, projection, f"dataset {root}")
            self.encoder_spec = spec

    def _check_tactile_keys(self, root: Path, available: set[str]) -> None:
        where = f"dataset {root}: tactile_representation={self.tactile_representation!r}"
        hint = ("; for a stock lerobot-record dataset (tactile inside observation.state) pass "
                "--policy.tactile_source=state" if self.tactile_source == "keys" else "")
        if not self.requires_tactile:
            hint += "; without tactile input pass --policy.tactile_representation=none"
        domains = [d for d, key in RAW_KEYS.items() if key in available]
        if not domains:
            raise ValueError(f"{where} needs tactile readings: one of {sorted(RAW_KEYS.values())}, found none "
                             f"(the data has {sorted(available)}){hint}")
        if self.tactile_representation == "raw" and domains != [self.raw_domain]:
            raise ValueError(f"{where} with raw_domain={self.raw_domain!r} takes data of that domain only, the dataset "
                             f"has {domains} tactile readings")
        missing = [k for d in domains for k in required_keys(self, d) if k not in available]
        if missing:
            raise ValueError(f"{where} needs the keys {missing} for its {domains} frames, the dataset lacks them{hint}")


def _dataset_projection(root: Path) -> dict:
    """The projector metadata to bind to; its ``projection_config`` is portable (see portable_projection_config)."""
    if (root / META_FILE).exists():
        return get_projector(portable_projection_config(root)).metadata()
    log.warning("dataset %s has no %s (a stock LeRobot dataset): assuming the shipped layouts and projection",
                root, META_FILE)
    return get_projector().metadata()
