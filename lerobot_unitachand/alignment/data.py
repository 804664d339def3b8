"""What the alignment trainer consumes: paired frames as in-memory tensors plus the sensor structure.

The structure descriptors come from the layouts (``tactile/``) as plain JSON-serialisable data so that a
trained encoder's ``config.json`` can carry them; :meth:`PairedTensors.validate` turns every malformed input
into a ``ValueError`` naming the field before any training starts.
"""

from dataclasses import asdict, dataclass, field, fields

import torch

from lerobot_unitachand.alignment.config import ModelConfig

FINGERS = ("thumb", "index", "middle", "ring", "pinky")
FINGER_GROUP_KEYS = ("glove", "human_pose", "robot", "robot_pose", "uv")


@dataclass
class AlignStructure:
    """Index structure of the inputs.

    ``glove_regions``: region name -> indices into the glove vector (region ``"palm"`` gets the palm branch,
    every other region the finger branch). ``robot_patches``: ``{"name", "rows", "cols", "offset"}`` per
    patch, taxels ``offset .. offset + rows*cols`` of the Inspire vector in register order; an optional
``"storage"`` says how registers walk the grid (``"row_major"``, default, or ``"column_major"``, as the
Inspire palm does). ``finger_groups``:
    finger -> modality -> indices (keys :data:`FINGER_GROUP_KEYS`; ``"uv"`` indexes both compact UV vectors;
    an optional ``"uvmap"`` indexes the flattened dense UV image of the ``uv_cnn`` stream).
    """

    uv_dim: int
    glove_regions: dict[str, list[int]]
    robot_patches: list[dict]
    finger_groups: dict[str, dict[str, list[int]]] = field(default_factory=dict)
    glove_dim: int = 137
    robot_dim: int = 1062
    human_pose_dim: int = 60
    robot_pose_dim: int = 6

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict) -> "AlignStructure":
        unknown = set(d) - {f.name for f in fields(cls)}
        if unknown:
            raise ValueError(f"AlignStructure: unknown fields {sorted(unknown)}")
        return cls(**d)

    def dims(self, uvmap_size: int | None = None) -> dict[str, int]:
        """Flat feature size of every per-frame tensor field."""
        dims = {
            "glove": self.glove_dim,
            "human_pose": self.human_pose_dim,
            "robot": self.robot_dim,
            "robot_pose": self.robot_pose_dim,
            "uv_human": self.uv_dim,
            "uv_robot": self.uv_dim,
        }
        if uvmap_size is not None:
            dims["uvmap_human"] = dims["uvmap_robot"] = uvmap_size * uvmap_size
        return dims

    def validate(self) -> None:
        if not self.glove_regions:
            raise ValueError("AlignStructure.glove_regions is empty (expected 7 regions: thumb ... palm, bend)")
        for name, idx in self.glove_regions.items():
            check_indices(f"AlignStructure.glove_regions[{name!r}]", idx, self.glove_dim)
        if not self.robot_patches:
            raise ValueError("AlignStructure.robot_patches is empty (expected the 17 Inspire patches)")
        covered = torch.zeros(self.robot_dim, dtype=torch.bool)
        for i, p in enumerate(self.robot_patches):
            where = f"AlignStructure.robot_patches[{i}]"
            if not {"name", "rows", "cols", "offset"} <= set(p):
                raise ValueError(f"{where} must have keys name, rows, cols, offset; got {sorted(p)}")
            if p.get("storage", "row_major") not in ("row_major", "column_major"):
                raise ValueError(f"{where}.storage must be 'row_major' or 'column_major', got {p['storage']!r}")
            if p["rows"] < 1 or p["cols"] < 1 or p["offset"] < 0 or p["offset"] + p["rows"] * p["cols"] > self.robot_dim:
                raise ValueError(f"{where} ({p}) does not fit in the robot vector of length {self.robot_dim}")
            span = slice(p["offset"], p["offset"] + p["rows"] * p["cols"])
            if covered[span].any():
                raise ValueError(f"{where} ({p['name']!r}) overlaps an earlier patch")
            covered[span] = True
        dims = {**self.dims(), "uv": self.uv_dim}
        for finger, groups in self.finger_groups.items():
            if finger not in FINGERS:
                raise ValueError(f"AlignStructure.finger_groups: unknown finger {finger!r} (expected one of {FINGERS})")
            missing = set(FINGER_GROUP_KEYS) - set(groups)
            if missing:
                raise ValueError(f"AlignStructure.finger_groups[{finger!r}] lacks {sorted(missing)}")
            for key in FINGER_GROUP_KEYS:
                check_indices(f"AlignStructure.finger_groups[{finger!r}][{key!r}]", groups[key], dims[key], allow_empty=True)


def check_indices(where: str, idx, size: int, allow_empty: bool = False) -> None:
    if not allow_empty and len(idx) == 0:
        raise ValueError(f"{where} is empty")
    bad = [i for i in idx if not 0 <= int(i) < size]
    if bad:
        raise ValueError(f"{where} has indices outside [0, {size}): {bad[:5]}")


_TACTILE = ("glove", "robot", "uv_human", "uv_robot", "uvmap_human", "uvmap_robot")


@dataclass
class PairedTensors:
    """N paired frames. Tactile fields are floats in [0, 1]; ``uvmap_*`` (N, S, S) are needed only by the
    ``uv_cnn`` stream. ``meta`` (layout/UV provenance) is stored verbatim in every saved encoder."""

    glove: torch.Tensor  # (N, glove_dim)
    human_pose: torch.Tensor  # (N, 60)
    robot: torch.Tensor  # (N, robot_dim)
    robot_pose: torch.Tensor  # (N, 6)
    uv_human: torch.Tensor  # (N, D)
    uv_robot: torch.Tensor  # (N, D)
    uv_mask_human: torch.Tensor  # (D,) bool
    uv_mask_robot: torch.Tensor  # (D,) bool
    trajectory: torch.Tensor  # (N,) int
    object_id: torch.Tensor  # (N,) int
    is_val: torch.Tensor  # (N,) bool
    structure: AlignStructure
    uvmap_human: torch.Tensor | None = None
    uvmap_robot: torch.Tensor | None = None
    meta: dict = field(default_factory=dict)

    def frame_fields(self, model_cfg: ModelConfig) -> list[str]:
        """Per-frame float fields the given model variant trains on."""
        names = ["glove", "human_pose", "robot", "robot_pose", "uv_human", "uv_robot"]
        return names + (["uvmap_human", "uvmap_robot"] if model_cfg.tactile_stream == "uv_cnn" else [])

    def validate(self, model_cfg: ModelConfig) -> None:
        s = self.structure
        s.validate()
        if self.glove is None or not isinstance(self.glove, torch.Tensor):
            raise ValueError(f"PairedTensors.glove is missing (expected an (N, {s.glove_dim}) float tensor)")
        n = self.glove.shape[0]
        dims = s.dims(model_cfg.uv_image_size)
        for name in self.frame_fields(model_cfg):
            x = getattr(self, name)
            shape = (n, model_cfg.uv_image_size, model_cfg.uv_image_size) if name.startswith("uvmap") else (n, dims[name])
            if x is None or not isinstance(x, torch.Tensor):
                raise ValueError(f"PairedTensors.{name} is missing (expected a float tensor of shape {shape})")
            if x.shape[0] != n:
                raise ValueError(f"PairedTensors.{name} has {x.shape[0]} frames but glove has {n}")
            if tuple(x.shape) != shape:
                raise ValueError(f"PairedTensors.{name} has shape {tuple(x.shape)}, expected {shape}")
            if not x.is_floating_point():
                raise ValueError(f"PairedTensors.{name} must be a float tensor, got {x.dtype}")
            finite = torch.isfinite(x)
            if not finite.all():
                first = int((~finite).flatten(1).any(1).nonzero()[0])
                raise ValueError(f"PairedTensors.{name} has {int((~finite).sum())} NaN/inf values (first at frame {first})")
            if name in _TACTILE and (x.min() < 0 or x.max() > 1):
                raise ValueError(f"PairedTensors.{name} must lie in [0, 1], got range [{float(x.min()):.4g}, {float(x.max()):.4g}]")
        for name in ("uv_mask_human", "uv_mask_robot"):
            m = getattr(self, name)
            if m is None or tuple(m.shape) != (s.uv_dim,) or m.dtype != torch.bool:
                got = None if m is None else f"{tuple(m.shape)} {m.dtype}"
                raise ValueError(f"PairedTensors.{name} must be a bool tensor of shape ({s.uv_dim},), got {got}")
            if not m.any():
                raise ValueError(f"PairedTensors.{name} selects no UV cell")
        for name in ("trajectory", "object_id", "is_val"):
            x = getattr(self, name)
            if x is None or tuple(x.shape) != (n,):
                raise ValueError(f"PairedTensors.{name} must have shape ({n},), got {None if x is None else tuple(x.shape)}")
        if self.is_val.dtype != torch.bool:
            raise ValueError(f"PairedTensors.is_val must be bool, got {self.is_val.dtype}")
        if self.is_val.all():
            raise ValueError("PairedTensors.is_val is True for every frame: the training split is empty")
        if not self.is_val.any():
            raise ValueError("PairedTensors.is_val is False for every frame: the validation split is empty")

    def to(self, device) -> "PairedTensors":
        """A copy with float fields as float32 on ``device``."""
        moved = {}
        for f in fields(self):
            x = getattr(self, f.name)
            if isinstance(x, torch.Tensor):
                x = x.to(device, torch.float32) if x.is_floating_point() else x.to(device)
            moved[f.name] = x
        return PairedTensors(**moved)

    def subset(self, idx: torch.Tensor) -> "PairedTensors":
        """The frames ``idx`` (masks, structure and meta shared), e.g. a smaller paired-data budget."""
        n = self.glove.shape[0]
        picked = {f.name: getattr(self, f.name) for f in fields(self)}
        for name, x in picked.items():
            if isinstance(x, torch.Tensor) and x.dim() and x.shape[0] == n and not name.startswith("uv_mask"):
                picked[name] = x.index_select(0, idx.to(x.device))
        return PairedTensors(**picked)

    def take(self, idx: torch.Tensor, names: list[str]) -> dict[str, torch.Tensor]:
        return {name: getattr(self, name).index_select(0, idx) for name in names}
