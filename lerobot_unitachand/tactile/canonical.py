"""The UniTacHand projection of both domains, assembled from the shipped (or a user's) configuration.

``TactileProjector(ProjectionConfig())`` loads the canonical hand, the glove and Inspire layouts and the
fitted shape β*, builds both domains' UV quads, and exposes ``normalize``, ``map`` and ``compact``. Its
``metadata()`` is what datasets and encoders record so that data can be re-projected later and a model can
refuse data projected differently.
"""

import hashlib
import json
from dataclasses import dataclass, field
from functools import cached_property, lru_cache
from pathlib import Path

import numpy as np
import torch

from lerobot_unitachand.hand import HandConfig, load_hand
from lerobot_unitachand.kinematics.inspire import InspireHandModel
from lerobot_unitachand.paths import cfg_file
from lerobot_unitachand.tactile.glove_layout import load_glove_layout
from lerobot_unitachand.tactile.glove_surface import glove_quads
from lerobot_unitachand.tactile.inspire_layout import LAYOUT_FILE, load_inspire_layout
from lerobot_unitachand.tactile.projection import DOMAINS, UVSettings, UVSpace
from lerobot_unitachand.tactile.robot_surface import robot_quads
from lerobot_unitachand.tactile.shape_fit import load_shape_fit
from lerobot_unitachand.tactile.validate import check_tactile


@dataclass(frozen=True)
class ProjectionConfig:
    hand: HandConfig = field(default_factory=HandConfig)
    glove_layout: str | None = None  # path to a glove layout YAML; None = datasets_cfg/glove_137.yaml
    inspire_layout: str | None = None  # path to an Inspire layout YAML; None = datasets_cfg/inspire_rh56dftp.yaml
    shape_fit: str | None = None  # path to a shape-fit JSON; None = datasets_cfg/shape_fit_inspire.json
    uv: UVSettings = field(default_factory=UVSettings)

    @classmethod
    def from_dict(cls, data: dict) -> "ProjectionConfig":
        return cls(hand=HandConfig(**data.get("hand", {})), glove_layout=data.get("glove_layout"),
                   inspire_layout=data.get("inspire_layout"), shape_fit=data.get("shape_fit"), uv=UVSettings(**data.get("uv", {})))

    def to_dict(self) -> dict:
        return {"hand": self.hand.to_dict(), "glove_layout": self.glove_layout, "inspire_layout": self.inspire_layout,
                "shape_fit": self.shape_fit, "uv": self.uv.to_dict()}


class TactileProjector:
    def __init__(self, config: ProjectionConfig = ProjectionConfig()):
        self.config = config
        self.hand = load_hand(config.hand)
        self.glove_layout = load_glove_layout(config.glove_layout, self.hand.n_vertices, self.hand.hand_id)
        self.inspire_layout = load_inspire_layout(config.inspire_layout)
        self.robot = InspireHandModel(self.inspire_layout)
        self.shape_fit = load_shape_fit(config.shape_fit, self.hand.hand_id)
        self.space = UVSpace({"glove": glove_quads(self.hand, self.glove_layout), "inspire": self._inspire_reference_quads()},
                             config.uv)

    @property
    def betas(self) -> np.ndarray:
        return np.asarray(self.shape_fit.betas, dtype=np.float64)

    def inspire_quads(self, q6, theta) -> np.ndarray:
        """Taxel quads (1062,4,2) with the robot at joints ``q6`` and the canonical hand (β*) at pose ``theta``."""
        with torch.no_grad():
            vertices = self.hand.forward(torch.tensor(self.betas, dtype=torch.float32)[None], torch.tensor(theta, dtype=torch.float32)[None]).vertices[0]
        return robot_quads(self.hand, vertices.numpy().astype(np.float64), self.robot.taxels(np.asarray(q6)), list(self.inspire_layout.names))

    def _inspire_reference_quads(self) -> np.ndarray:
        return self.inspire_quads(self.shape_fit.q_ref, self.shape_fit.theta_ref)

    def normalize(self, domain: str, raw) -> np.ndarray:
        """Raw device readings -> [0, 1] (glove: per-sensor calibration; Inspire: the 0..4095 range)."""
        if domain == "glove":
            return self.glove_layout.normalize(raw)
        if domain == "inspire":
            lo, hi = self.inspire_layout.value_range
            raw = check_tactile(raw, self.inspire_layout.n_taxels, (lo, hi), "inspire")
            return ((raw - lo) / (hi - lo)).astype(np.float32)
        raise ValueError(f"domain: expected one of {DOMAINS}, got {domain!r}")

    def map(self, domain: str, raw, resolution: int | None = None) -> np.ndarray:
        """Raw frame(s) (..., N) -> UV map(s) (..., R, R) in [0, 1]."""
        x = self.normalize(domain, raw)
        return self.space.map(domain, x.reshape(-1, x.shape[-1]), resolution).reshape(*x.shape[:-1], *(2 * [resolution or self.config.uv.resolution]))

    def compact(self, domain: str, raw) -> np.ndarray:
        """Raw frame(s) (..., N) -> compact UV vector(s) (..., D)."""
        return self.space.compact(domain, self.normalize(domain, raw))

    @property
    def compact_dim(self) -> int:
        return self.space.compact_cells.dim

    def compact_mask(self, domain: str) -> np.ndarray:
        return self.space.compact_cells.masks[domain]

    @cached_property
    def _metadata(self) -> dict:
        meta = {
            "projection_config": self.config.to_dict(),
            "hand_id": self.hand.hand_id,
            "glove_layout": self.glove_layout.to_dict(),
            "inspire_layout_file": self.inspire_layout_text(),
            "shape_fit": {k: getattr(self.shape_fit, k) for k in ("betas", "theta_ref", "q_ref", "hand_id", "robot")},
            "uv": self.config.uv.to_dict(),
            "compact_dim": self.compact_dim,
            "n_glove": self.glove_layout.n_sensors,
            "n_inspire": self.inspire_layout.n_taxels,
        }
        meta["fingerprint"] = fingerprint(meta)
        return meta

    def metadata(self) -> dict:
        """Everything needed to re-project data and to check compatibility (``fingerprint``)."""
        return json.loads(json.dumps(self._metadata))

    def inspire_layout_text(self) -> str:
        return Path(self.config.inspire_layout or cfg_file(LAYOUT_FILE)).read_text()


def fingerprint(meta: dict) -> str:
    """Hash of what determines the projection (paths excluded: the same content projects the same)."""
    content = {k: v for k, v in meta.items() if k not in ("projection_config", "fingerprint")}
    content["hand"] = meta["projection_config"]["hand"]["model"]
    return hashlib.sha256(json.dumps(content, sort_keys=True).encode()).hexdigest()[:16]


@lru_cache(maxsize=4)
def get_projector(config: ProjectionConfig = ProjectionConfig()) -> TactileProjector:
    """Shared projector per configuration (building one takes about a second)."""
    return TactileProjector(config)
