"""The UniTacHand feature schemas (``datasets_cfg/schemas/<kind>.yaml``) as LeRobot features, and frame checks.

The schemas are data so that the keys, shapes and meanings are read and edited in one place; this module
resolves their symbolic sizes (``GLOVE``, ``D``, ``STATE``, ``ACTION``) and names sources against a projector
and the names given at write time, checks episodes against the result, and derives the features that are
functions of others (pose from keypoints, compact UV vectors from raw tactile, the constant domain).
"""

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import yaml

from lerobot_unitachand.datasets.meta import KINDS
from lerobot_unitachand.paths import cfg_file
from lerobot_unitachand.tactile.canonical import TactileProjector

CAMERA_PREFIX = "observation.images."
CAMERA_DTYPES = ("video", "image")
DTYPES = ("float32", "int64")
_SCHEMA_FIELDS = ("kind", "description", "robot_type", "domain", "cameras", "features")
_FEATURE_FIELDS = ("dtype", "shape", "names", "description")
_AXES = ("x", "y", "z")


@dataclass(frozen=True)
class FeatureSpec:
    key: str
    dtype: str
    shape: tuple  # ints and symbols
    names: str | list | None  # a names source or a literal list
    description: str


@dataclass(frozen=True)
class Schema:
    kind: str
    description: str
    robot_type: str
    domain: int | None
    camera_dtypes: tuple[str, ...]  # empty: the kind has no cameras
    camera_description: str
    features: dict[str, FeatureSpec]


def keypoint_names(first: int = 0) -> list[str]:
    """``kp<ii>_<axis>`` for keypoints ``first``..20, flattened row-major like the keypoint features."""
    return [f"kp{k:02d}_{a}" for k in range(first, 21) for a in _AXES]


def inspire_taxel_names(projector: TactileProjector) -> list[str]:
    """``<patch>_r<row>_c<col>`` of every taxel, in tactile-vector order (each patch's storage order)."""
    return [f"{p.name}_r{r}_c{c}" for p in projector.inspire_layout.patches for r, c in p.grid_index()]


def pose_from_keypoints(keypoints: np.ndarray) -> np.ndarray:
    """The 60-d human pose feature from flattened 21×3 keypoints (..., 63): keypoints 1..20 minus the wrist."""
    kp = np.asarray(keypoints).reshape(*np.shape(keypoints)[:-1], 21, 3)
    return (kp[..., 1:, :] - kp[..., :1, :]).reshape(*kp.shape[:-2], 60).astype(np.float32)


@lru_cache(maxsize=None)
def load_schema(kind: str) -> Schema:
    """Parse and check ``datasets_cfg/schemas/<kind>.yaml``."""
    if kind not in KINDS:
        raise ValueError(f"kind: expected one of {list(KINDS)}, got {kind!r}")
    path = cfg_file(f"schemas/{kind}.yaml")
    data = yaml.safe_load(path.read_text())
    missing = [f for f in _SCHEMA_FIELDS if f not in data]
    if missing or data["kind"] != kind:
        raise ValueError(f"schema {path}: expected fields {list(_SCHEMA_FIELDS)} with kind {kind!r}; "
                         f"missing {missing}, kind {data.get('kind')!r}")
    features = {}
    for key, spec in data["features"].items():
        if sorted(spec) != sorted(_FEATURE_FIELDS) or spec["dtype"] not in DTYPES:
            raise ValueError(f"schema {path}: feature {key!r} must have exactly {list(_FEATURE_FIELDS)} "
                             f"with dtype in {list(DTYPES)}, got {spec}")
        features[key] = FeatureSpec(key, spec["dtype"], tuple(spec["shape"]), spec["names"], spec["description"])
    cameras = data["cameras"] or {}
    return Schema(kind, data["description"], data["robot_type"], data["domain"], tuple(cameras.get("dtypes", ())),
                  cameras.get("description", ""), features)


def _names(spec: FeatureSpec, projector: TactileProjector, given: dict[str, list[str] | None]) -> list[str] | None:
    source = spec.names
    if source is None or isinstance(source, list):
        return source
    sources = {
        "glove_layout": lambda: [s.name for s in projector.glove_layout.sensors],
        "inspire_layout": lambda: inspire_taxel_names(projector),
        "inspire_dofs": lambda: list(projector.robot.dof_names),
        "hand_keypoints": lambda: keypoint_names(0),
        "hand_pose": lambda: keypoint_names(1),
        "state_names": lambda: given["state_names"],
        "action_names": lambda: given["action_names"],
    }
    if source not in sources:
        raise ValueError(f"schema feature {spec.key!r}: unknown names source {source!r}; expected one of "
                         f"{list(sources)}, a list or null")
    names = sources[source]()
    if names is None:
        raise ValueError(f"{source}: the {spec.key!r} feature needs its names (a list of strings), got None")
    return [str(n) for n in names]


def _resolve_shape(spec: FeatureSpec, symbols: dict[str, int], names: list[str] | None) -> tuple[int, ...]:
    shape = tuple(symbols[s] if isinstance(s, str) else int(s) for s in spec.shape)
    if names is not None and shape != (len(names),):
        raise ValueError(f"{spec.key}: names has {len(names)} entries but the shape is {shape}")
    return shape


def _camera_features(schema: Schema, cameras: dict | None) -> dict:
    if cameras and not schema.camera_dtypes:
        raise ValueError(f"cameras: kind {schema.kind!r} has no cameras, got {sorted(cameras)}")
    features = {}
    for name, cam in (cameras or {}).items():
        shape, dtype = tuple(cam.get("shape", ())), cam.get("dtype", "video")
        if len(shape) != 3 or shape[2] != 3 or min(shape) <= 0 or dtype not in schema.camera_dtypes:
            raise ValueError(f"cameras[{name!r}]: expected {{'shape': (H, W, 3), 'dtype': one of "
                             f"{list(schema.camera_dtypes)}}}, got {cam}")
        features[CAMERA_PREFIX + name] = {"dtype": dtype, "shape": shape, "names": ["height", "width", "channels"]}
    return features


def build_features(kind: str, projector: TactileProjector, state_names: list[str] | None = None,
                   action_names: list[str] | None = None, cameras: dict | None = None) -> dict:
    """The LeRobot features dict of a ``kind`` dataset. ``cameras``: ``{name: {"shape": (H, W, 3), "dtype":
    "video" | "image"}}``; ``state_names``/``action_names`` fix ``STATE``/``ACTION`` for human and robot data."""
    schema = load_schema(kind)
    given = {"state_names": state_names, "action_names": action_names}
    for arg, value in given.items():
        if value is not None and not any(s.names == arg for s in schema.features.values()):
            raise ValueError(f"{arg}: kind {kind!r} fixes these names itself; expected None, got {len(value)} names")
    symbols = {"GLOVE": projector.glove_layout.n_sensors, "D": projector.compact_dim,
               "STATE": len(state_names or ()), "ACTION": len(action_names or ())}
    features = {}
    for key, spec in schema.features.items():
        names = _names(spec, projector, given)
        features[key] = {"dtype": spec.dtype, "shape": _resolve_shape(spec, symbols, names), "names": names}
    return {**features, **_camera_features(schema, cameras)}


def derive_missing(kind: str, frames: dict[str, np.ndarray], projector: TactileProjector,
                   where: str = "episode") -> dict[str, np.ndarray]:
    """Add the features that are functions of others when the caller left them out (never overwrites)."""
    schema = load_schema(kind)
    frames = dict(frames)
    if "observation.domain" in schema.features and schema.domain is not None:  # None: per frame (mixed)
        n = len(next(iter(frames.values()))) if frames else 0
        domain = frames.setdefault("observation.domain", np.full((n, 1), schema.domain, dtype=np.int64))
        if np.any(np.asarray(domain) != schema.domain):
            raise ValueError(f"{where}: observation.domain: a {kind!r} dataset has domain {schema.domain} in every "
                             f"frame, got values {sorted(np.unique(domain).tolist())}")
    rules = {
        "observation.glove.pose": ("observation.glove.keypoints", pose_from_keypoints),
        "observation.uv.human": ("observation.glove.raw", lambda raw: projector.compact("glove", raw)),
        "observation.uv.robot": ("observation.inspire.raw", lambda raw: projector.compact("inspire", raw)),
    }
    for key, (source, rule) in rules.items():
        if key in schema.features and key not in frames and source in frames:
            try:
                frames[key] = rule(frames[source])
            except (ValueError, TypeError) as e:
                raise ValueError(f"{where}: {source} (needed to derive {key}): {e}") from None
    return frames


def _shape_text(shape: tuple) -> str:
    return "(T, " + ", ".join(map(str, shape)) + ")"


def validate_episode(features: dict, frames: dict, where: str = "episode") -> tuple[dict[str, np.ndarray], int]:
    """Check an episode's arrays (T, *shape) against ``features``; return them in the exact dtypes, and T.

    Errors name the key, the expected shape and what was received.
    """
    missing = [k for k in features if k not in frames]
    extra = [k for k in frames if k not in features]
    if missing or extra:
        hint = f"; {missing[0]!r} must be an array of shape {_shape_text(features[missing[0]]['shape'])}" if missing else ""
        raise ValueError(f"{where}: missing keys {missing}, unknown keys {extra}{hint}")
    out, length = {}, None
    for key, ft in features.items():
        value, shape = np.asarray(frames[key]), tuple(ft["shape"])
        if value.ndim != len(shape) + 1 or value.shape[1:] != shape or len(value) == 0:
            raise ValueError(f"{where}: {key}: expected shape {_shape_text(shape)} with T >= 1, got {value.shape}")
        if length is not None and len(value) != length:
            raise ValueError(f"{where}: {key}: expected shape {_shape_text(shape)} with T = {length} like the other "
                             f"keys, got {value.shape}")
        length = len(value)
        out[key] = _cast(key, value, ft["dtype"], where)
    return out, length


def _cast(key: str, value: np.ndarray, dtype: str, where: str) -> np.ndarray:
    if dtype in CAMERA_DTYPES:
        ok, target = value.dtype == np.uint8, "uint8"
    else:
        ok, target = value.dtype.kind in ("fiu" if dtype == "float32" else "iu"), dtype
    if not ok:
        raise ValueError(f"{where}: {key}: expected {target} values, got dtype {value.dtype}")
    if value.dtype.kind == "f" and not np.isfinite(value).all():
        bad = ~np.isfinite(value.reshape(len(value), -1))
        raise ValueError(f"{where}: {key}: {int(bad.sum())} NaN/inf values (first at frame {int(np.argmax(bad.any(1)))})")
    return value.astype(target, copy=False)
