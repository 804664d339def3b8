"""Inspire taxels as UV quads on the fitted canonical hand (paper §3.1, "robotic hand tactile data projection").

Each taxel is a small rectangle on an Inspire link. Its centre and four corners are carried to the closest
point of the canonical hand (shape β*, posed to match the robot), searching only the canonical regions that
correspond to the taxel's link (``PATCH_REGIONS``), only their palmar side (every Inspire patch is on a
palmar face or a fingertip cap) and only faces facing the same way as the taxel, so a taxel on the robot's
index pad lands on the canonical index pad and never on a neighbouring finger or the nail. The
corners are then restricted to the UV island the centre landed in, so each quad lies in one chart, and
read off in UV by barycentric interpolation.
"""

import numpy as np
import trimesh

from lerobot_unitachand.hand.base import HandModel

# Inspire patch -> canonical regions its taxels may land on. The Inspire fingers have two links: the
# proximal link ~ the proximal phalanx, the intermediate link ~ the middle + distal phalanges. The Inspire
# thumb's pitch and intermediate links span the human thumb's proximal phalanx (MCP -> IP).
PATCH_REGIONS = {"palm": ("palm",), "thumb_tip": ("thumb_distal",), "thumb_nail": ("thumb_distal",),
                 "thumb_middle": ("thumb_middle",), "thumb_pad": ("thumb_middle", "thumb_proximal")}
for _finger in ("index", "middle", "ring", "pinky"):
    PATCH_REGIONS.update({f"{_finger}_tip": (f"{_finger}_distal",), f"{_finger}_nail": (f"{_finger}_middle", f"{_finger}_distal"),
                          f"{_finger}_pad": (f"{_finger}_proximal",)})


def _closest(points: np.ndarray, triangles: np.ndarray, chunk: int = 64) -> tuple[np.ndarray, np.ndarray]:
    """Brute-force closest point of each point on a small triangle set: (face index, closest point)."""
    best_face = np.zeros(len(points), dtype=int)
    best_point = np.zeros_like(points)
    for start in range(0, len(points), chunk):
        p = points[start : start + chunk]
        tri = np.broadcast_to(triangles[None], (len(p),) + triangles.shape).reshape(-1, 3, 3)
        q = trimesh.triangles.closest_point(tri, np.repeat(p, len(triangles), axis=0)).reshape(len(p), len(triangles), 3)
        k = ((q - p[:, None]) ** 2).sum(-1).argmin(1)
        best_face[start : start + chunk] = k
        best_point[start : start + chunk] = q[np.arange(len(p)), k]
    return best_face, best_point


def robot_quads(hand: HandModel, hand_vertices: np.ndarray, taxels, patch_names: list[str]) -> np.ndarray:
    """(N,4,2) UV corners of every taxel.

    hand_vertices: (V,3) posed canonical hand; taxels: positions (N,3), normals (N,3), corners (N,4,3) and
    patch_index (N,) for the same robot pose, in the same hand frame; patch_names[patch_index] names a patch.
    """
    from lerobot_unitachand.tactile.uv_raster import uv_islands

    triangles = hand_vertices[hand.faces]
    normals = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True) + 1e-12
    island_of_uv, _ = uv_islands(hand.faces, hand.uv_faces, len(hand.uv))
    face_island = island_of_uv[hand.uv_faces[:, 0]]
    palmar = hand.vertex_side[hand.faces].mean(1) >= 0
    quads = np.zeros((len(taxels.positions), 4, 2))
    for patch, name in enumerate(patch_names):
        if name not in PATCH_REGIONS:
            raise ValueError(f"robot patch {name!r} has no canonical-region correspondence; add it to PATCH_REGIONS")
        members = np.flatnonzero(taxels.patch_index == patch)
        if len(members) == 0:
            continue
        allowed = np.isin(hand.face_region, [hand.region_id(r) for r in PATCH_REGIONS[name]]) & palmar
        facing = normals @ taxels.normals[members].mean(0) > 0.0
        candidates = np.flatnonzero(allowed & facing)
        if len(candidates) == 0:
            candidates = np.flatnonzero(allowed)
        face, _ = _closest(taxels.positions[members], triangles[candidates])
        centre_island = face_island[candidates[face]]
        for island in np.unique(centre_island):
            group = members[centre_island == island]
            pool = candidates[face_island[candidates] == island]
            corners = taxels.corners[group].reshape(-1, 3)
            corner_face, corner_point = _closest(corners, triangles[pool])
            faces = pool[corner_face]
            bary = trimesh.triangles.points_to_barycentric(triangles[faces], corner_point)
            uv = (hand.uv[hand.uv_faces[faces]] * bary[..., None]).sum(1)
            quads[group] = uv.reshape(len(group), 4, 2)
    return quads
