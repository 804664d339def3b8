"""The PatchMatch baseline (paper §4): Inspire taxels -> the glove's 137 sensors by a fixed region partition.

No geometry is used, only which region a sensor belongs to and where it sits inside that region:

* each glove sensor and each Inspire taxel gets region coordinates (s, u) in [0, 1]²: s runs along the
  finger from its base to its tip (for the palm: from the wrist to the knuckles), u across it (ulnar to
  radial). Glove sensors take them from the annotated patch grid (sensor rows and columns within the
  region); taxels from their patch's rows and columns, with a finger's pad, nail and tip patches stacked
  base to tip (thumb: pad, middle, nail, tip);
* a finger region's glove sensors cut it into cells (one per sensor, around its (s, u)); each glove sensor
  reads the mean of the same finger's taxels nearest to it in (s, u) — the one-to-one pairing of partitions;
  a bend sensor at a joint reads the taxels nearest to that joint's position along the finger; palm sensors
  read the palm patch's taxels the same way.

The result is a 137-vector in [0, 1] that a policy trained on (normalised) glove data can be fed on the
robot. It ignores the hands' different shapes, which is exactly what the baseline is meant to show.
"""

import numpy as np

from lerobot_unitachand.tactile.glove_layout import GloveLayout
from lerobot_unitachand.tactile.inspire_layout import InspireLayout

# base-to-tip order of each finger's Inspire patches
FINGER_PATCHES = {"thumb": ("pad", "middle", "nail", "tip"), "index": ("pad", "nail", "tip"), "middle": ("pad", "nail", "tip"),
                  "ring": ("pad", "nail", "tip"), "pinky": ("pad", "nail", "tip")}
# where each bend sensor's joint sits along its finger (s): between the glove's phalanx rows
BEND_S = {"mcp": 0.0, "pip": 0.45, "dip": 0.72, "cmc": 0.0, "ip": 0.6}
NEAREST = 4  # taxels averaged per glove sensor


def _taxel_coordinates(layout: InspireLayout) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Region -> (taxel indices, (s, u) coordinates)."""
    out = {}
    for finger, order in FINGER_PATCHES.items():
        patches = [layout.patch(f"{finger}_{part}") for part in order]
        total_rows = sum(p.rows for p in patches)
        idx, coords, row0 = [], [], 0
        for p in patches:
            grid = p.grid_index()  # (n, 2): row, col of each taxel in register order; row 0 = distal
            s = (row0 + (p.rows - 1 - grid[:, 0]) + 0.5) / total_rows
            u = (grid[:, 1] + 0.5) / p.cols
            idx.append(np.arange(p.start, p.stop))
            coords.append(np.stack([s, u], 1))
            row0 += p.rows
        out[finger] = (np.concatenate(idx), np.concatenate(coords))
    palm = layout.patch("palm")
    grid = palm.grid_index()
    out["palm"] = (np.arange(palm.start, palm.stop), np.stack([(palm.rows - 1 - grid[:, 0] + 0.5) / palm.rows, (grid[:, 1] + 0.5) / palm.cols], 1))
    return out


def _sensor_coordinates(layout: GloveLayout) -> list[tuple[str, float, float]]:
    """(region it reads from, s, u) for every glove sensor, from the sensors' row/column naming."""
    rows: dict[str, list[tuple[int, str, int, int]]] = {}
    out: list[tuple[str, float, float] | None] = [None] * layout.n_sensors
    for i, sensor in enumerate(layout.sensors):
        parts = sensor.name.split("_")
        if sensor.region == "bend":  # bend_<finger>_<joint>
            out[i] = (parts[1], BEND_S[parts[2]], 0.5)
        elif sensor.region == "palm":  # palm_<band>_<column>
            rows.setdefault("palm", []).append((i, "palm", int(parts[1]), int(parts[2])))
        else:  # <finger>_<segment>_<row>_<col>
            rows.setdefault(sensor.region, []).append((i, sensor.region, 0, int(parts[-1])))
    for region, entries in rows.items():
        if region == "palm":
            n_rows, n_cols = max(e[2] for e in entries) + 1, max(e[3] for e in entries) + 1
            for i, _, r, c in entries:
                out[i] = ("palm", (r + 0.5) / n_rows, (c + 0.5) / n_cols)
        else:  # sensors of a finger are listed base to tip, two per row
            n_rows = len(entries) // 2
            for k, (i, _, _, c) in enumerate(entries):
                out[i] = (region, (k // 2 + 0.5) / n_rows, (c + 0.5) / 2)
    return out


class PatchMatch:
    """``robot_to_glove(taxels (..., 1062) in [0, 1]) -> (..., 137) in [0, 1]`` by a fixed region partition."""

    def __init__(self, glove: GloveLayout, inspire: InspireLayout, nearest: int = NEAREST):
        taxels = _taxel_coordinates(inspire)
        self.matrix = np.zeros((glove.n_sensors, inspire.n_taxels), dtype=np.float32)
        for i, (region, s, u) in enumerate(_sensor_coordinates(glove)):
            idx, coords = taxels[region]
            near = np.argsort(np.hypot(coords[:, 0] - s, coords[:, 1] - u))[:nearest]
            self.matrix[i, idx[near]] = 1.0 / len(near)

    def robot_to_glove(self, taxels: np.ndarray) -> np.ndarray:
        return np.asarray(taxels, dtype=np.float32) @ self.matrix.T
