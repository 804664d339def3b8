"""The object library: SDFs (analytic and voxel-grid), the shipped meshes, the YAML library and its validation."""

import copy
from dataclasses import fields
from pathlib import Path

import numpy as np
import pytest
import trimesh
import yaml

from lerobot_unitachand.paths import cfg_dir
from lerobot_unitachand.sim import object_meshes
from lerobot_unitachand.sim.objects import (
    EMPTY, SOFT_MAX_STIFFNESS, SimObject, load_object_library, object_pose_sdf)
from lerobot_unitachand.sim.sdf import Box, Capsule, Cylinder, Ellipsoid, Mesh, Sphere, Torus, Tube

RNG = np.random.default_rng(0)
X, Y, Z = np.eye(3)


@pytest.fixture(autouse=True)
def _private_cache(tmp_path_factory, monkeypatch):
    """SDF grids are built fresh into a per-session folder, never read from a developer's cache."""
    monkeypatch.setenv("UNITACHAND_CACHE_DIR", str(tmp_path_factory.getbasetemp() / "cache"))


@pytest.fixture(scope="module")
def library():
    return load_object_library()


# --- analytic SDFs ---------------------------------------------------------------------------------------------

PRIMITIVES = [Sphere(0.04), Ellipsoid((0.03, 0.04, 0.05)), Box((0.06, 0.04, 0.02), rounding=0.004),
              Box((0.03, 0.03, 0.03)), Cylinder(0.03, 0.10, rounding=0.005), Capsule(0.01, 0.10),
              Tube(0.02, 0.05, 0.04, rounding=0.003), Torus(0.04, 0.01)]

# (shape, point, exact signed distance, outward normal or None where several are valid); exact to 1e-12 m
KNOWN = [
    (Sphere(0.04), 0 * X, -0.04, None), (Sphere(0.04), 0.04 * X, 0.0, X), (Sphere(0.04), -0.05 * Z, 0.01, -Z),
    (Ellipsoid((0.03, 0.04, 0.05)), 0 * X, -0.03, X), (Ellipsoid((0.03, 0.04, 0.05)), 0.04 * X, 0.01, X),
    (Ellipsoid((0.03, 0.04, 0.05)), -0.04 * Y, 0.0, -Y), (Ellipsoid((0.03, 0.04, 0.05)), 0.045 * Z, -0.005, Z),
    (Box((0.06, 0.04, 0.02), 0.004), 0 * X, -0.01, Z), (Box((0.06, 0.04, 0.02), 0.004), 0.035 * X, 0.005, X),
    (Box((0.06, 0.04, 0.02), 0.004), -0.025 * Y, 0.005, -Y), (Box((0.06, 0.04, 0.02), 0.004), 0.03 * X, 0.0, X),
    # beyond a rounded corner: distance to the corner sphere's centre (0.026, 0.016, 0.006) minus 0.004
    (Box((0.06, 0.04, 0.02), 0.004), np.array([0.036, 0.026, 0.016]), np.sqrt(3) * 0.01 - 0.004,
     np.ones(3) / np.sqrt(3)),
    (Cylinder(0.03, 0.10, 0.005), 0 * X, -0.03, None), (Cylinder(0.03, 0.10, 0.005), 0.04 * Y, 0.01, Y),
    (Cylinder(0.03, 0.10, 0.005), -0.06 * Z, 0.01, -Z), (Cylinder(0.03, 0.10, 0.005), 0.02 * X + 0.04 * Z, -0.01, None),
    (Capsule(0.01, 0.10), 0 * X, -0.01, None), (Capsule(0.01, 0.10), 0.06 * Z, 0.01, Z),
    (Capsule(0.01, 0.10), 0.02 * X + 0.03 * Z, 0.01, X), (Capsule(0.01, 0.10), -0.05 * Z, 0.0, -Z),
    (Tube(0.02, 0.05, 0.04, 0.003), 0.035 * X, -0.015, None), (Tube(0.02, 0.05, 0.04, 0.003), 0.01 * Y, 0.01, -Y),
    (Tube(0.02, 0.05, 0.04, 0.003), 0.06 * X, 0.01, X), (Tube(0.02, 0.05, 0.04, 0.003), 0.035 * X + 0.03 * Z, 0.01, Z),
    (Torus(0.04, 0.01), 0.04 * X, -0.01, None), (Torus(0.04, 0.01), 0 * X, 0.03, None),
    (Torus(0.04, 0.01), 0.06 * Y, 0.01, Y), (Torus(0.04, 0.01), 0.04 * X + 0.02 * Z, 0.01, Z),
]


@pytest.mark.parametrize("shape, point, distance, normal", KNOWN)
def test_known_distances(shape, point, distance, normal):
    d, n = shape.sdf(point[None])
    assert d[0] == pytest.approx(distance, abs=1e-12)
    assert np.linalg.norm(n[0]) == pytest.approx(1.0)
    if normal is not None:
        np.testing.assert_allclose(n[0], normal, atol=1e-9)


def _near_surface(shape, count=2000, offset=0.005):
    """Points within `offset` of the surface: surface samples pushed along their normals."""
    surface, _ = trimesh.sample.sample_surface(shape.surface_mesh(), count, seed=1)
    _, normal = shape.sdf(surface)
    return surface + RNG.uniform(-offset, offset, (count, 1)) * normal


@pytest.mark.parametrize("shape", PRIMITIVES, ids=lambda s: s.kind)
def test_primitive_normals_unit_outward_and_gradient(shape):
    points = RNG.uniform(-1.2, 1.2, (3000, 3)) * shape.bounding_radius
    d, n = shape.sdf(points)
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-12)
    if shape.kind != "ellipsoid":  # its normal is the implicit function's gradient, not the approximation's
        _assert_gradient(shape, points, n)
    # outward: stepping along the normal from a surface point (a facet's centre, projected) leaves the object
    surface = shape.surface_mesh().triangles_center
    for _ in range(3):
        d, ns = shape.sdf(surface)
        surface = surface - d[:, None] * ns
    assert np.all(shape.sdf(surface + 1e-4 * ns)[0] > 0) and np.all(shape.sdf(surface - 1e-4 * ns)[0] < 0)


def _assert_gradient(shape, points, n):
    """The normal is the SDF's gradient (central differences; creases of the distance field aside)."""
    eps = 1e-6
    grad = np.stack([shape.sdf(points + eps * e)[0] - shape.sdf(points - eps * e)[0] for e in np.eye(3)], 1) / (2 * eps)
    agree = np.einsum("ij,ij->i", grad, n) > 1 - 1e-4
    assert agree.mean() > 0.99


@pytest.mark.parametrize("shape", PRIMITIVES, ids=lambda s: s.kind)
def test_primitive_surface_mesh_volume_and_distances(shape):
    """The render mesh is closed and on the zero level set; volume and near-surface distances agree with it."""
    mesh = shape.surface_mesh()
    assert mesh.is_watertight and mesh.volume > 0
    assert np.abs(shape.sdf(mesh.vertices)[0]).max() < 1e-9
    assert mesh.volume == pytest.approx(shape.volume, rel=0.015)  # the tessellation is slightly inside
    assert np.linalg.norm(mesh.vertices, axis=1).max() == pytest.approx(shape.bounding_radius, rel=0.01)
    if shape.kind == "ellipsoid":
        return  # approximate by design: test_ellipsoid_error
    points = _near_surface(shape)
    exact = -trimesh.proximity.signed_distance(mesh, points)  # trimesh: positive inside
    np.testing.assert_allclose(shape.sdf(points)[0], exact, atol=2e-4)  # the tessellation's chord error


@pytest.mark.parametrize("radii", [(0.04, 0.04, 0.036), (0.0275, 0.0275, 0.037), (0.04, 0.033, 0.055),
                                   (0.02, 0.03, 0.04), (0.04, 0.04, 0.02)])
def test_ellipsoid_error(radii):
    """The documented bound: within 5 mm, ≤ 6 % of |d| inside, ≤ 4 % outside, normals within 12°, aspect ≤ 2."""
    r = np.array(radii)
    u = RNG.normal(size=(20000, 3))
    surface = u / np.linalg.norm(u, axis=1, keepdims=True) * r
    normal = surface / r**2
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    # inward offsets stay below the smallest radius of curvature (min r² / max r >= 5 mm here): exact distance
    offset = RNG.uniform(-0.005, 0.005, len(surface))
    d, n = Ellipsoid(radii).sdf(surface + offset[:, None] * normal)
    rel = np.abs(d - offset) / np.maximum(np.abs(offset), 1e-9)
    assert rel[offset < -1e-6].max() <= 0.06 and rel[offset > 1e-6].max() <= 0.04
    assert np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", n, normal), -1, 1))).max() <= 12


@pytest.mark.parametrize("make, field", [
    (lambda: Sphere(-0.01), "size.radius"), (lambda: Box((0.01, 0.02)), "size.extents"),
    (lambda: Box((0.02, 0.02, 0.02), rounding=0.02), "size.rounding"),
    (lambda: Capsule(0.02, 0.03), "size.length"), (lambda: Tube(0.05, 0.04, 0.02), "size.inner_radius"),
    (lambda: Torus(0.01, 0.02), "size.minor_radius"), (lambda: Ellipsoid((0.01, 0.01, 0.03)), "size.radii")])
def test_shape_parameters_checked(make, field):
    with pytest.raises(ValueError, match=field):
        make()


def test_points_checked():
    with pytest.raises(ValueError, match=r"points: expected shape \(N, 3\)"):
        Sphere(0.01).sdf(np.zeros((4, 2)))


# --- mesh SDFs -------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["banana", "mug", "rubber_duck"])  # smooth; thin walls + cavity + handle; union
def test_mesh_sdf_matches_exact(library, name):
    """Against trimesh's exact signed distance within 5 mm of the surface: p99 ≤ 0.4 voxel, max ≤ 0.65 voxel;
    the sign agrees wherever |d| > 0.4 voxel (trilinear interpolation rounds creases and thin walls)."""
    obj = library.get(name)
    voxel, mesh = obj.geometry.voxel, obj.geometry.mesh
    surface, face = trimesh.sample.sample_surface(mesh, 3000, seed=2)
    points = surface + RNG.uniform(-0.005, 0.005, (len(surface), 1)) * mesh.face_normals[face]
    exact = -trimesh.proximity.signed_distance(mesh, points)
    d, n = obj.sdf(points)
    error = np.abs(d - exact) / voxel
    assert np.percentile(error, 99) <= 0.4 and error.max() <= 0.65
    assert np.all((np.sign(d) == np.sign(exact)) | (np.abs(exact) <= 0.4 * voxel))
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-6)
    # outward: the normal at a surface sample agrees with the face normal (creases aside)
    _, ns = obj.sdf(surface)
    assert np.mean(np.einsum("ij,ij->i", ns, mesh.face_normals[face]) > 0.9) > 0.97


@pytest.mark.parametrize("name", ["banana", "mug"])
def test_mesh_sdf_beyond_the_grid(library, name):
    """Far outside the grid the distance is an estimate: positive, within 25 % (no contact happens there)."""
    obj = library.get(name)
    mesh = obj.geometry.mesh
    directions = RNG.normal(size=(500, 3))
    points = directions / np.linalg.norm(directions, axis=1, keepdims=True) * RNG.uniform(0.12, 0.3, (500, 1))
    exact = -trimesh.proximity.signed_distance(mesh, points)
    d, _ = obj.sdf(points)
    assert np.all(d > 0) and np.all(np.abs(d - exact) <= 0.25 * exact)


def test_mesh_grid_cache_round_trip(library):
    geometry = library.get("egg").geometry
    fresh = Mesh(file=geometry.file, voxel=geometry.voxel)  # a new instance: its grid comes from the disk cache
    points = RNG.uniform(-0.03, 0.03, (500, 3))
    np.testing.assert_array_equal(fresh.sdf(points)[0], geometry.sdf(points)[0])


def test_shipped_meshes_equal_the_generators():
    shipped = cfg_dir() / object_meshes.MESH_DIR
    assert sorted(p.stem for p in shipped.glob("*.obj")) == sorted(object_meshes.GENERATORS)
    for name in object_meshes.GENERATORS:
        generated = object_meshes.obj_text(object_meshes.generate(name), name)
        assert (shipped / f"{name}.obj").read_text() == generated, f"regenerate {name}.obj (object_meshes.py)"


# --- the library -----------------------------------------------------------------------------------------------

def test_paired_set_spans_the_categories(library):
    paired = library.subset("paired")
    assert len(paired) >= 50
    categories = {o.category for o in paired}
    assert {"fruit", "drink", "toy", "daily"} <= categories
    assert all(sum(o.category == c for o in paired) >= 10 for c in ("fruit", "drink", "toy", "daily"))
    assert any(o.shape == "mesh" for o in paired) and len({o.shape for o in paired}) >= 6


def test_task_sets(library):
    sets = library.sets
    classification = sets["classification"]
    assert len(classification) == 10 and EMPTY in classification
    assert not set(classification) & set(sets["paired"])
    for name in ("softhard_seen", "softhard_unseen"):
        labels = sorted(o.softness for o in library.subset(name))
        assert labels == ["hard", "hard", "soft", "soft"]
    assert not set(sets["softhard_seen"]) & set(sets["softhard_unseen"])
    assert len(library.subset("locating")) == 1
    pairs = library.bottle_pairs()
    assert len(pairs) == 3
    for empty, full in pairs:
        assert empty.geometry == full.geometry and empty.color == full.color
        assert empty.mass == empty.fill.shell_mass and empty.fill.shell_mass == full.fill.shell_mass
        assert full.mass == pytest.approx(full.fill.shell_mass + full.fill.capacity * 1000.0)  # water


def test_softness_is_derived_from_stiffness_only(library):
    assert "softness" not in {f.name for f in fields(SimObject)}
    for obj in library.objects.values():
        assert obj.softness == ("soft" if obj.stiffness < SOFT_MAX_STIFFNESS else "hard")


def test_every_object_is_physical(library):
    for obj in library.objects.values():
        assert obj.volume > 0 and obj.bounding_radius < 0.15
        low, high = obj.bounds
        assert np.all(low < 0) and np.all(high > 0)
        if obj.shape not in ("tube", "torus", "mesh"):  # the centre of a solid primitive is inside
            assert obj.sdf(np.zeros((1, 3)))[0][0] < 0
    with pytest.raises(KeyError, match="did you mean"):
        library.get("banan")


def test_object_pose_sdf(library):
    obj = library.get("soda_can_330")
    rotation, _ = np.linalg.qr(RNG.normal(size=(3, 3)))
    rotation *= np.sign(np.linalg.det(rotation))
    pose = np.eye(4)
    pose[:3, :3], pose[:3, 3] = rotation, [0.3, -0.1, 0.05]
    local = RNG.uniform(-0.08, 0.08, (200, 3))
    d_local, n_local = obj.sdf(local)
    d, n = object_pose_sdf(obj, pose, local @ rotation.T + pose[:3, 3])
    np.testing.assert_allclose(d, d_local, atol=1e-12)
    np.testing.assert_allclose(n, n_local @ rotation.T, atol=1e-12)
    with pytest.raises(ValueError, match="pose: expected a rigid"):
        object_pose_sdf(obj, np.diag([2.0, 1, 1, 1]), local)
    with pytest.raises(ValueError, match=r"pose: expected a \(4, 4\)"):
        object_pose_sdf(obj, np.eye(3), local)


# --- validation: every error names the entry and the field ------------------------------------------------------

def _ball(name, **fields_):
    entry = {"name": name, "category": "toy", "shape": "sphere", "size": {"radius": 0.03}, "stiffness": 1000,
             "mass": 0.05, "friction": 0.5, "color": [0.5, 0.5, 0.5]}
    entry.update(fields_)
    return entry


def _bottle(name, level, color=(0.7, 0.8, 0.9), height=0.2):
    return {"name": name, "category": "bottle", "shape": "cylinder", "size": {"radius": 0.03, "height": height},
            "stiffness": 3000, "friction": 0.4, "color": list(color),
            "fill": {"shell_mass": 0.02, "capacity": 4e-4, "level": level}}


def _minimal_library():
    """A valid library exercising every set rule: 4 paired, 9 unseen classification objects, 2 + 2 soft/hard."""
    objects = [_ball(f"seen_{i}") for i in range(4)] + [_ball(f"unseen_{i}") for i in range(9)]
    objects += [_ball("hard_0", stiffness=50000), _ball("hard_1", stiffness=50000)]
    objects += [_bottle(f"b{i}_{state}", level) for i in range(3) for state, level in (("empty", 0.0), ("full", 1.0))]
    return {"categories": ["toy", "bottle"], "objects": objects, "sets": {
        "paired": [f"seen_{i}" for i in range(4)],
        "classification": [f"unseen_{i}" for i in range(9)] + [EMPTY],
        "softhard_seen": ["seen_0", "seen_1", "hard_0", "hard_1"],
        "bottles": [f"b{i}_{s}" for i in range(3) for s in ("empty", "full")],
        "locating": ["seen_0"]}}


def _load(tmp_path, data):
    path = tmp_path / "objects.yaml"
    path.write_text(yaml.safe_dump(data))
    return load_object_library(path)


def _open_box_obj(path: Path):
    box = trimesh.creation.box(extents=(0.02, 0.02, 0.02))
    path.parent.mkdir(parents=True, exist_ok=True)
    trimesh.Trimesh(box.vertices, box.faces[:-1]).export(path)  # one triangle missing


def test_minimal_library_loads(tmp_path):
    library = _load(tmp_path, _minimal_library())
    assert len(library.objects) == 21 and library.get("b0_full").mass == pytest.approx(0.42)


def _entry(data, name):
    return next(o for o in data["objects"] if o["name"] == name)


MUTATIONS = {
    "unknown shape": (lambda d: _entry(d, "seen_0").update(shape="blob"), r"object 'seen_0': shape: unknown 'blob'"),
    "missing size": (lambda d: _entry(d, "seen_0").update(size={}), r"object 'seen_0': size.radius: missing"),
    "unknown size": (lambda d: _entry(d, "seen_0")["size"].update(radiu=1), r"object 'seen_0': size.radiu: unknown"),
    "mass <= 0": (lambda d: _entry(d, "seen_1").update(mass=0), r"object 'seen_1': mass: expected > 0"),
    "stiffness <= 0": (lambda d: _entry(d, "seen_1").update(stiffness=-5), r"object 'seen_1': stiffness: expected > 0"),
    "friction > 2": (lambda d: _entry(d, "seen_2").update(friction=2.5), r"object 'seen_2': friction: expected"),
    "friction < 0": (lambda d: _entry(d, "seen_2").update(friction=-0.1), r"object 'seen_2': friction: expected"),
    "mass in grams": (lambda d: _entry(d, "seen_2").update(mass=50), r"object 'seen_2': mass: .* SI units"),
    "bad color": (lambda d: _entry(d, "seen_3").update(color=[1, 2, 0]), r"object 'seen_3': color: expected"),
    "unknown category": (lambda d: _entry(d, "seen_3").update(category="food"), r"object 'seen_3': category: unknown"),
    "unknown field": (lambda d: _entry(d, "seen_3").update(weight=1), r"object 'seen_3': weight: unknown field"),
    "missing field": (lambda d: _entry(d, "seen_3").pop("friction"), r"object 'seen_3': friction: missing"),
    "mass and fill": (lambda d: _entry(d, "b0_full").update(mass=0.4), r"object 'b0_full': mass: give either"),
    "fill too big": (lambda d: _entry(d, "b0_full")["fill"].update(capacity=1e-3), r"object 'b0_full': fill.capacity"),
    "missing mesh": (lambda d: _entry(d, "seen_0").update(shape="mesh", size={"file": "meshes/none.obj"}),
                     r"object 'seen_0': size.file: mesh file .*none.obj not found"),
    "open mesh": (lambda d: _entry(d, "seen_0").update(shape="mesh", size={"file": "meshes/open.obj"}),
                  r"object 'seen_0': size.file: mesh .*open.obj is not watertight"),
    "duplicate": (lambda d: d["objects"].append(_ball("seen_1")), r"object 'seen_1' \(entry #21\): name: duplicate"),
    "unknown in set": (lambda d: d["sets"]["paired"].append("seen_9"), r"set 'paired': 'seen_9' is not an object"),
    "classification seen": (lambda d: d["sets"]["paired"].append("unseen_4"),
                            r"set 'classification': \['unseen_4'\] also in set 'paired'"),
    "classification size": (lambda d: d["sets"]["classification"].remove(EMPTY),
                            r"set 'classification': expected 9 objects and 'empty'"),
    "softhard balance": (lambda d: d["sets"].update(softhard_seen=["seen_0", "seen_1", "seen_2", "hard_1"]),
                         r"set 'softhard_seen': expected 2 soft and 2 hard"),
    "bottle geometry": (lambda d: _entry(d, "b1_full")["size"].update(height=0.21),
                        r"set 'bottles': pair \('b1_empty', 'b1_full'\): size: the two must share the geometry"),
    "bottle colour": (lambda d: _entry(d, "b2_empty").update(color=[0.1, 0.2, 0.3]),
                      r"set 'bottles': pair \('b2_empty', 'b2_full'\): color: the two must look alike"),
    "bottle order": (lambda d: d["sets"].update(bottles=["b0_full", "b0_empty", "b1_empty", "b1_full", "b2_empty",
                                                          "b2_full"]),
                     r"set 'bottles': pair \('b0_full', 'b0_empty'\): fill: expected the first empty"),
}


@pytest.mark.parametrize("case", list(MUTATIONS))
def test_validation_errors_name_entry_and_field(tmp_path, case):
    _open_box_obj(tmp_path / "meshes" / "open.obj")
    data = copy.deepcopy(_minimal_library())
    mutate, message = MUTATIONS[case]
    mutate(data)
    with pytest.raises(ValueError, match=r"^objects.yaml: " + message):
        _load(tmp_path, data)


def test_user_mesh_relative_to_the_yaml(tmp_path):
    """A lab's own object: a closed mesh next to its YAML, referenced by a relative path."""
    mesh_path = tmp_path / "meshes" / "cube.obj"
    mesh_path.parent.mkdir()
    trimesh.creation.box(extents=(0.04, 0.04, 0.04)).export(mesh_path)
    data = _minimal_library()
    data["objects"].append(_ball("lab_cube", shape="mesh", size={"file": "meshes/cube.obj", "voxel": 0.002}))
    cube = _load(tmp_path, data).get("lab_cube")
    d, n = cube.sdf(np.array([[0.0, 0.0, 0.0], [0.03, 0.0, 0.0]]))
    np.testing.assert_allclose(d, [-0.02, 0.01], atol=2e-4)
    np.testing.assert_allclose(n[1], X, atol=1e-3)
