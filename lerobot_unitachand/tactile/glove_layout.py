"""Glove sensor layout: each sensor a rectangle on the canonical hand given by 4 corner vertex ids.

This is the paper's one-time annotation (§3.1, A.1) as an editable data file
(``datasets_cfg/glove_137.yaml``). A lab with another glove writes another file with the same fields:

.. code-block:: yaml

    name: unitachand-glove-137
    hand_id: openhand-v1          # the hand whose vertex ids the corners refer to
    value_range: [0, 4095]        # what the device can output; anything outside is an input error
    regions: [thumb, index, middle, ring, pinky, palm, bend]
    sensors:
      - {name: index_prox_0_0, region: index, corners: [v0, v1, v2, v3], calibration: [0, 4095]}

``corners`` go around the rectangle (any start, either direction). ``calibration`` maps a raw reading to
[0, 1]: ``(raw - lo) / (hi - lo)``, clipped, so a baseline offset or an early saturation is per sensor.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from lerobot_unitachand.paths import cfg_file

DEFAULT_GLOVE_LAYOUT = "glove_137.yaml"
GLOVE_REGIONS = ("thumb", "index", "middle", "ring", "pinky", "palm", "bend")


@dataclass(frozen=True)
class GloveSensor:
    name: str
    region: str
    corners: tuple[int, int, int, int]
    calibration: tuple[float, float]


@dataclass(frozen=True)
class GloveLayout:
    name: str
    hand_id: str
    value_range: tuple[float, float]
    regions: tuple[str, ...]
    sensors: tuple[GloveSensor, ...]
    source: str = ""

    @property
    def n_sensors(self) -> int:
        return len(self.sensors)

    @property
    def corners(self) -> np.ndarray:
        return np.array([s.corners for s in self.sensors], dtype=np.int64)

    @property
    def calibration(self) -> np.ndarray:
        return np.array([s.calibration for s in self.sensors], dtype=np.float64)

    def region_indices(self) -> dict[str, list[int]]:
        """Region name -> sensor indices, in region order (the encoder's partition)."""
        return {r: [i for i, s in enumerate(self.sensors) if s.region == r] for r in self.regions}

    def normalize(self, raw) -> np.ndarray:
        """Raw readings (..., N) -> [0, 1] through each sensor's calibration; rejects invalid input."""
        from lerobot_unitachand.tactile.validate import check_tactile

        raw = check_tactile(raw, self.n_sensors, self.value_range, "glove")
        lo, hi = self.calibration.T
        return np.clip((raw - lo) / (hi - lo), 0.0, 1.0).astype(np.float32)

    def to_dict(self) -> dict:
        return {
            "name": self.name, "hand_id": self.hand_id, "value_range": list(self.value_range), "regions": list(self.regions),
            "sensors": [{"name": s.name, "region": s.region, "corners": list(s.corners), "calibration": list(s.calibration)}
                        for s in self.sensors],
        }

    def fingerprint(self) -> str:
        import hashlib
        import json

        return hashlib.sha256(json.dumps(self.to_dict(), sort_keys=True).encode()).hexdigest()[:16]


def load_glove_layout(path: str | Path | None = None, n_vertices: int | None = None, hand_id: str | None = None) -> GloveLayout:
    """Load and validate a glove layout. ``n_vertices``/``hand_id`` check it against the hand in use."""
    path = Path(path) if path else cfg_file(DEFAULT_GLOVE_LAYOUT)
    try:
        data = yaml.safe_load(Path(path).read_text())
    except FileNotFoundError:
        raise FileNotFoundError(f"glove layout: no file at {path}") from None
    return parse_glove_layout(data, str(path), n_vertices, hand_id)


def parse_glove_layout(data, source: str = "<dict>", n_vertices: int | None = None, hand_id: str | None = None) -> GloveLayout:
    where = f"glove layout {source}"
    if not isinstance(data, dict):
        raise ValueError(f"{where}: expected a mapping at the top level, got {type(data).__name__}")
    for key in ("name", "hand_id", "value_range", "regions", "sensors"):
        if key not in data:
            raise ValueError(f"{where}: missing field {key!r}")
    if hand_id is not None and data["hand_id"] != hand_id:
        raise ValueError(f"{where}: annotated on hand {data['hand_id']!r} but the hand in use is {hand_id!r}; "
                         "annotate the glove on this hand's vertex ids")
    value_range = _range(data["value_range"], f"{where}: value_range")
    regions = tuple(data["regions"])
    sensors, names = [], set()
    for i, entry in enumerate(data["sensors"] or []):
        label = f"{where}: sensors[{i}]" + (f" ({entry.get('name')!r})" if isinstance(entry, dict) else "")
        if not isinstance(entry, dict):
            raise ValueError(f"{label}: expected a mapping, got {entry!r}")
        for key in ("name", "region", "corners", "calibration"):
            if key not in entry:
                raise ValueError(f"{label}: missing field {key!r}")
        if entry["name"] in names:
            raise ValueError(f"{label}: duplicate sensor name")
        names.add(entry["name"])
        if entry["region"] not in regions:
            raise ValueError(f"{label}: region {entry['region']!r} is not one of regions {list(regions)}")
        corners = entry["corners"]
        if not (isinstance(corners, list) and len(corners) == 4 and all(isinstance(c, int) for c in corners)):
            raise ValueError(f"{label}: corners must be 4 integer vertex ids, got {corners!r}")
        if len(set(corners)) != 4:
            raise ValueError(f"{label}: corners must be 4 distinct vertex ids, got {corners}")
        if n_vertices is not None and not all(0 <= c < n_vertices for c in corners):
            raise ValueError(f"{label}: corners {corners} must be vertex ids in [0, {n_vertices}) of hand {data['hand_id']!r}")
        calibration = _range(entry["calibration"], f"{label}: calibration")
        sensors.append(GloveSensor(entry["name"], entry["region"], tuple(corners), calibration))
    if not sensors:
        raise ValueError(f"{where}: no sensors")
    return GloveLayout(data["name"], data["hand_id"], value_range, regions, tuple(sensors), source)


def _range(value, field: str) -> tuple[float, float]:
    if not (isinstance(value, (list, tuple)) and len(value) == 2 and all(isinstance(v, (int, float)) for v in value)):
        raise ValueError(f"{field}: expected [lo, hi], got {value!r}")
    lo, hi = float(value[0]), float(value[1])
    if not lo < hi:
        raise ValueError(f"{field}: expected lo < hi, got [{lo}, {hi}]")
    return lo, hi
