"""Signed distance functions of the object shapes: analytic primitives and voxel-grid meshes.

Every shape maps points in its own frame (metres, origin at the shape's centre, axis of symmetry +z) to
``(distance (N,), normal (N, 3))``: distance < 0 inside; normal = the SDF's gradient, i.e. the outward unit
normal of the nearest surface point. The contact model evaluates ~1200 points per frame over thousands of
frames, so everything here is a handful of vectorised numpy operations (no per-point Python).

Accuracy (all exact except):
- ``Ellipsoid``: Quílez's first-order approximation ``d = k0 (k0 - 1) / k1`` (k0 = |p/r|, k1 = |p/r²|), normal
  ∇(|p/r|); exact on the surface, for a sphere, and to first order near the surface. Within 5 mm of the
  surface the error is ≤ 1 % of |d| up to aspect 1.35:1 (the lemon), ≤ 2 % at 1.67:1 (the mango), ≤ 6 %
  inside / 4 % outside at 2:1, normals within 12° (tested); aspects above MAX_ELLIPSOID_ASPECT are refused.
- ``Mesh``: trilinear interpolation of a signed-distance grid (``voxel`` spacing): exact distances near the
  surface, sampled; error ≪ voxel on smooth parts, up to ~voxel/2 at creases and in walls thinner than
  a few voxels. Beyond the grid (padded by 4 voxels) the distance is estimated through the nearest surface
  point of the grid's boundary: positive and within ~20 % (there is no contact there).
"""

import hashlib
import logging
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import ClassVar

import numpy as np
import trimesh
from scipy import ndimage
from scipy.spatial import cKDTree

from lerobot_unitachand.paths import cache_dir
from lerobot_unitachand.sim.object_meshes import revolve

log = logging.getLogger(__name__)

MAX_EXTENT = 0.5  # m: a hand-held object; a larger mesh is almost surely in millimetres
MAX_ELLIPSOID_ASPECT = 2.0


def as_points(points) -> np.ndarray:
    p = np.asarray(points, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"points: expected shape (N, 3) in metres, got {p.shape}")
    return p


def _unit(v: np.ndarray, fallback: np.ndarray) -> np.ndarray:
    """Rows of v normalised; rows of (near) zero length become `fallback` (a degenerate point's normal)."""
    norm = np.sqrt(np.einsum("ij,ij->i", v, v))[:, None]
    ok = norm > 1e-12
    return np.where(ok, v / np.where(ok, norm, 1.0), fallback)


def _sign(x: np.ndarray) -> np.ndarray:
    return np.where(x < 0, -1.0, 1.0)


def _radial(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Distance from the z axis and the unit radial direction in x-y ((1, 0) on the axis)."""
    r = np.hypot(p[:, 0], p[:, 1])
    return r, _unit(p[:, :2], np.array([1.0, 0.0]))


def _rounded_box(q: np.ndarray, half, rounding: float) -> tuple[np.ndarray, np.ndarray]:
    """SDF of a k-dimensional box (half-extents `half`, edges rounded by `rounding`) at q ≥ 0 (first orthant).

    Returns the distance and its gradient in q's coordinates. Boxes (q = |p|), cylinders (q = (r, |z|)),
    capsules (a cylinder rounded by its radius) and tubes (q = (|r - r_mid|, |z|)) are all this.
    """
    e = q - (np.asarray(half) - rounding)
    outside = np.maximum(e, 0.0)
    outer = np.linalg.norm(outside, axis=1)
    d = outer + np.minimum(e.max(axis=1), 0.0) - rounding
    face = np.eye(q.shape[1])[e.argmax(axis=1)]  # deep inside: the normal of the nearest face
    grad = np.where(outer[:, None] > 1e-12, outside / np.maximum(outer, 1e-300)[:, None], face)
    return d, grad


def _check(shape, name: str, count: int = 1) -> np.ndarray:
    """The size parameter `name` as an array of `count` positive lengths, or a ValueError naming it."""
    value = np.atleast_1d(np.asarray(getattr(shape, name), dtype=np.float64))
    if value.shape != (count,) or not np.all(np.isfinite(value)) or np.any(value <= 0):
        want = "a length" if count == 1 else f"{count} lengths"
        raise ValueError(f"size.{name}: expected {want} > 0 in metres, got {getattr(shape, name)!r}")
    return value


def _check_rounding(rounding: float, limit: float) -> None:
    if not 0 <= rounding <= limit:
        raise ValueError(f"size.rounding: expected 0 <= rounding <= {limit:.4g} m (half the thinnest extent), "
                         f"got {rounding!r}")


def _rounded_outline(r0: float, r1: float, half_height: float, rounding: float, on_axis: bool) -> np.ndarray:
    """(r, z) outline of the rectangle [r0, r1] x [-h, h] with rounded corners, counter-clockwise.

    `on_axis`: the open half-profile of a solid (from (0, -h) to (0, h), only the outer corners rounded).
    """
    h, rho = half_height, rounding
    corners = [(r1 - rho, -h + rho), (r1 - rho, h - rho), (r0 + rho, h - rho), (r0 + rho, -h + rho)]
    arcs = [np.array(c) + rho * np.stack([np.cos(a), np.sin(a)], -1)
            for c, a in zip(corners, np.deg2rad(np.linspace(-90, 0, 9)) + np.deg2rad(90) * np.arange(4)[:, None])]
    p = np.vstack([[(0, -h)], *arcs[:2], [(0, h)]] if on_axis else arcs)
    step = np.linalg.norm(np.roll(p, -1, axis=0) - p, axis=1)  # to the next point, cyclically
    if on_axis:
        step[-1] = np.inf  # an open profile keeps its end
    p = p[step > 1e-12]  # no rounding (or a capsule's full one) repeats points
    if on_axis:
        p[[0, -1], 0] = 0.0
    return p


class _Analytic:
    """What the analytic shapes share: bounds from half-extents, a render mesh projected onto the surface."""

    @property
    def bounds(self) -> np.ndarray:
        h = np.asarray(self.half_extents)
        return np.stack([-h, h])

    def surface_mesh(self) -> trimesh.Trimesh:
        """A tessellation of the shape's zero level set (for rendering): a base mesh, Newton-projected."""
        mesh = self._base_mesh()
        v = np.array(mesh.vertices, dtype=np.float64)
        for _ in range(4):
            d, n = self.sdf(v)
            v -= d[:, None] * n
        return trimesh.Trimesh(v, mesh.faces, process=False)


@dataclass(frozen=True)
class Sphere(_Analytic):
    radius: float
    kind: ClassVar[str] = "sphere"

    def __post_init__(self):
        _check(self, "radius")

    def sdf(self, points):
        p = as_points(points)
        return np.linalg.norm(p, axis=1) - self.radius, _unit(p, np.array([0.0, 0.0, 1.0]))

    @property
    def volume(self) -> float:
        return 4 / 3 * np.pi * self.radius**3

    @property
    def bounding_radius(self) -> float:
        return self.radius

    @property
    def half_extents(self):
        return (self.radius,) * 3

    def _base_mesh(self):
        return trimesh.creation.icosphere(subdivisions=3, radius=self.radius)


@dataclass(frozen=True)
class Ellipsoid(_Analytic):
    radii: tuple[float, float, float]  # semi-axes along x, y, z
    kind: ClassVar[str] = "ellipsoid"

    def __post_init__(self):
        radii = _check(self, "radii", 3)
        if radii.max() > MAX_ELLIPSOID_ASPECT * radii.min():
            raise ValueError(f"size.radii: expected an aspect ratio <= {MAX_ELLIPSOID_ASPECT} (the approximate "
                             f"distance degrades beyond: use a mesh), got {self.radii!r}")

    def sdf(self, points):
        p = as_points(points)
        r = np.asarray(self.radii)
        k0 = np.linalg.norm(p / r, axis=1)
        grad = p / r**2
        k1 = np.linalg.norm(grad, axis=1)
        centre = k1 < 1e-12  # the nearest surface is along the shortest axis
        d = np.where(centre, -r.min(), k0 * (k0 - 1) / np.maximum(k1, 1e-300))
        return d, _unit(grad, np.eye(3)[r.argmin()])

    @property
    def volume(self) -> float:
        return 4 / 3 * np.pi * float(np.prod(self.radii))

    @property
    def bounding_radius(self) -> float:
        return max(self.radii)

    @property
    def half_extents(self):
        return tuple(self.radii)

    def _base_mesh(self):
        sphere = trimesh.creation.icosphere(subdivisions=3)
        return trimesh.Trimesh(sphere.vertices * np.asarray(self.radii), sphere.faces, process=False)


@dataclass(frozen=True)
class Box(_Analytic):
    extents: tuple[float, float, float]  # full side lengths along x, y, z
    rounding: float = 0.0  # radius of the rounded edges and corners

    kind: ClassVar[str] = "box"

    def __post_init__(self):
        _check_rounding(self.rounding, min(_check(self, "extents", 3)) / 2)

    def sdf(self, points):
        p = as_points(points)
        d, grad = _rounded_box(np.abs(p), self.half_extents, self.rounding)
        return d, grad * _sign(p)

    @property
    def volume(self) -> float:
        x, y, z = np.asarray(self.extents) - 2 * self.rounding  # Steiner: the core box grown by a ball
        r = self.rounding
        return float(x * y * z + 2 * (x * y + y * z + z * x) * r + np.pi * (x + y + z) * r**2 + 4 / 3 * np.pi * r**3)

    @property
    def bounding_radius(self) -> float:
        return float(np.linalg.norm(np.asarray(self.half_extents) - self.rounding) + self.rounding)

    @property
    def half_extents(self):
        return tuple(np.asarray(self.extents) / 2)

    def _base_mesh(self):
        edge = min(max(self.extents) / 12, self.rounding / 2 if self.rounding > 0 else np.inf)
        box = trimesh.creation.box(extents=self.extents)
        return trimesh.Trimesh(*trimesh.remesh.subdivide_to_size(box.vertices, box.faces, max_edge=edge), process=False)


def _revolved_sdf(p: np.ndarray, r_mid: float, half, rounding: float):
    """A rounded rectangle centred at radius r_mid (0: a solid on the axis) revolved about z."""
    r, u = _radial(p)
    offset = r - r_mid
    d, grad = _rounded_box(np.stack([np.abs(offset), np.abs(p[:, 2])], -1), half, rounding)
    normal = np.concatenate([(grad[:, 0] * _sign(offset))[:, None] * u, (grad[:, 1] * _sign(p[:, 2]))[:, None]], 1)
    return d, normal


@dataclass(frozen=True)
class Cylinder(_Analytic):
    radius: float
    height: float  # along z
    rounding: float = 0.0  # radius of the rounded rims

    kind: ClassVar[str] = "cylinder"

    def __post_init__(self):
        _check_rounding(self.rounding, min(_check(self, "radius")[0], _check(self, "height")[0] / 2))

    def sdf(self, points):
        return _revolved_sdf(as_points(points), 0.0, (self.radius, self.height / 2), self.rounding)

    @property
    def volume(self) -> float:
        a, h, r = self.radius - self.rounding, self.height - 2 * self.rounding, self.rounding
        # Pappus on the half profile: core rectangle, top/bottom slabs, two quarter discs at the rims
        return float(2 * np.pi * (h * (a + r) ** 2 / 2 + r * a**2 + a * np.pi * r**2 / 2 + 2 * r**3 / 3))

    @property
    def bounding_radius(self) -> float:
        return float(np.hypot(self.radius - self.rounding, self.height / 2 - self.rounding) + self.rounding)

    @property
    def half_extents(self):
        return (self.radius, self.radius, self.height / 2)

    def _base_mesh(self):
        outline = _rounded_outline(0.0, self.radius, self.height / 2, self.rounding, on_axis=True)
        return revolve(outline, smooth=0, sections=64)


@dataclass(frozen=True)
class Capsule(_Analytic):
    radius: float
    length: float  # total length along z, caps included

    kind: ClassVar[str] = "capsule"

    def __post_init__(self):
        if _check(self, "length")[0] < 2 * _check(self, "radius")[0]:
            raise ValueError(f"size.length: expected >= 2 * radius = {2 * self.radius:.4g} m, got {self.length!r}")

    @cached_property
    def _cylinder(self) -> Cylinder:
        return Cylinder(self.radius, self.length, rounding=self.radius)

    def sdf(self, points):
        return self._cylinder.sdf(points)

    @property
    def volume(self) -> float:
        return self._cylinder.volume

    @property
    def bounding_radius(self) -> float:
        return self.length / 2

    @property
    def half_extents(self):
        return self._cylinder.half_extents

    def _base_mesh(self):
        return self._cylinder._base_mesh()


@dataclass(frozen=True)
class Tube(_Analytic):
    """A thick-walled hollow cylinder (tape roll, toilet-paper roll)."""

    inner_radius: float
    outer_radius: float
    height: float
    rounding: float = 0.0

    kind: ClassVar[str] = "tube"

    def __post_init__(self):
        inner, outer = _check(self, "inner_radius")[0], _check(self, "outer_radius")[0]
        if inner >= outer:
            raise ValueError(f"size.inner_radius: expected < outer_radius = {outer!r} m, got {inner!r}")
        _check_rounding(self.rounding, min((outer - inner) / 2, _check(self, "height")[0] / 2))

    def sdf(self, points):
        half = ((self.outer_radius - self.inner_radius) / 2, self.height / 2)
        return _revolved_sdf(as_points(points), (self.inner_radius + self.outer_radius) / 2, half, self.rounding)

    @property
    def volume(self) -> float:
        wall, r = self.outer_radius - self.inner_radius, self.rounding
        area = wall * self.height - (4 - np.pi) * r**2  # the profile, symmetric about the mid radius
        return float(np.pi * (self.inner_radius + self.outer_radius) * area)

    @property
    def bounding_radius(self) -> float:
        return float(np.hypot(self.outer_radius - self.rounding, self.height / 2 - self.rounding) + self.rounding)

    @property
    def half_extents(self):
        return (self.outer_radius, self.outer_radius, self.height / 2)

    def _base_mesh(self):
        outline = _rounded_outline(self.inner_radius, self.outer_radius, self.height / 2, self.rounding, on_axis=False)
        return revolve(outline, smooth=0, sections=64, closed=True)


@dataclass(frozen=True)
class Torus(_Analytic):
    major_radius: float  # axis (z) to the centre of the tube
    minor_radius: float  # radius of the tube

    kind: ClassVar[str] = "torus"

    def __post_init__(self):
        if _check(self, "minor_radius")[0] >= _check(self, "major_radius")[0]:
            raise ValueError(f"size.minor_radius: expected < major_radius = {self.major_radius!r} m, "
                             f"got {self.minor_radius!r}")

    def sdf(self, points):
        p = as_points(points)
        r, u = _radial(p)
        q = np.stack([r - self.major_radius, p[:, 2]], -1)
        g = _unit(q, np.array([1.0, 0.0]))
        return np.linalg.norm(q, axis=1) - self.minor_radius, np.concatenate([g[:, :1] * u, g[:, 1:]], 1)

    @property
    def volume(self) -> float:
        return 2 * np.pi**2 * self.major_radius * self.minor_radius**2

    @property
    def bounding_radius(self) -> float:
        return self.major_radius + self.minor_radius

    @property
    def half_extents(self):
        return (self.bounding_radius, self.bounding_radius, self.minor_radius)

    def _base_mesh(self):
        a = 2 * np.pi * np.arange(32) / 32
        outline = np.stack([self.major_radius + self.minor_radius * np.cos(a), self.minor_radius * np.sin(a)], -1)
        return revolve(outline, smooth=0, sections=64, closed=True)


# --- meshes: a signed-distance voxel grid --------------------------------------------------------------------

PAD_VOXELS = 4  # grid margin around the mesh's bounds
BAND_VOXELS = 3  # exact point-triangle distances within this many voxels of the surface
CANDIDATES = 8  # triangles tried per band voxel (those of the nearest surface samples)
GRID_VERSION = 1  # bump when the construction changes (invalidates the disk cache)
_CORNERS = np.array(list(np.ndindex(2, 2, 2)))  # (8, 3), in the order of the trilinear weights below


@dataclass(frozen=True, eq=False)
class VoxelGrid:
    origin: np.ndarray  # (3,) position of voxel (0, 0, 0)
    spacing: float
    values: np.ndarray  # (nx, ny, nz, 4) float32: signed distance and its gradient

    @cached_property
    def _channels(self) -> np.ndarray:
        """(4, voxels): gathering along a long last axis is several times faster than (voxels, 4)."""
        return np.ascontiguousarray(self.values.reshape(-1, 4).T)

    def sample(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Trilinear distance and normalised gradient; points beyond the grid extrapolate from its boundary."""
        shape = np.array(self.values.shape[:3])
        u = (p - self.origin) / self.spacing
        uc = np.clip(u, 0, shape - 1)
        i = np.minimum(uc.astype(np.int64), shape - 2)
        f = (uc - i).T
        w = np.stack([1 - f, f], axis=1)  # (3 axes, 2 sides, N)
        weights = (w[0][:, None, None] * w[1][None, :, None] * w[2][None, None, :]).reshape(8, -1)
        strides = np.array([shape[1] * shape[2], shape[2], 1])
        base = i[:, 0] * strides[0] + i[:, 1] * strides[1] + i[:, 2]
        corners = np.take(self._channels, base[None, :] + (_CORNERS @ strides)[:, None], axis=1)  # (4, 8, N)
        out = np.einsum("ckn,kn->cn", corners, weights)
        d, n = out[0], _unit(out[1:].T, np.array([0.0, 0.0, 1.0]))
        beyond = (u - uc) * self.spacing  # non-zero only outside the grid (so outside the object)
        far = np.any(beyond != 0, axis=1)
        if far.any():  # from the clamped point's nearest surface point to p (close to an upper bound)
            v = beyond[far] + d[far, None] * n[far]
            d[far], n[far] = np.linalg.norm(v, axis=1), _unit(v, n[far])
        return d, n


def build_voxel_grid(mesh: trimesh.Trimesh, spacing: float) -> VoxelGrid:
    """Signed distances on a grid over the mesh's bounds: exact near the surface, nearly so far from it.

    Near the surface (within BAND_VOXELS) each voxel takes the nearest of the CANDIDATES triangles whose
    samples are closest to it; farther voxels measure to the closest surface point of their nearest band voxel
    (a Euclidean distance transform finds it), which is exact up to second order. Signs come from ray
    containment, once per band voxel and once per connected region of the rest.
    """
    origin = mesh.bounds[0] - PAD_VOXELS * spacing
    shape = tuple(np.ceil((mesh.bounds[1] - origin) / spacing).astype(int) + PAD_VOXELS + 1)
    axes = [origin[k] + spacing * np.arange(shape[k]) for k in range(3)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3)

    v, f, source = trimesh.remesh.subdivide_to_size(mesh.vertices, mesh.faces, max_edge=spacing, return_index=True)
    samples = v[f].mean(axis=1)
    near = np.zeros(shape, dtype=bool)
    near[tuple(np.round((samples - origin) / spacing).astype(int).T)] = True
    band = ndimage.distance_transform_edt(~near) <= BAND_VOXELS
    band_index = np.flatnonzero(band)

    points = grid[band_index]
    tree = cKDTree(samples)
    closest = np.empty_like(points)
    for start in range(0, len(points), 50_000):
        q = points[start:start + 50_000]
        _, nearest = tree.query(q, k=CANDIDATES)
        tri = mesh.triangles[source[nearest]].reshape(-1, 3, 3)
        cp = trimesh.triangles.closest_point(tri, np.repeat(q, CANDIDATES, axis=0)).reshape(len(q), CANDIDATES, 3)
        best = np.linalg.norm(cp - q[:, None], axis=2).argmin(axis=1)
        closest[start:start + 50_000] = cp[np.arange(len(q)), best]

    row = np.full(grid.shape[0], -1)
    row[band_index] = np.arange(len(band_index))
    nearest_band = ndimage.distance_transform_edt(~band, return_distances=False, return_indices=True)
    nearest_row = row[np.ravel_multi_index(tuple(nearest_band.reshape(3, -1)), shape)]
    dist = np.linalg.norm(grid - closest[nearest_row], axis=1)

    inside = np.zeros(grid.shape[0], dtype=bool)
    inside[band_index] = mesh.contains(points)
    regions = ndimage.label(~band)[0].ravel()
    labels, first = np.unique(regions, return_index=True)  # one voxel of each region decides its sign
    region_inside = np.zeros(labels.max() + 1, dtype=bool)
    region_inside[labels] = mesh.contains(grid[first])
    far = regions > 0
    inside[far] = region_inside[regions[far]]
    sdf = np.where(inside, -dist, dist).reshape(shape)
    values = np.stack([sdf, *np.gradient(sdf, spacing)], axis=-1).astype(np.float32)
    return VoxelGrid(origin=origin, spacing=spacing, values=values)


def cached_voxel_grid(mesh: trimesh.Trimesh, spacing: float) -> VoxelGrid:
    """build_voxel_grid, memoised on disk by content (vertices, faces, spacing, construction version)."""
    key = hashlib.sha256(np.ascontiguousarray(mesh.vertices, dtype=np.float64).tobytes()
                         + np.ascontiguousarray(mesh.faces, dtype=np.int64).tobytes()
                         + repr((spacing, PAD_VOXELS, BAND_VOXELS, CANDIDATES, GRID_VERSION)).encode()).hexdigest()[:20]
    path = cache_dir() / f"objsdf-{key}.npz"
    if path.exists():
        with np.load(path) as data:
            return VoxelGrid(origin=data["origin"], spacing=float(data["spacing"]), values=data["values"])
    log.info("building the %.1f mm SDF grid of a %d-face mesh (cached afterwards)", spacing * 1e3, len(mesh.faces))
    grid = build_voxel_grid(mesh, spacing)
    tmp = path.with_suffix(".tmp.npz")
    np.savez(tmp, origin=grid.origin, spacing=grid.spacing, values=grid.values)
    tmp.replace(path)  # atomic: a crash never leaves a half-written cache entry
    return grid


def _mesh_problem(mesh: trimesh.Trimesh) -> str | None:
    if len(mesh.faces) == 0:
        return "has no faces"
    if not mesh.is_watertight:
        return "is not watertight (it has holes or non-manifold edges)"
    if not mesh.is_winding_consistent:
        return "has inconsistent face winding"
    if mesh.volume <= 0:
        return "is inside out (negative volume): flip its faces"
    if mesh.extents.max() > MAX_EXTENT:
        return f"is {mesh.extents.max():.3g} m across (> {MAX_EXTENT} m): mesh units must be metres"
    return None


def load_mesh(file: Path) -> trimesh.Trimesh:
    """A mesh file as one closed, outward-oriented manifold in metres, or a ValueError naming size.file."""
    try:
        mesh = trimesh.load(file, force="mesh", process=True)
    except Exception as exc:  # trimesh raises many types for unreadable files
        raise ValueError(f"size.file: cannot read mesh {file}: {exc}") from exc
    problem = _mesh_problem(mesh)
    if problem:
        raise ValueError(f"size.file: mesh {file} {problem}")
    return mesh


@dataclass(frozen=True)
class Mesh:
    """A closed triangle mesh (object frame = the file's frame), sampled through a cached SDF voxel grid."""

    file: Path
    voxel: float = 0.0015  # grid spacing (m); walls should be >= ~3 voxels thick

    kind: ClassVar[str] = "mesh"

    def __post_init__(self):
        _check(self, "voxel")
        if not Path(self.file).is_file():
            raise ValueError(f"size.file: mesh file {self.file} not found")
        if self.voxel > self.mesh.extents.min() / 4:
            raise ValueError(f"size.voxel: expected <= a quarter of the mesh's thinnest extent "
                             f"({self.mesh.extents.min() / 4:.4g} m), got {self.voxel!r}")

    @cached_property
    def mesh(self) -> trimesh.Trimesh:
        return load_mesh(Path(self.file))

    @cached_property
    def grid(self) -> VoxelGrid:
        return cached_voxel_grid(self.mesh, self.voxel)

    def sdf(self, points):
        return self.grid.sample(as_points(points))

    @property
    def volume(self) -> float:
        return float(self.mesh.volume)

    @property
    def bounding_radius(self) -> float:
        return float(np.linalg.norm(self.mesh.vertices, axis=1).max())

    @property
    def bounds(self) -> np.ndarray:
        return np.array(self.mesh.bounds)

    def surface_mesh(self) -> trimesh.Trimesh:
        return self.mesh.copy()


SHAPES = {cls.kind: cls for cls in (Sphere, Ellipsoid, Box, Cylinder, Capsule, Tube, Torus, Mesh)}
Shape = Sphere | Ellipsoid | Box | Cylinder | Capsule | Tube | Torus | Mesh
