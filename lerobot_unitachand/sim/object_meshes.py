"""Procedural meshes of the library's non-primitive objects (bananas, pears, mugs, bottles, a duck, ...).

The meshes are our own (no third-party assets): this module generates them and ``datasets_cfg/meshes/`` ships
the output so that loading the library never runs a boolean or a sweep. Regenerate after editing a generator::

    .venv/bin/python -m lerobot_unitachand.sim.object_meshes [OUT_DIR]

Frames: metres, origin at the centre of the mesh's axis-aligned bounding box; solids of revolution have
their axis along +z (the opening of a cup up, the stalk of a pear up); the banana and the handle of the mug
lie in the x-z plane (handle towards +x), the duck and the bear face +x with their top at +z. Every mesh is
a closed, outward-oriented manifold (the object library rejects anything else). The OBJ text is written
with fixed precision (1 µm) so that regeneration is byte-for-byte reproducible.
"""

import sys
from pathlib import Path

import numpy as np
import trimesh

from lerobot_unitachand.paths import cfg_dir

MESH_DIR = "meshes"
SECTIONS = 40  # facets around an axis of revolution or a swept tube


def chaikin(points: np.ndarray, iterations: int, closed: bool = False) -> np.ndarray:
    """Corner-cutting subdivision of a polyline (an open one keeps its endpoints): rounds corners, no overshoot."""
    p = np.asarray(points, dtype=np.float64)
    for _ in range(iterations):
        a, b = (p, np.roll(p, -1, axis=0)) if closed else (p[:-1], p[1:])
        p = np.stack([0.75 * a + 0.25 * b, 0.25 * a + 0.75 * b], axis=1).reshape(-1, p.shape[1])
        if not closed:
            p = np.vstack([a[:1], p, b[-1:]])
    return p


def _oriented(vertices: np.ndarray, faces: np.ndarray) -> trimesh.Trimesh:
    """A closed mesh with outward normals (flips the winding if the signed volume came out negative)."""
    mesh = trimesh.Trimesh(vertices, faces, process=False)
    if mesh.volume < 0:
        mesh = trimesh.Trimesh(vertices, faces[:, ::-1], process=False)
    return mesh


def _ring_faces(n_rings: int, n: int, offset: int = 0, wrap: bool = False) -> np.ndarray:
    """Quads (two triangles each) between consecutive rings of n vertices, ring i starting at offset + i*n
    (and from the last ring back to the first if `wrap`)."""
    i, j = np.meshgrid(np.arange(n_rings if wrap else n_rings - 1), np.arange(n), indexing="ij")
    a = offset + i * n + j
    b = offset + i * n + (j + 1) % n
    c, d = offset + (a - offset + n) % (n_rings * n), offset + (b - offset + n) % (n_rings * n)
    return np.concatenate([np.stack([a, b, d], -1), np.stack([a, d, c], -1)], axis=1).reshape(-1, 3)


def _capped(rings: np.ndarray, start: np.ndarray, end: np.ndarray) -> trimesh.Trimesh:
    """Rings (K, n, 3) closed by a fan to the point `start` before the first ring and `end` after the last."""
    k, n, _ = rings.shape
    vertices = np.vstack([start[None], rings.reshape(-1, 3), end[None]])
    j = np.arange(n)
    first = np.stack([np.zeros(n, int), 1 + (j + 1) % n, 1 + j], -1)
    last_ring = 1 + (k - 1) * n
    last = np.stack([np.full(n, len(vertices) - 1), last_ring + j, last_ring + (j + 1) % n], -1)
    return _oriented(vertices, np.vstack([first, _ring_faces(k, n, offset=1), last]))


def revolve(profile_rz, smooth: int = 2, sections: int = SECTIONS, closed: bool = False) -> trimesh.Trimesh:
    """Solid of revolution about z from a (r, z) polyline.

    An open polyline starts and ends on the axis (r = 0); it may fold back (a cup: outside up, rim, inside
    down), which gives a cavity. A `closed` polygon stays off the axis (a ring). `smooth` rounds the corners
    (Chaikin iterations).
    """
    p = chaikin(profile_rz, smooth, closed)
    inner = p if closed else p[1:-1]
    if np.any(inner[:, 0] <= 0) or not (closed or p[0, 0] == p[-1, 0] == 0):
        raise ValueError("profile: an open profile must start and end on the axis (r = 0), r > 0 elsewhere")
    theta = 2 * np.pi * np.arange(sections) / sections
    rings = np.stack([inner[:, :1] * np.cos(theta), inner[:, :1] * np.sin(theta),
                      np.broadcast_to(inner[:, 1:], (len(inner), sections))], axis=-1)
    if closed:
        return _oriented(rings.reshape(-1, 3), _ring_faces(len(inner), sections, wrap=True))
    return _capped(rings, np.array([0, 0, p[0, 1]]), np.array([0, 0, p[-1, 1]]))


def sweep(centreline, radii, plane_normal=(0.0, 1.0, 0.0), ridges: tuple[int, float] = (0, 0.0),
          sections: int = SECTIONS) -> trimesh.Trimesh:
    """Tube of varying radius along a planar centreline (K, 3), closed by flat caps.

    `plane_normal` is the normal of the curve's plane; `ridges` = (count, amplitude) modulates the
    cross-section radius by (1 + amplitude cos(count θ)) (a banana's blunt edges).
    """
    c = np.asarray(centreline, dtype=np.float64)
    tangent = np.gradient(c, axis=0)
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    b = np.asarray(plane_normal, dtype=np.float64)
    normal = np.cross(b, tangent)
    theta = 2 * np.pi * np.arange(sections) / sections
    count, amplitude = ridges
    r = np.asarray(radii)[:, None] * (1 + amplitude * np.cos(count * theta))[None]
    rings = c[:, None] + r[..., None] * (np.cos(theta)[None, :, None] * normal[:, None]
                                         + np.sin(theta)[None, :, None] * b[None, None])
    return _capped(rings, c[0], c[-1])


def ellipsoid(centre, radii, subdivisions: int = 3) -> trimesh.Trimesh:
    sphere = trimesh.creation.icosphere(subdivisions=subdivisions)
    return trimesh.Trimesh(sphere.vertices * np.asarray(radii) + np.asarray(centre), sphere.faces, process=False)


def union(meshes: list[trimesh.Trimesh]) -> trimesh.Trimesh:
    """Boolean union (manifold3d): exact, watertight output."""
    return trimesh.boolean.union(meshes, engine="manifold")


# --- the objects (dimensions in metres; see datasets_cfg/objects.yaml for the physical properties) --------

def banana() -> trimesh.Trimesh:
    """~19 cm medium banana: an arc of radius 13 cm, thick in the middle, a thin stalk, five blunt edges."""
    s = np.linspace(0.0, 1.0, 60)
    angle = np.deg2rad(-40 + 85 * s)
    centreline = np.stack([0.13 * np.sin(angle), np.zeros_like(s), -0.13 * np.cos(angle)], -1)
    body = 0.018 * np.sin(np.pi * np.clip((s - 0.1) / 0.9, 0, 1)) ** 0.45
    radii = np.maximum(body, 0.0045 * (s < 0.5) + 0.003)  # stalk at s < 0.1, blunt tip at s = 1
    return sweep(centreline, radii, ridges=(5, 0.06))


def pear() -> trimesh.Trimesh:
    """10 cm pear: a 7 cm body narrowing into a neck."""
    return revolve([(0, 0), (0.022, 0.0), (0.034, 0.012), (0.036, 0.030), (0.030, 0.052), (0.020, 0.068),
                    (0.016, 0.082), (0.013, 0.094), (0.005, 0.100), (0, 0.100)])


def avocado() -> trimesh.Trimesh:
    """9.5 cm Hass avocado: egg-like with a narrower top."""
    return revolve([(0, 0), (0.022, 0.0), (0.032, 0.014), (0.033, 0.035), (0.028, 0.060), (0.019, 0.080),
                    (0.009, 0.094), (0, 0.095)])


def strawberry() -> trimesh.Trimesh:
    """4 cm strawberry: a rounded cone, point down."""
    return revolve([(0, 0), (0.005, 0.001), (0.012, 0.008), (0.017, 0.021), (0.018, 0.031), (0.014, 0.039),
                    (0.006, 0.041), (0, 0.041)])


def egg() -> trimesh.Trimesh:
    """Hen's egg (57 mm x 43 mm), Hügelschäffer's egg curve: the blunt end down."""
    length, breadth, shift = 0.057, 0.043, 0.0025
    x = np.linspace(-length / 2, length / 2, 25)
    r = breadth / 2 * np.sqrt(np.clip(length**2 - 4 * x**2, 0, None) / (length**2 + 8 * shift * x + 4 * shift**2))
    return revolve(np.stack([r, x + length / 2], -1), smooth=1)


def mug() -> trimesh.Trimesh:
    """300 ml ceramic mug: 82 mm x 95 mm, 4 mm wall, 6 mm base, a C handle towards +x."""
    cup = revolve([(0, 0), (0.038, 0), (0.041, 0.003), (0.041, 0.095), (0.037, 0.095), (0.037, 0.008),
                   (0.035, 0.006), (0, 0.006)], smooth=2)
    z_top, z_bottom, reach = 0.080, 0.025, 0.024
    phi = np.linspace(np.pi / 2, -np.pi / 2, 40)
    x_in, x_out = 0.039, 0.046  # the ends sit inside the wall (37..41 mm)
    arc = np.stack([x_out + reach * np.cos(phi), np.zeros_like(phi),
                    (z_top + z_bottom) / 2 + (z_top - z_bottom) / 2 * np.sin(phi)], -1)
    straight = np.linspace(x_in, x_out, 4)[:-1]
    centreline = np.vstack([np.stack([straight, 0 * straight, z_top + 0 * straight], -1), arc,
                            np.stack([straight[::-1], 0 * straight, z_bottom + 0 * straight], -1)])
    return union([cup, sweep(centreline, np.full(len(centreline), 0.0055), sections=24)])


def paper_cup() -> trimesh.Trimesh:
    """8 oz paper cup, 80/55 mm x 90 mm; the wall is thickened to 2.5 mm so a 1 mm grid resolves it."""
    return revolve([(0, 0), (0.0275, 0), (0.0400, 0.090), (0.0375, 0.090), (0.0252, 0.0035), (0, 0.0035)],
                   smooth=2)


def plastic_cup() -> trimesh.Trimesh:
    """Clear 9 oz plastic cup, 78/52 mm x 95 mm (wall thickened to 2.5 mm like the paper cup)."""
    return revolve([(0, 0), (0.026, 0), (0.039, 0.095), (0.0365, 0.095), (0.0238, 0.003), (0, 0.003)], smooth=2)


def takeaway_coffee() -> trimesh.Trimesh:
    """12 oz takeaway cup with its lid on: a closed tapered body, 90/60 mm x 120 mm."""
    return revolve([(0, 0), (0.030, 0), (0.0305, 0.003), (0.044, 0.105), (0.046, 0.106), (0.046, 0.111),
                    (0.040, 0.117), (0.034, 0.118), (0.034, 0.120), (0, 0.120)], smooth=2)


def yogurt_drink() -> trimesh.Trimesh:
    """65 ml probiotic-drink bottle (38 mm x 95 mm) with its waist."""
    return revolve([(0, 0), (0.017, 0), (0.019, 0.004), (0.019, 0.030), (0.0145, 0.046), (0.018, 0.062),
                    (0.018, 0.076), (0.012, 0.089), (0.011, 0.095), (0, 0.095)])


def glass_juice_bottle() -> trimesh.Trimesh:
    """250 ml glass juice bottle, 58 mm x 150 mm, with its cap."""
    return revolve([(0, 0), (0.027, 0), (0.029, 0.003), (0.029, 0.100), (0.021, 0.124), (0.0145, 0.134),
                    (0.0145, 0.150), (0, 0.150)], smooth=2)


def screwdriver() -> trimesh.Trimesh:
    """20 cm screwdriver: a 6 mm shaft and a 30 mm handle."""
    return revolve([(0, 0), (0.003, 0), (0.003, 0.098), (0.009, 0.102), (0.014, 0.110), (0.015, 0.180),
                    (0.013, 0.198), (0, 0.200)], smooth=2)


def bottle_small() -> trimesh.Trimesh:
    """350 ml PET water bottle: a straight 58 mm body, 165 mm with its cap."""
    return revolve([(0, 0), (0.025, 0), (0.029, 0.004), (0.029, 0.118), (0.022, 0.138), (0.0135, 0.148),
                    (0.0135, 0.152), (0.0155, 0.152), (0.0155, 0.165), (0, 0.165)], smooth=2)


def bottle_grip() -> trimesh.Trimesh:
    """500 ml PET water bottle with a grip waist: 65 mm x 205 mm."""
    return revolve([(0, 0), (0.028, 0), (0.0325, 0.005), (0.0325, 0.068), (0.029, 0.090), (0.0325, 0.112),
                    (0.0325, 0.145), (0.024, 0.172), (0.0135, 0.186), (0.0135, 0.191), (0.0155, 0.191),
                    (0.0155, 0.205), (0, 0.205)], smooth=2)


def bottle_flask() -> trimesh.Trimesh:
    """400 ml HDPE flask: a wide 72 mm body with a short neck, 160 mm."""
    return revolve([(0, 0), (0.030, 0), (0.036, 0.006), (0.036, 0.105), (0.030, 0.128), (0.018, 0.138),
                    (0.018, 0.145), (0.020, 0.145), (0.020, 0.160), (0, 0.160)], smooth=2)


def computer_mouse() -> trimesh.Trimesh:
    """Computer mouse, 62 x 116 x 38 mm: a dome on a flat base (a revolved profile stretched along y)."""
    dome = revolve([(0, 0), (0.029, 0), (0.031, 0.004), (0.031, 0.012), (0.026, 0.027), (0.015, 0.036),
                    (0, 0.038)])
    return trimesh.Trimesh(dome.vertices * [1.0, 0.058 / 0.031, 1.0], dome.faces, process=False)


def rubber_duck() -> trimesh.Trimesh:
    """9 cm bath duck: body, head, beak and tail as overlapping ellipsoids."""
    return union([ellipsoid((0, 0, 0), (0.045, 0.035, 0.027)),
                  ellipsoid((0.025, 0, 0.036), (0.022, 0.021, 0.021)),
                  ellipsoid((0.048, 0, 0.032), (0.011, 0.009, 0.004)),
                  ellipsoid((-0.040, 0, 0.014), (0.012, 0.012, 0.008))])


def plush_bear() -> trimesh.Trimesh:
    """14 cm plush bear: body, head, snout, ears, arms and legs as overlapping ellipsoids."""
    parts = [((0, 0, 0), (0.032, 0.038, 0.045)), ((0, 0, 0.065), (0.030, 0.028, 0.028)),
             ((0.026, 0, 0.060), (0.010, 0.013, 0.010))]
    for side in (-1, 1):
        parts += [((-0.004, side * 0.020, 0.090), (0.007, 0.010, 0.010)),
                  ((0.008, side * 0.040, 0.010), (0.011, 0.013, 0.024)),
                  ((0.018, side * 0.022, -0.040), (0.022, 0.015, 0.014))]
    return union([ellipsoid(c, r) for c, r in parts])


GENERATORS = {f.__name__: f for f in (
    banana, pear, avocado, strawberry, egg, mug, paper_cup, plastic_cup, takeaway_coffee, yogurt_drink,
    glass_juice_bottle, screwdriver, computer_mouse, bottle_small, bottle_grip, bottle_flask, rubber_duck, plush_bear)}


def generate(name: str) -> trimesh.Trimesh:
    """The named mesh, centred on its bounding box."""
    mesh = GENERATORS[name]()
    return trimesh.Trimesh(mesh.vertices - mesh.bounds.mean(axis=0), mesh.faces, process=False)


def obj_text(mesh: trimesh.Trimesh, name: str) -> str:
    """Fixed-precision OBJ (1 µm): reproducible bytes, unlike a float repr."""
    lines = [f"# {name}: generated by lerobot_unitachand.sim.object_meshes (metres)"]
    lines += [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in mesh.vertices]
    lines += [f"f {a} {b} {c}" for a, b, c in mesh.faces + 1]
    return "\n".join(lines) + "\n"


def write_all(out_dir: Path | None = None) -> list[Path]:
    out_dir = Path(out_dir) if out_dir else cfg_dir() / MESH_DIR
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for name in GENERATORS:
        path = out_dir / f"{name}.obj"
        path.write_text(obj_text(generate(name), name))
        paths.append(path)
    return paths


if __name__ == "__main__":
    for written in write_all(sys.argv[1] if len(sys.argv) > 1 else None):
        print(written)
