"""Procedural template (β = 0) of the open canonical hand: skeleton, closed surface, skin weights, UV.

Construction (all in the hand frame of docs/architecture.md; metres):

* Skeleton: 16 MANO-order joints with adult proportions (hand length ≈ 0.19 m wrist to middle tip,
  breadth ≈ 0.085 m; phalanx length ratios after published anthropometry, rounded).
* Surface: the palm is a tube of rings from the wrist cut to the knuckle line, each ring an ``8M``-vertex
  rounded cross-section (palmar row of ``4M+1`` vertices from the ulnar to the radial edge, then ``4M-1``
  dorsal vertices back). At the knuckle line palmar and dorsal rows meet at the three finger webs, which
  splits the palm's open end into four ``2M``-vertex loops: the bases of the finger tubes. The thumb tube
  grows out of a rectangular opening cut around the palm's radial edge whose boundary also has ``2M``
  vertices. Each finger tube is a sequence of elliptical rings along its bones, closed by a rounded cap
  with an apex vertex (the fingertip keypoint). The wrist cut is closed by a fan. Everything is quads
  split into triangles, so the surface is one closed 2-manifold.
* Skin weights: every ring belongs to a bone; weights blend linearly across each joint.
* UV: every face belongs to one chart of :mod:`lerobot_unitachand.hand.atlas` by its grid indices, and its
  corners get chart coordinates from those indices, so the atlas is exact by construction.
"""

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from lerobot_unitachand.hand import atlas
from lerobot_unitachand.hand.base import FINGER_JOINTS

M = 6  # quads per half ring; every finger/thumb ring has 2M vertices
PALM_ROWS = 10  # quad rows from the wrist cut (row 0) to the knuckle line (row PALM_ROWS)
THUMB_HOLE_ROWS = (2, 4)  # palm rows bounding the thumb's opening
THUMB_HOLE_HALF_COLS = 2  # the opening spans palm columns 4M-2 .. 4M+2 around the radial edge
WRIST_Y = -0.008  # the wrist cut lies slightly proximal to the wrist joint

# MCP (or thumb CMC) position, rest direction, phalanx lengths (proximal, middle, distal incl. tip),
# lateral radius of the proximal phalanx (ratio palmar-dorsal / lateral = 0.88; taper 1.0/0.9/0.82)
FINGER_SPECS = {
    "index": dict(base=(0.025, 0.092, 0.0), direction=(0.06, 1.0, 0.0), lengths=(0.040, 0.024, 0.021), radius=0.0092),
    "middle": dict(base=(0.004, 0.095, 0.0), direction=(0.0, 1.0, 0.0), lengths=(0.045, 0.028, 0.022), radius=0.0095),
    "ring": dict(base=(-0.015, 0.090, 0.0), direction=(-0.06, 1.0, 0.0), lengths=(0.042, 0.027, 0.022), radius=0.0090),
    "pinky": dict(base=(-0.032, 0.080, 0.0), direction=(-0.14, 1.0, 0.0), lengths=(0.033, 0.020, 0.019), radius=0.0080),
    "thumb": dict(base=(0.021, 0.020, 0.004), direction=(0.72, 0.64, 0.20), lengths=(0.044, 0.032, 0.028), radius=0.0110),
}
TAPER = (1.0, 0.90, 0.82)
FLATNESS = 0.88
THUMB_PAD_TILT = np.deg2rad(40.0)  # thumb pad faces palmar, turned this much towards the fingers
# palm half thickness (palmar, dorsal) at the wrist and at the knuckles; edges at the wrist (ulnar, radial)
PALM_THICKNESS_WRIST = (0.013, 0.012)
PALM_THICKNESS_KNUCKLE = (0.011, 0.010)
PALM_EDGES_WRIST = (-0.030, 0.027)
PALM_PROFILE_POWER = 3.0  # super-ellipse exponent of the palm cross-section
# chain parameter s of each ring along a finger (0 = MCP, 1 = PIP, 2 = DIP, 3 = tip), after the base ring
FINGER_RING_S = (0.25, 0.5, 0.75, 1.0, 1.33, 1.67, 2.0, 2.3)
THUMB_RING_S = (0.55, 0.8, 1.0, 1.35, 1.7, 2.0, 2.3)
CAP_ANGLES = np.deg2rad((0.0, 35.0, 65.0))  # rings on the fingertip cap (angle from the cap's equator)
JOINT_BLEND = 0.12  # half width (in segment fractions) of the linear weight blend across PIP/DIP-like joints
ORDER = ("pinky", "ring", "middle", "index")  # fingers along the knuckle line, ulnar to radial
REGIONS = ("palm", "dorsum", "wrist") + tuple(f"{f}_{s}" for f in atlas.FINGERS for s in atlas.SEGMENTS)


@dataclass
class Template:
    vertices: np.ndarray  # (V,3)
    faces: np.ndarray  # (F,3)
    face_chart: np.ndarray  # (F,)
    corner_uv: np.ndarray  # (F,3,2)
    vertex_region: np.ndarray  # (V,)
    vertex_side: np.ndarray  # (V,)
    weights: np.ndarray  # (V,16)
    joints: np.ndarray  # (16,3)
    bone_directions: np.ndarray  # (16,3) rest direction of the bone each joint drives (wrist: +y)
    tip_vertex_ids: tuple[int, ...]  # thumb, index, middle, ring, pinky
    # structured grids, for annotating sensors on vertex ids
    palm_grid: np.ndarray  # (PALM_ROWS+1, 8M) vertex ids; -1 inside the thumb opening
    tube_rings: dict[str, list[np.ndarray]] = field(default_factory=dict)  # finger -> ring vertex ids (2M,)
    tube_ring_s: dict[str, list[float]] = field(default_factory=dict)  # finger -> chain parameter per ring


def _unit(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


def skeleton():
    """Rest joints (16,3) in MANO order, each finger's frame (d, n, l) and its chain joint positions."""
    joints = np.zeros((16, 3))
    frames = {}
    for finger, spec in FINGER_SPECS.items():
        d = _unit(spec["direction"])
        if finger == "thumb":
            side = _unit(np.cross([0.0, 0.0, 1.0], d))  # in-plane, pointing from the thumb to the fingers
            n = np.cos(THUMB_PAD_TILT) * np.array([0.0, 0.0, 1.0]) + np.sin(THUMB_PAD_TILT) * side
        else:
            n = np.array([0.0, 0.0, 1.0])
        n = _unit(n - d * (n @ d))
        frames[finger] = (d, n, np.cross(d, n))
        position = np.asarray(spec["base"], dtype=np.float64)
        for joint, length in zip(FINGER_JOINTS[finger], spec["lengths"]):
            joints[joint] = position
            position = position + length * d
    return joints, frames


def _chain_point(finger, s, joints, frames):
    """Point on a finger's bone line at chain parameter s (0 = base joint .. 3 = tip)."""
    d = frames[finger][0]
    seg = min(int(s), 2)
    start = joints[FINGER_JOINTS[finger][seg]]
    return start + (s - seg) * FINGER_SPECS[finger]["lengths"][seg] * d


def _ring(center, frame, r_lat, r_pal, r_dor=None, r_lat_radial=None):
    """2M points of an elliptical ring; j = 0 ulnar(-l), M/2 palmar(+n), M radial(+l), 3M/2 dorsal(-n)."""
    d, n, lat = frame
    psi = np.pi * np.arange(2 * M) / M
    c, s = -np.cos(psi), np.sin(psi)
    lateral = np.where(c < 0, r_lat, r_lat if r_lat_radial is None else r_lat_radial) * c
    normal = np.where(s > 0, r_pal, r_pal if r_dor is None else r_dor) * s
    return center + lateral[:, None] * lat + normal[:, None] * n


def _tube_radii(finger, s):
    """(lateral, palmar-dorsal) radii at chain parameter s: linear taper along the chain."""
    taper = np.interp(s, [0.0, 1.0, 2.0, 3.0], [TAPER[0], TAPER[1], TAPER[2], TAPER[2] * 0.95])
    radius = FINGER_SPECS[finger]["radius"] * taper
    return radius, radius * FLATNESS


class _Builder:
    def __init__(self):
        self.vertices: list[np.ndarray] = []
        self.regions: list[int] = []
        self.sides: list[int] = []
        self.faces: list[tuple[int, int, int]] = []
        self.charts: list[int] = []
        self.uvs: list[np.ndarray] = []
        self.weights: list[np.ndarray] = []

    def add_vertex(self, p, region, side, weights):
        self.vertices.append(np.asarray(p, dtype=np.float64))
        self.regions.append(REGIONS.index(region))
        self.sides.append(side)
        self.weights.append(weights)
        return len(self.vertices) - 1

    def add_quad(self, ids, uvs, chart, outward_hint):
        """Two triangles over the quad ids (a,b,c,d), flipped if needed so the normal points outward."""
        pts = np.array([self.vertices[i] for i in ids])
        normal = np.cross(pts[2] - pts[0], pts[3] - pts[1])
        if normal @ (pts.mean(0) - outward_hint) < 0:
            ids, uvs = ids[::-1], uvs[::-1]
        a, b, c, d = ids
        ua, ub, uc, ud = uvs
        self.add_tri((a, b, c), (ua, ub, uc), chart)
        self.add_tri((a, c, d), (ua, uc, ud), chart)

    def add_tri(self, ids, uvs, chart):
        self.faces.append(tuple(int(i) for i in ids))
        self.uvs.append(np.asarray(uvs, dtype=np.float64))
        self.charts.append(atlas.CHART_NAMES.index(chart))


def _weights(entries):
    w = np.zeros(16)
    for joint, value in entries:
        w[joint] += value
    return w / w.sum()


def _finger_weights(finger, s):
    """Linear blends across the finger's inner joints (s = 1, 2); the base ring is handled by the palm."""
    chain = FINGER_JOINTS[finger]
    seg = min(int(s), 2)
    for joint_s in (1.0, 2.0):
        if abs(s - joint_s) < JOINT_BLEND:
            child = 0.5 + (s - joint_s) / (2 * JOINT_BLEND)
            k = int(joint_s)
            return _weights([(chain[k - 1], 1.0 - child), (chain[k], child)])
    return _weights([(chain[seg], 1.0)])


def _segment_name(s):
    return atlas.SEGMENTS[min(int(s), 2)]


def _knuckle_ring(joints, frames):
    """Base ring (2M points) of each finger at the knuckle line; webs shared by neighbours."""
    bases = {f: joints[FINGER_JOINTS[f][0]] for f in ORDER}
    tp, td = PALM_THICKNESS_KNUCKLE
    rings = {}
    for k, finger in enumerate(ORDER):
        x = bases[finger][0]
        left = (x - bases[ORDER[k - 1]][0]) / 2 if k > 0 else FINGER_SPECS[finger]["radius"] * 1.15
        right = (bases[ORDER[k + 1]][0] - x) / 2 if k < 3 else FINGER_SPECS[finger]["radius"] * 1.15
        rings[finger] = _ring(bases[finger], frames[finger], left, tp, td, right)
    for k in range(3):  # web vertices: average of the two neighbouring lateral points
        web = (rings[ORDER[k]][M] + rings[ORDER[k + 1]][0]) / 2
        rings[ORDER[k]][M] = web
        rings[ORDER[k + 1]][0] = web
    return rings


def _palm_positions(joints, frames):
    """(PALM_ROWS+1, 8M, 3) palm grid positions: super-ellipse rings blending into the knuckle loops."""
    knuckle = np.zeros((8 * M, 3))
    rings = _knuckle_ring(joints, frames)
    for k, finger in enumerate(ORDER):
        ring = rings[finger]
        for j in range(2 * M):
            knuckle[_palm_col(k, j)] = ring[j]
    for web in _WEB_COLS:
        knuckle[8 * M - web] = knuckle[web]
    u = (knuckle[: 4 * M + 1, 0] - knuckle[0, 0]) / (knuckle[4 * M, 0] - knuckle[0, 0])  # lateral fraction
    grid = np.zeros((PALM_ROWS + 1, 8 * M, 3))
    grid[PALM_ROWS] = knuckle
    for r in range(PALM_ROWS):
        f = r / PALM_ROWS
        for c in range(8 * M):
            cp = c if c <= 4 * M else 8 * M - c  # palmar column under this dorsal one
            palmar = c <= 4 * M
            y = WRIST_Y + (knuckle[c, 1] - WRIST_Y) * f
            lo = np.interp(f, [0, 1], [PALM_EDGES_WRIST[0], knuckle[0, 0]])
            hi = np.interp(f, [0, 1], [PALM_EDGES_WRIST[1], knuckle[4 * M, 0]])
            x = lo + u[cp] * (hi - lo)
            t_pal = np.interp(f, [0, 1], [PALM_THICKNESS_WRIST[0], PALM_THICKNESS_KNUCKLE[0]])
            t_dor = np.interp(f, [0, 1], [PALM_THICKNESS_WRIST[1], PALM_THICKNESS_KNUCKLE[1]])
            g = (1.0 - abs(2 * u[cp] - 1) ** PALM_PROFILE_POWER) ** (1 / PALM_PROFILE_POWER)
            z = (t_pal if palmar else -t_dor) * g
            p = np.array([x, y, z])
            blend = f**4
            grid[r, c] = (1 - blend) * p + blend * knuckle[c]
    return grid


_WEB_COLS = tuple(k * M for k in range(1, 4))  # palmar knuckle columns where two fingers meet


def _palm_col(finger_index, j):
    """Palm column of finger ``finger_index``'s base-ring vertex j (see module docstring)."""
    c = finger_index * M + j if j <= M else finger_index * M + (2 * M - j)
    return c if j <= M else 8 * M - c


def _in_hole(r, c):
    (r0, r1), h = THUMB_HOLE_ROWS, THUMB_HOLE_HALF_COLS
    return r0 < r < r1 and abs(c - 4 * M) < h


def _hole_quad(r, c):
    (r0, r1), h = THUMB_HOLE_ROWS, THUMB_HOLE_HALF_COLS
    return r0 <= r < r1 and 4 * M - h <= c < 4 * M + h


def _hole_loop():
    """Palm (row, col) pairs around the thumb opening, as one closed loop."""
    (r0, r1), h = THUMB_HOLE_ROWS, THUMB_HOLE_HALF_COLS
    c0, c1 = 4 * M - h, 4 * M + h
    loop = [(r0, c) for c in range(c0, c1)] + [(r, c1) for r in range(r0, r1)]
    loop += [(r1, c) for c in range(c1, c0, -1)] + [(r, c0) for r in range(r1, r0, -1)]
    return loop


def _palm_weights(r, c, position, joints, hole_points):
    entries = [(0, 1.0)]
    if r == PALM_ROWS:  # knuckle line: half palm, half the finger(s) whose base ring holds it
        owners = [ORDER[k] for k in range(4) for j in range(2 * M) if _palm_col(k, j) == c]
        entries = [(0, 0.5)] + [(FINGER_JOINTS[f][0], 0.5 / len(owners)) for f in owners]
    else:
        for k, finger in enumerate(ORDER):
            cols = {_palm_col(k, j) for j in range(2 * M)}
            if c in cols:
                gap = joints[FINGER_JOINTS[finger][0]][1] - position[1]
                entries.append((FINGER_JOINTS[finger][0], 0.5 * max(0.0, 1.0 - gap / 0.015) / 1.0))
    dist = np.min(np.linalg.norm(hole_points - position, axis=1))
    entries.append((FINGER_JOINTS["thumb"][0], 0.5 * max(0.0, 1.0 - dist / 0.012)))
    return _weights(entries)


def _build_palm(b: _Builder, joints, frames):
    grid_pos = _palm_positions(joints, frames)
    hole_points = np.array([grid_pos[r, c] for r, c in _hole_loop()])
    ids = -np.ones((PALM_ROWS + 1, 8 * M), dtype=int)
    for r in range(PALM_ROWS + 1):
        for c in range(8 * M):
            if _in_hole(r, c):
                continue
            if r == PALM_ROWS and 8 * M - c in _WEB_COLS:
                continue  # pinched web: the dorsal twin is the palmar web vertex
            side = 0 if c in (0, 4 * M) else (1 if c < 4 * M else -1)
            region = "palm" if c <= 4 * M else "dorsum"
            ids[r, c] = b.add_vertex(grid_pos[r, c], region, side, _palm_weights(r, c, grid_pos[r, c], joints, hole_points))
    for web in _WEB_COLS:
        ids[PALM_ROWS, 8 * M - web] = ids[PALM_ROWS, web]
    axis = lambda p: np.array([np.clip(p[0], -0.02, 0.015), p[1], 0.0])  # noqa: E731 - palm's inner axis
    for r in range(PALM_ROWS):
        for c in range(8 * M):
            if _hole_quad(r, c):
                continue
            c2 = (c + 1) % (8 * M)
            quad = (ids[r, c], ids[r, c2], ids[r + 1, c2], ids[r + 1, c])
            chart = "palm" if c < 4 * M else "dorsum"
            uv = []
            for rr, cc in ((r, c), (r, c2), (r + 1, c2), (r + 1, c)):
                cc_local = cc if not (chart == "dorsum" and cc == 0) else 8 * M  # wrap the ulnar edge
                uv.append(atlas.chart_point(chart, ((cc_local - 4 * M) if chart == "dorsum" else cc_local) / (4 * M), rr / PALM_ROWS))
            b.add_quad(quad, uv, chart, axis(grid_pos[r : r + 2, c].mean(0)))
    # wrist cap: a fan around one centre vertex
    ring = grid_pos[0]
    centre = b.add_vertex(ring.mean(0), "wrist", 0, _weights([(0, 1.0)]))
    lo, hi = ring[:, [0, 2]].min(0), ring[:, [0, 2]].max(0)
    to_uv = lambda p: atlas.chart_point("wrist", *((p[[0, 2]] - lo) / (hi - lo)))  # noqa: E731
    for c in range(8 * M):
        c2 = (c + 1) % (8 * M)
        tri, uv = (centre, ids[0, c2], ids[0, c]), (to_uv(ring.mean(0)), to_uv(ring[c2]), to_uv(ring[c]))
        normal = np.cross(grid_pos[0, c2] - ring.mean(0), grid_pos[0, c] - ring.mean(0))
        if normal[1] > 0:  # the cap faces -y
            tri, uv = tri[::-1], uv[::-1]
        b.add_tri(tri, uv, "wrist")
    return ids, grid_pos


def _build_tube(b: _Builder, finger, base_ids, base_s, ring_s, joints, frames):
    """Rings after the base ring, the cap and its apex; faces and UVs of the whole tube."""
    frame = frames[finger]
    rings, ring_s_all = [np.asarray(base_ids)], [base_s]
    lengths = FINGER_SPECS[finger]["lengths"]
    for s in ring_s:
        r_lat, r_pal = _tube_radii(finger, s)
        pts = _ring(_chain_point(finger, s, joints, frames), frame, r_lat, r_pal)
        ids = [b.add_vertex(p, f"{finger}_{_segment_name(s)}", _side(j), _finger_weights(finger, s)) for j, p in enumerate(pts)]
        rings.append(np.array(ids))
        ring_s_all.append(s)
    # fingertip cap: rings on a half ellipsoid of the distal radii, then the apex at the tip
    r_lat, r_pal = _tube_radii(finger, 3.0)
    cap_start = 3.0 - r_pal / lengths[2]
    for angle in CAP_ANGLES:
        s = cap_start + np.sin(angle) * r_pal / lengths[2]
        pts = _ring(_chain_point(finger, s, joints, frames), frame, r_lat * np.cos(angle), r_pal * np.cos(angle))
        ids = [b.add_vertex(p, f"{finger}_distal", _side(j), _finger_weights(finger, 2.9)) for j, p in enumerate(pts)]
        rings.append(np.array(ids))
        ring_s_all.append(s)
    apex = b.add_vertex(_chain_point(finger, 3.0, joints, frames), f"{finger}_distal", 0, _finger_weights(finger, 2.9))
    for k in range(len(rings) - 1):
        seg = _segment_name((ring_s_all[k] + ring_s_all[k + 1]) / 2)
        s0, s1 = _seg_bounds(finger, seg, base_s)
        for j in range(2 * M):
            j2 = (j + 1) % (2 * M)
            chart, jj = _tube_chart(finger, seg, j)
            quad = (rings[k][j], rings[k][j2], rings[k + 1][j2], rings[k + 1][j])
            uv = [atlas.chart_point(chart, (jx - jj) / M, (sx - s0) / (s1 - s0)) for jx, sx in
                  ((j, ring_s_all[k]), (j + 1, ring_s_all[k]), (j + 1, ring_s_all[k + 1]), (j, ring_s_all[k + 1]))]
            centre = _chain_point(finger, np.clip((ring_s_all[k] + ring_s_all[k + 1]) / 2, 0, 3), joints, frames)
            b.add_quad(quad, uv, chart, centre)
    last, s_last = rings[-1], ring_s_all[-1]
    s0, s1 = _seg_bounds(finger, "distal", base_s)
    inner = _chain_point(finger, s_last, joints, frames)
    for j in range(2 * M):
        j2 = (j + 1) % (2 * M)
        chart, jj = _tube_chart(finger, "distal", j)
        tri = (last[j], last[j2], apex)
        uv = (atlas.chart_point(chart, (j - jj) / M, (s_last - s0) / (s1 - s0)),
              atlas.chart_point(chart, (j + 1 - jj) / M, (s_last - s0) / (s1 - s0)),
              atlas.chart_point(chart, (j + 0.5 - jj) / M, 1.0))
        pts = np.array([b.vertices[i] for i in tri])
        if np.cross(pts[1] - pts[0], pts[2] - pts[0]) @ (pts.mean(0) - inner) < 0:
            tri, uv = tri[::-1], uv[::-1]
        b.add_tri(tri, uv, chart)
    return rings, ring_s_all, apex


def _seg_bounds(finger, segment, base_s):
    k = atlas.SEGMENTS.index(segment)
    return (max(float(k), base_s) if k == 0 else float(k)), float(k + 1)


def _tube_chart(finger, segment, j):
    """Chart of the quad starting at ring column j, and the column where that chart's u starts."""
    return (f"{finger}_{segment}_palmar", 0) if j < M else (f"{finger}_{segment}_dorsal", M)


def _side(j):
    return 0 if j % M == 0 else (1 if j < M else -1)


def _align_loop(loop_points, centre, frame):
    """Order the thumb opening's loop so that index j sits at the ring angle of j (see :func:`_ring`)."""
    _, n, lat = frame
    rel = loop_points - centre
    angles = np.arctan2(rel @ n, -(rel @ lat)) % (2 * np.pi)
    target = np.pi * np.arange(2 * M) / M
    best = None
    for direction in (1, -1):
        for shift in range(2 * M):
            order = [(shift + direction * j) % (2 * M) for j in range(2 * M)]
            err = np.sum(1 - np.cos(angles[order] - target))
            if best is None or err < best[0]:
                best = (err, order)
    return best[1]


def _orient_outward(faces, corner_uv, vertices):
    """Make the winding consistent by flood fill over shared edges, then outward (positive volume).

    The per-quad outward hints get almost every face right; the flood fill fixes the few thin faces where
    a local hint is ambiguous, and keeps each face's corner UVs in step with its vertex order.
    """
    edge_faces = {}
    for i, f in enumerate(faces):
        for a, b in ((f[0], f[1]), (f[1], f[2]), (f[2], f[0])):
            edge_faces.setdefault(frozenset((a, b)), []).append(i)
    flip = np.zeros(len(faces), dtype=bool)
    seen = np.zeros(len(faces), dtype=bool)
    seen[0], stack = True, [0]
    while stack:
        i = stack.pop()
        f = faces[i][::-1] if flip[i] else faces[i]
        for a, b in ((f[0], f[1]), (f[1], f[2]), (f[2], f[0])):
            for k in edge_faces[frozenset((a, b))]:
                if seen[k]:
                    continue
                g = faces[k]
                same_direction = any((g[n], g[(n + 1) % 3]) == (a, b) for n in range(3))
                flip[k], seen[k] = same_direction, True
                stack.append(k)
    faces, corner_uv = faces.copy(), corner_uv.copy()
    faces[flip], corner_uv[flip] = faces[flip][:, ::-1], corner_uv[flip][:, ::-1]
    tri = vertices[faces]
    if np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum() < 0:
        faces, corner_uv = faces[:, ::-1].copy(), corner_uv[:, ::-1].copy()
    return faces, corner_uv


@lru_cache(maxsize=1)
def build_template() -> Template:
    joints, frames = skeleton()
    b = _Builder()
    palm_ids, palm_pos = _build_palm(b, joints, frames)
    tube_rings, tube_s, tips = {}, {}, {}
    for k, finger in enumerate(ORDER):
        base = np.array([palm_ids[PALM_ROWS, _palm_col(k, j)] for j in range(2 * M)])
        tube_rings[finger], tube_s[finger], tips[finger] = _build_tube(b, finger, base, 0.0, FINGER_RING_S, joints, frames)
    loop = _hole_loop()
    loop_ids = np.array([palm_ids[r, c] for r, c in loop])
    loop_pts = np.array([palm_pos[r, c] for r, c in loop])
    order = _align_loop(loop_pts, _chain_point("thumb", 0.2, joints, frames), frames["thumb"])
    tube_rings["thumb"], tube_s["thumb"], tips["thumb"] = _build_tube(b, "thumb", loop_ids[order], 0.15, THUMB_RING_S, joints, frames)
    faces, corner_uv = _orient_outward(np.array(b.faces, dtype=np.int64), np.array(b.uvs), np.array(b.vertices))
    bone_dirs = np.tile([0.0, 1.0, 0.0], (16, 1))
    for finger in atlas.FINGERS:
        bone_dirs[list(FINGER_JOINTS[finger])] = frames[finger][0]
    return Template(
        vertices=np.array(b.vertices), faces=faces, face_chart=np.array(b.charts), corner_uv=corner_uv, vertex_region=np.array(b.regions), vertex_side=np.array(b.sides, dtype=np.int8),
        weights=np.array(b.weights), joints=joints, bone_directions=bone_dirs,
        tip_vertex_ids=tuple(tips[f] for f in atlas.FINGERS), palm_grid=palm_ids, tube_rings=tube_rings, tube_ring_s=tube_s,
    )
