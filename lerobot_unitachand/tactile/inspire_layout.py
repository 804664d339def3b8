"""The Inspire RH56DFTP tactile layout: 17 patches, 1062 taxels (``datasets_cfg/inspire_rh56dftp.yaml``).

The YAML is the editable data (register addresses, grid shapes, storage order, placement on our links);
this module checks it and derives what drivers and models need from it: slices into the 1062 tactile
vector, the (row, col) of each register, and the batched Modbus read plan.
"""

import itertools
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np
import yaml

from lerobot_unitachand.kinematics.inspire_params import FACE_NORMALS, ROOT_LINK, SURFACE_LINKS
from lerobot_unitachand.paths import cfg_file

LAYOUT_FILE = "inspire_rh56dftp.yaml"
N_TAXELS = 1062  # the paper's and the address table's count
MAX_READ_REGISTERS = 125  # Modbus FC03 limit per request
STORAGE_ORDERS = ("row_major", "column_major")
AXES = {f"{sign}{name}": s * np.eye(3)[i] for i, name in enumerate("xyz") for sign, s in (("+", 1), ("-", -1))}
_FIELDS = ("name", "dds_name", "address", "rows", "cols", "storage", "link", "face", "centre_offset", "pitch",
           "row_axis", "col_axis")


@dataclass(frozen=True)
class InspirePatch:
    """One sensor patch: its registers, grid, and where the grid lies on its link (link-frame metres)."""

    name: str
    dds_name: str
    address: int  # byte address of the first register
    rows: int
    cols: int
    storage: str  # "row_major" | "column_major": how the registers walk the grid
    link: str
    face: str  # "palmar" (link +z face) | "tip" (link +y end cap)
    centre_offset: tuple[float, float, float]  # grid centre − face centre
    pitch: tuple[float, float]  # (row pitch, col pitch)
    row_axis: str  # signed link axis along which the row index grows
    col_axis: str
    start: int  # index of the first taxel in the 1062 vector

    @property
    def n(self) -> int:
        return self.rows * self.cols

    @property
    def stop(self) -> int:
        return self.start + self.n

    @property
    def slice(self) -> slice:
        return slice(self.start, self.stop)

    @property
    def end_address(self) -> int:
        """Byte address just past this patch (two bytes per register)."""
        return self.address + 2 * self.n

    @property
    def finger(self) -> str:
        """pinky, ring, middle, index, thumb, or palm."""
        return "palm" if self.link == ROOT_LINK else self.link.split("_")[0]

    def grid_index(self) -> np.ndarray:
        """(n, 2) int array: the (row, col) that each register of this patch, in storage order, measures."""
        k = np.arange(self.n)
        if self.storage == "row_major":
            return np.stack([k // self.cols, k % self.cols], axis=1)
        return np.stack([k % self.rows, k // self.rows], axis=1)


@dataclass(frozen=True)
class InspireLayout:
    patches: tuple[InspirePatch, ...]
    value_range: tuple[int, int]
    byte_order: str

    @property
    def n_taxels(self) -> int:
        return self.patches[-1].stop

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.patches)

    @cached_property
    def patch_slices(self) -> dict[str, slice]:
        return {p.name: p.slice for p in self.patches}

    @cached_property
    def patch_index(self) -> np.ndarray:
        """(1062,) int: the patch of each taxel, as an index into ``patches``."""
        return np.repeat(np.arange(len(self.patches)), [p.n for p in self.patches])

    def patch(self, name: str) -> InspirePatch:
        for p in self.patches:
            if p.name == name or p.dds_name == name:
                return p
        raise KeyError(f"no Inspire patch named {name!r}; patches: {', '.join(self.names)}")

    def patch_of(self, taxel_index: int) -> InspirePatch:
        """The patch that taxel ``taxel_index`` (0..1061) belongs to."""
        if not 0 <= int(taxel_index) < self.n_taxels:
            raise ValueError(f"taxel_index: expected an int in [0, {self.n_taxels}), got {taxel_index!r}")
        return self.patches[self.patch_index[int(taxel_index)]]


def _fail(where: str, field: str, expected: str, got) -> ValueError:
    return ValueError(f"Inspire layout {where}, field {field!r}: expected {expected}, got {got!r}")


def _int(where: str, entry: dict, field: str, minimum: int) -> int:
    value = entry[field]
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
        raise _fail(where, field, f"an int >= {minimum}", value)
    return value


def _floats(where: str, entry: dict, field: str, length: int, positive: bool = False) -> tuple[float, ...]:
    value = entry[field]
    ok = isinstance(value, (list, tuple)) and len(value) == length
    ok = ok and all(isinstance(v, (int, float)) and not isinstance(v, bool) and np.isfinite(v) for v in value)
    if not ok or (positive and min(value) <= 0):
        raise _fail(where, field, f"a list of {length} finite {'positive ' if positive else ''}numbers", value)
    return tuple(float(v) for v in value)


def _choice(where: str, entry: dict, field: str, options) -> str:
    value = entry[field]
    if value not in options:
        raise _fail(where, field, f"one of {', '.join(options)}", value)
    return value


def _patch(entry, index: int, start: int, expected_address: int | None) -> InspirePatch:
    where = f"patch #{index}"
    if not isinstance(entry, dict):
        raise _fail(where, "patches[]", "a mapping", entry)
    missing = [f for f in _FIELDS if f not in entry]
    unknown = sorted(set(entry) - set(_FIELDS))
    name = entry.get("name", "?")
    where = f"patch #{index} ({name})"
    if missing or unknown:
        raise ValueError(f"Inspire layout {where}: missing fields {missing}, unknown fields {unknown}; "
                         f"expected exactly {list(_FIELDS)}")
    for field in ("name", "dds_name"):
        if not isinstance(entry[field], str) or not entry[field]:
            raise _fail(where, field, "a non-empty string", entry[field])
    address = _int(where, entry, "address", 0)
    if expected_address is not None and address != expected_address:
        raise _fail(where, "address", f"{expected_address} (previous address + 2 × its register count)", address)
    face = _choice(where, entry, "face", tuple(FACE_NORMALS))
    normal = np.array(FACE_NORMALS[face])
    row_axis = _choice(where, entry, "row_axis", tuple(AXES))
    col_axis = _choice(where, entry, "col_axis", tuple(AXES))
    if abs(AXES[row_axis] @ normal) + abs(AXES[col_axis] @ normal) + abs(AXES[row_axis] @ AXES[col_axis]) > 0:
        raise _fail(where, "row_axis/col_axis", f"two perpendicular axes in the {face} face (normal {normal})",
                    (row_axis, col_axis))
    offset = _floats(where, entry, "centre_offset", 3)
    if abs(np.dot(offset, normal)) > 0:
        raise _fail(where, "centre_offset", f"no component along the {face} face normal {normal}", list(offset))
    return InspirePatch(
        name=entry["name"], dds_name=entry["dds_name"], address=address,
        rows=_int(where, entry, "rows", 1), cols=_int(where, entry, "cols", 1),
        storage=_choice(where, entry, "storage", STORAGE_ORDERS),
        link=_choice(where, entry, "link", SURFACE_LINKS), face=face, centre_offset=offset,
        pitch=_floats(where, entry, "pitch", 2, positive=True), row_axis=row_axis, col_axis=col_axis, start=start,
    )


def parse_inspire_layout(data, source: str = "<data>") -> InspireLayout:
    """Validate a layout mapping (the YAML's content) and build the layout; errors name the patch and field."""
    if not isinstance(data, dict) or not isinstance(data.get("patches"), list) or not data["patches"]:
        raise ValueError(f"Inspire layout {source}: expected a mapping with a non-empty 'patches' list")
    value_range = data.get("value_range")
    if not (isinstance(value_range, list) and len(value_range) == 2 and all(isinstance(v, int) for v in value_range)
            and value_range[0] < value_range[1]):
        raise _fail(source, "value_range", "[low, high] ints with low < high", value_range)
    byte_order = data.get("byte_order")
    if byte_order not in ("big", "little"):
        raise _fail(source, "byte_order", "'big' or 'little'", byte_order)
    patches: list[InspirePatch] = []
    for i, entry in enumerate(data["patches"]):
        prev = patches[-1] if patches else None
        patches.append(_patch(entry, i, prev.stop if prev else 0, prev.end_address if prev else None))
    names = [p.name for p in patches] + [p.dds_name for p in patches]
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise _fail(source, "name/dds_name", "unique names", duplicates)
    layout = InspireLayout(tuple(patches), (value_range[0], value_range[1]), byte_order)
    if layout.n_taxels != N_TAXELS:
        raise _fail(source, "rows/cols", f"patch counts summing to {N_TAXELS}",
                    f"{layout.n_taxels} ({', '.join(f'{p.name}={p.n}' for p in patches)})")
    return layout


def load_inspire_layout(path: Path | str | None = None) -> InspireLayout:
    """Load and validate the layout YAML (default: ``inspire_rh56dftp.yaml`` in the config directory)."""
    path = Path(path) if path is not None else cfg_file(LAYOUT_FILE)
    with open(path) as f:
        return parse_inspire_layout(yaml.safe_load(f), source=str(path))


def _split(counts: list[int], max_registers: int) -> list[int]:
    """Cut points splitting a run of patches into the fewest reads, then the most even ones."""
    best = None
    gaps = range(1, len(counts))
    for cuts in itertools.chain.from_iterable(itertools.combinations(gaps, k) for k in range(len(counts))):
        bounds = [0, *cuts, len(counts)]
        sizes = [sum(counts[a:b]) for a, b in zip(bounds, bounds[1:])]
        if max(sizes) <= max_registers and (best is None or (len(sizes), max(sizes)) < best[0]):
            best = ((len(sizes), max(sizes)), bounds)
    return best[1]


def modbus_read_plan(layout: InspireLayout,
                     max_registers: int = MAX_READ_REGISTERS) -> list[tuple[int, int, list[str]]]:
    """FC03 reads ``(byte_address, n_registers, patch names)`` covering every tactile register once, in order.

    A read never spans two fingers, so each finger's data arrive together; within a finger the patches go in
    the fewest reads of at most ``max_registers``, the most even split winning ties. For the RH56DFTP:
    tip + nail, each pad alone, thumb tip + nail, thumb middle + pad, palm: 11 reads.
    """
    too_big = [p.name for p in layout.patches if p.n > max_registers]
    if too_big:
        raise ValueError(f"max_registers: expected at least the largest patch's count, got {max_registers} "
                         f"({too_big} are bigger)")
    plan = []
    for _, run in itertools.groupby(layout.patches, key=lambda p: p.finger):
        run = list(run)
        bounds = _split([p.n for p in run], max_registers)
        for a, b in zip(bounds, bounds[1:]):
            plan.append((run[a].address, sum(p.n for p in run[a:b]), [p.name for p in run[a:b]]))
    return plan
