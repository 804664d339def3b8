"""The simulator's object library: what the hands touch, and the object sets of the paper's tasks.

An object is a shape (``sim.sdf``) plus the physical properties the contact model reads: surface stiffness,
damping, mass, friction. Nothing else reaches a reading: a task label such as ``softness`` is derived from
those properties (stiffness against ``SOFT_MAX_STIFFNESS``), never stored, and the simulator never reads it.

The library is ``datasets_cfg/objects.yaml``; a lab adds an object with an entry (and, for a mesh, a closed
mesh file in metres, its path relative to the YAML file)::

    categories: [fruit, drink, toy, daily, bottle]
    objects:
      - name: orange              # lower-case identifier, unique
        category: fruit
        shape: sphere             # sphere ellipsoid box cylinder capsule tube torus mesh
        size: {radius: 0.038}     # the shape's parameters (sim.sdf), metres; mesh: {file: meshes/x.obj, voxel: 0.0015}
        stiffness: 2000           # N/m, effective contact stiffness of the surface
        damping: 20               # N·s/m, optional (default stiffness × DEFAULT_DAMPING_TIME)
        mass: 0.20                # kg; a container gives `fill` instead and its mass follows
        friction: 0.7             # Coulomb μ in [0, 2]
        color: [1.0, 0.55, 0.0]   # RGB in [0, 1], for rendering
      - name: water_bottle_full
        ...
        fill: {shell_mass: 0.018, capacity: 5.0e-4, level: 1.0}   # kg, m³, 0..1; density: 1000 kg/m³ (water)
    sets:
      paired: [orange, ...]       # any named list of objects; the sets in SET_RULES are checked against the paper

Every error names the entry and the field.
"""

import difflib
import re
from dataclasses import MISSING, dataclass, fields
from pathlib import Path

import numpy as np
import trimesh
import yaml

from lerobot_unitachand.paths import cfg_file
from lerobot_unitachand.sim.sdf import SHAPES, Shape, as_points

DEFAULT_LIBRARY = "objects.yaml"
# Soft: stiffness below 5 kN/m. A fingertip pressing 5 N sinks > 1 mm into a soft object, visibly and
# tactually; the library's soft objects (foams, plush, ripe fruit, empty thin-walled bottles) sit at
# 200-4000 N/m and its hard ones (firm fruit, cans, wood, plastic, glass, full bottles) at >= 6000 N/m: the
# threshold is in the middle of the gap.
SOFT_MAX_STIFFNESS = 5000.0  # N/m
DEFAULT_DAMPING_TIME = 0.01  # s: damping = stiffness × this (Kelvin-Voigt); foams set their own, longer
DENSITY_RANGE = (5.0, 20000.0)  # kg/m³: outside, a mass or a size is almost surely not in SI units
EMPTY = "empty"  # the classification set's "nothing in hand" class; not an object
NAME = re.compile(r"[a-z][a-z0-9_]*")


@dataclass(frozen=True)
class Fill:
    """Liquid in a container: the same container looks identical empty or full, and weighs differently."""

    shell_mass: float  # kg, the empty container
    capacity: float  # m³ of liquid when full
    level: float  # fraction filled, 0 (empty) .. 1 (full)
    density: float = 1000.0  # kg/m³ (water)

    @property
    def mass(self) -> float:
        return self.shell_mass + self.level * self.capacity * self.density


@dataclass(frozen=True)
class SimObject:
    name: str
    category: str
    geometry: Shape
    stiffness: float  # N/m
    mass: float  # kg (with a fill: shell + liquid)
    friction: float  # Coulomb μ
    color: tuple[float, float, float]
    damping: float  # N·s/m
    fill: Fill | None = None

    def __post_init__(self):
        def fail(field: str, message: str):
            raise ValueError(f"object {self.name!r}: {field}: {message}")

        if not (isinstance(self.name, str) and NAME.fullmatch(self.name)) or self.name == EMPTY:
            fail("name", f"expected a lower-case identifier other than {EMPTY!r}")
        for field, low, unit in (("stiffness", 0.0, "N/m"), ("mass", 0.0, "kg")):
            if not getattr(self, field) > low:
                fail(field, f"expected > 0 {unit}, got {getattr(self, field)!r}")
        if not self.damping >= 0:
            fail("damping", f"expected >= 0 N·s/m, got {self.damping!r}")
        if not 0 <= self.friction <= 2:
            fail("friction", f"expected a Coulomb coefficient in [0, 2], got {self.friction!r}")
        if len(self.color) != 3 or not all(0 <= c <= 1 for c in self.color):
            fail("color", f"expected 3 values in [0, 1] (RGB), got {self.color!r}")
        if self.fill is not None:
            self._check_fill(fail)
        density = self.mass / self.volume
        if not DENSITY_RANGE[0] <= density <= DENSITY_RANGE[1]:
            fail("mass", f"{self.mass:.4g} kg in {self.volume * 1e6:.4g} cm³ is {density:.4g} kg/m³, outside "
                         f"{DENSITY_RANGE}: are the mass (kg) and the size (m) in SI units?")

    def _check_fill(self, fail):
        f = self.fill
        for field in ("shell_mass", "capacity", "density"):
            if not getattr(f, field) > 0:
                fail(f"fill.{field}", f"expected > 0, got {getattr(f, field)!r}")
        if not 0 <= f.level <= 1:
            fail("fill.level", f"expected a fraction in [0, 1], got {f.level!r}")
        if f.capacity >= self.volume:
            fail("fill.capacity", f"{f.capacity:.4g} m³ does not fit in the shape's {self.volume:.4g} m³")
        if not np.isclose(self.mass, f.mass, rtol=1e-9, atol=0):
            fail("mass", f"expected the fill's shell + liquid = {f.mass:.6g} kg, got {self.mass!r}")

    @property
    def shape(self) -> str:
        return self.geometry.kind

    @property
    def size(self) -> dict:
        """The shape's parameters (metres; a mesh: its file and grid spacing)."""
        return {f.name: getattr(self.geometry, f.name) for f in fields(self.geometry)}

    @property
    def softness(self) -> str:
        """'soft' or 'hard', from the stiffness alone (SOFT_MAX_STIFFNESS); a task label, not a physical input."""
        return "soft" if self.stiffness < SOFT_MAX_STIFFNESS else "hard"

    def sdf(self, points) -> tuple[np.ndarray, np.ndarray]:
        """Points (N, 3) in the object frame -> signed distance (N,) (negative inside), outward normal (N, 3)."""
        return self.geometry.sdf(points)

    def surface_mesh(self) -> trimesh.Trimesh:
        return self.geometry.surface_mesh()

    @property
    def volume(self) -> float:
        return self.geometry.volume

    @property
    def bounding_radius(self) -> float:
        """Largest distance from the object-frame origin to the surface (m)."""
        return self.geometry.bounding_radius

    @property
    def bounds(self) -> np.ndarray:
        """(2, 3) axis-aligned bounds in the object frame (m)."""
        return self.geometry.bounds


def object_pose_sdf(obj: SimObject, pose, points_world) -> tuple[np.ndarray, np.ndarray]:
    """SDF of `obj` placed at `pose` (4x4 rigid transform, object frame -> world).

    World points (N, 3) in; signed distance (N,) and world-frame outward normals (N, 3) out.
    """
    pose = np.asarray(pose, dtype=np.float64)
    if pose.shape != (4, 4):
        raise ValueError(f"pose: expected a (4, 4) homogeneous transform, got shape {pose.shape}")
    rotation, translation = pose[:3, :3], pose[:3, 3]
    if not np.allclose(rotation.T @ rotation, np.eye(3), atol=1e-6) or np.linalg.det(rotation) <= 0:
        raise ValueError("pose: expected a rigid transform (orthonormal rotation, det +1, no scale)")
    distance, normal = obj.sdf((as_points(points_world) - translation) @ rotation)
    return distance, normal @ rotation.T


# --- the task sets -------------------------------------------------------------------------------------------

CLASSIFICATION_OBJECTS = 9  # paper appendix C: ten classes, nine objects and "empty"
SOFTHARD_PER_CLASS = 2  # two soft and two hard objects, seen and unseen alike
BOTTLE_PAIRS = 3  # three look-alike pairs, each listed as [empty, full]


def _softhard(name: str, names: list[str], objects: dict[str, SimObject], sets: dict) -> None:
    soft = [n for n in names if objects[n].softness == "soft"]
    hard = [n for n in names if objects[n].softness == "hard"]
    if len(soft) != SOFTHARD_PER_CLASS or len(hard) != SOFTHARD_PER_CLASS:
        raise ValueError(f"set {name!r}: expected {SOFTHARD_PER_CLASS} soft and {SOFTHARD_PER_CLASS} hard objects "
                         f"(soft: stiffness < {SOFT_MAX_STIFFNESS:g} N/m), got soft {soft}, hard {hard}")
    other = {"softhard_seen": "softhard_unseen", "softhard_unseen": "softhard_seen"}[name]
    shared = sorted(set(names) & set(sets.get(other, [])))
    if shared:
        raise ValueError(f"set {name!r}: {shared} also in set {other!r} (unseen objects must differ from seen ones)")


def _classification(name: str, names: list[str], objects: dict[str, SimObject], sets: dict) -> None:
    things = [n for n in names if n != EMPTY]
    if EMPTY not in names or len(things) != CLASSIFICATION_OBJECTS:
        raise ValueError(f"set {name!r}: expected {CLASSIFICATION_OBJECTS} objects and {EMPTY!r}, got {names}")
    seen = sorted(set(things) & set(sets.get("paired", [])))
    if seen:
        raise ValueError(f"set {name!r}: {seen} also in set 'paired' (classification objects must be unseen "
                         "in the paired data)")


def _bottles(name: str, names: list[str], objects: dict[str, SimObject], sets: dict) -> None:
    if len(names) != 2 * BOTTLE_PAIRS:
        raise ValueError(f"set {name!r}: expected {BOTTLE_PAIRS} pairs listed as [empty, full, ...], got {names}")
    for empty, full in zip(names[::2], names[1::2]):
        a, b = objects[empty], objects[full]
        pair = f"set {name!r}: pair ({empty!r}, {full!r})"
        if a.fill is None or a.fill.level != 0 or b.fill is None or b.fill.level != 1:
            raise ValueError(f"{pair}: fill: expected the first empty (level 0) and the second full (level 1)")
        if a.geometry != b.geometry:
            raise ValueError(f"{pair}: size: the two must share the geometry, got {a.size} and {b.size}")
        if a.color != b.color:
            raise ValueError(f"{pair}: color: the two must look alike, got {a.color} and {b.color}")


def _locating(name: str, names: list[str], objects: dict[str, SimObject], sets: dict) -> None:
    if len(names) != 1:
        raise ValueError(f"set {name!r}: expected the one object of the ObjectLocating task, got {names}")


SET_RULES = {"classification": _classification, "softhard_seen": _softhard, "softhard_unseen": _softhard,
             "bottles": _bottles, "locating": _locating}


def check_sets(objects: dict[str, SimObject], sets: dict[str, list[str]]) -> None:
    for name, names in sets.items():
        if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
            raise ValueError(f"set {name!r}: expected a list of object names, got {names!r}")
        if len(set(names)) != len(names):
            raise ValueError(f"set {name!r}: lists {sorted({n for n in names if names.count(n) > 1})} twice")
        for n in names:
            if n not in objects and not (n == EMPTY and name == "classification"):
                raise ValueError(f"set {name!r}: {n!r} is not an object of the library{_suggest(n, objects)}")
        if name in SET_RULES:
            SET_RULES[name](name, names, objects, sets)


def _suggest(name: str, known) -> str:
    close = difflib.get_close_matches(name, list(known), n=3)
    return f" (did you mean {', '.join(close)}?)" if close else ""


@dataclass(frozen=True)
class ObjectLibrary:
    objects: dict[str, SimObject]
    sets: dict[str, list[str]]
    categories: tuple[str, ...]
    source: Path | None = None

    def __post_init__(self):
        check_sets(self.objects, self.sets)

    def get(self, name: str) -> SimObject:
        if name not in self.objects:
            raise KeyError(f"unknown object {name!r}{_suggest(name, self.objects)}")
        return self.objects[name]

    def subset(self, set_name: str) -> list[SimObject]:
        """The objects of a set, in order ("empty" in the classification set is no object and is skipped)."""
        if set_name not in self.sets:
            raise KeyError(f"unknown set {set_name!r}; the library has {sorted(self.sets)}")
        return [self.objects[n] for n in self.sets[set_name] if n != EMPTY]

    def object_id(self, name: str) -> int:
        """A stable integer id: the object's position in the library file."""
        self.get(name)
        return list(self.objects).index(name)

    def bottle_pairs(self) -> list[tuple[SimObject, SimObject]]:
        """The bottles set as (empty, full) pairs."""
        bottles = self.subset("bottles")
        return list(zip(bottles[::2], bottles[1::2]))


# --- loading -------------------------------------------------------------------------------------------------

OBJECT_FIELDS = {"name", "category", "shape", "size", "stiffness", "damping", "mass", "friction", "color", "fill"}
REQUIRED_FIELDS = ("name", "category", "shape", "size", "stiffness", "friction", "color")


def _number(value, field: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{field}: expected a number, got {value!r}")
    return float(value)


def _dataclass_args(cls, data, field: str, what: str, base_dir: Path) -> dict:
    """YAML mapping -> keyword arguments of `cls` (a shape or Fill): every key known, every required one given."""
    if not isinstance(data, dict):
        raise ValueError(f"{field}: expected a mapping, got {data!r}")
    params = {f.name: f for f in fields(cls)}
    for key in data:
        if key not in params:
            raise ValueError(f"{field}.{key}: unknown for {what} (expected {', '.join(params)})")
    args = {}
    for key, param in params.items():
        if key not in data:
            if param.default is MISSING:
                raise ValueError(f"{field}.{key}: missing ({what} needs {', '.join(params)})")
            continue
        value = data[key]
        if key == "file":
            args[key] = (base_dir / str(value)).resolve()
        elif isinstance(value, list):
            args[key] = tuple(_number(v, f"{field}.{key}") for v in value)
        else:
            args[key] = _number(value, f"{field}.{key}")
    return args


def _parse_object(entry, base_dir: Path, categories: list[str]) -> SimObject:
    if not isinstance(entry, dict):
        raise ValueError(f"expected a mapping, got {entry!r}")
    for key in entry:
        if key not in OBJECT_FIELDS:
            raise ValueError(f"{key}: unknown field (expected {', '.join(sorted(OBJECT_FIELDS))})")
    for key in REQUIRED_FIELDS:
        if key not in entry:
            raise ValueError(f"{key}: missing")
    if entry["category"] not in categories:
        raise ValueError(f"category: unknown {entry['category']!r} (the library's categories: {categories})")
    if entry["shape"] not in SHAPES:
        raise ValueError(f"shape: unknown {entry['shape']!r} (expected one of {', '.join(SHAPES)})")
    shape = SHAPES[entry["shape"]]
    geometry = shape(**_dataclass_args(shape, entry["size"], "size", f"a {shape.kind}", base_dir))
    fill = Fill(**_dataclass_args(Fill, entry["fill"], "fill", "a fill", base_dir)) if "fill" in entry else None
    if (fill is None) == ("mass" not in entry):
        raise ValueError("mass: give either mass or fill (a container's mass follows from its fill)")
    stiffness = _number(entry["stiffness"], "stiffness")
    color = entry["color"]
    if not isinstance(color, list):
        raise ValueError(f"color: expected [r, g, b] in [0, 1], got {color!r}")
    return SimObject(
        name=entry["name"], category=entry["category"], geometry=geometry, stiffness=stiffness,
        mass=fill.mass if fill else _number(entry["mass"], "mass"), friction=_number(entry["friction"], "friction"),
        color=tuple(_number(c, "color") for c in color),
        damping=_number(entry.get("damping", stiffness * DEFAULT_DAMPING_TIME), "damping"), fill=fill)


def load_object_library(path: str | Path | None = None) -> ObjectLibrary:
    """Parse and validate an object library (default: ``datasets_cfg/objects.yaml``)."""
    path = Path(path) if path is not None else cfg_file(DEFAULT_LIBRARY)
    try:
        return _parse_library(yaml.safe_load(path.read_text()), path)
    except ValueError as exc:
        raise ValueError(f"{path.name}: {exc}") from exc


def _parse_library(data, path: Path) -> ObjectLibrary:
    keys = set(data) if isinstance(data, dict) else set()
    if not {"categories", "objects"} <= keys or keys - {"categories", "objects", "sets"}:
        raise ValueError("expected a mapping with 'categories', 'objects' and optionally 'sets'")
    categories = data["categories"]
    if not isinstance(categories, list) or not all(isinstance(c, str) for c in categories):
        raise ValueError(f"categories: expected a list of names, got {categories!r}")
    entries = data["objects"]
    if not isinstance(entries, list):
        raise ValueError("objects: expected a list of entries")
    objects = {}
    for index, entry in enumerate(entries):
        named = isinstance(entry, dict) and isinstance(entry.get("name"), str)
        label = f"object {entry['name']!r}" if named else f"object #{index}"
        if named and entry["name"] in objects:
            raise ValueError(f"{label} (entry #{index}): name: duplicate of an earlier entry")
        try:
            obj = _parse_object(entry, path.parent, categories)
        except ValueError as exc:
            message = str(exc)
            raise ValueError(message if message.startswith("object ") else f"{label}: {message}") from exc
        objects[obj.name] = obj
    sets = data.get("sets") or {}
    if not isinstance(sets, dict):
        raise ValueError("sets: expected a mapping of set name -> list of object names")
    return ObjectLibrary(objects=objects, sets=dict(sets), categories=tuple(categories), source=path)
