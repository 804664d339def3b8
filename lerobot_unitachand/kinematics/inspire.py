"""Inspire RH56DFTP (right) model: raw 0..1000 ↔ radians, forward kinematics, keypoints, surface, taxels.

Numpy, batched over leading dimensions. The kinematics come from the same parameter table as the committed
URDF (``inspire_params``; a test checks our FK against yourdfpy on that file), so the model needs no URDF
parsing at run time. Poses are in the hand frame of docs/architecture.md (+x radial, +y distal, +z palmar).
Taxels lie on the link boxes where ``datasets_cfg/inspire_rh56dftp.yaml`` puts them and move rigidly with
their links: their link-frame geometry is built once and only transformed per pose.
"""

import itertools
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import trimesh

from lerobot_unitachand.kinematics import inspire_params as P
from lerobot_unitachand.kinematics.inspire_urdf import URDF_PATH
from lerobot_unitachand.tactile.inspire_layout import AXES, InspireLayout, load_inspire_layout

__all__ = ["URDF_PATH", "THUMB_ROTATION_CONVENTIONS", "InspireHandModel", "InspireTaxels"]

THUMB_ROTATION_CONVENTIONS = ("unitree", "inspire_rh56dftp")
RAW_MAX = 1000.0
DIP_FRACTION = 0.55  # the Inspire fingers have no DIP joint: keypoint this far from the PIP to the tip
LIMIT_TOLERANCE = 2e-3  # rad: dex-retargeting bounds its optimiser by the URDF limits ± 1e-3 (and returns float32)


@dataclass(frozen=True)
class InspireTaxels:
    """The 1062 taxels at one pose or a batch of poses, in tactile-vector order, hand frame, metres."""

    positions: np.ndarray  # (..., 1062, 3) cell centres on the link surface
    normals: np.ndarray  # (..., 1062, 3) unit, outward: the direction contact comes from
    corner_offsets: np.ndarray  # (..., 17, 4, 3) per patch, corner − centre (a patch's cells are congruent)
    areas: np.ndarray  # (1062,) cell areas, m² (rigid links: pose-independent)
    link_names: tuple[str, ...]  # (1062,) the link each taxel rides on
    patch_index: np.ndarray  # (1062,) index into layout.patches

    @cached_property
    def corners(self) -> np.ndarray:
        """(..., 1062, 4, 3) each cell's rectangle, counter-clockwise seen from outside; built on access (large)."""
        return self.positions[..., None, :] + np.take(self.corner_offsets, self.patch_index, axis=-3)


def _runs(link_index: np.ndarray) -> list[tuple[int, slice]]:
    """Contiguous runs of equal link index as (link, slice): one matrix product per run."""
    runs, start = [], 0
    for link, group in itertools.groupby(link_index.tolist()):
        n = len(list(group))
        runs.append((link, slice(start, start + n)))
        start += n
    return runs


def _skew(axis: np.ndarray) -> np.ndarray:
    x, y, z = axis
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def _origin_rotation(rpy) -> np.ndarray:
    """URDF rpy: fixed-axis roll about x, then pitch about y, then yaw about z."""
    (cr, cp, cy), (sr, sp, sy) = np.cos(rpy), np.sin(rpy)
    return np.array([
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ])


class InspireHandModel:
    """The Inspire RH56DFTP right hand as our authored URDF describes it, with its tactile layout.

    ``q6`` is always the 6 actuated joints in radians, Inspire DoF order
    ``[pinky, ring, middle, index, thumb_bend, thumb_rotation]`` (thumb_bend = ``thumb_proximal_pitch_joint``,
    thumb_rotation = ``thumb_proximal_yaw_joint``); q = 0 is the open hand, fingers along +y, palm facing +z.

    Args:
        layout: tactile layout; default: ``load_inspire_layout()``.
        q_ranges: (6, 2) radians that raw 0..1000 spans per DoF, within the URDF limits; default: the limits.
        thumb_rotation_convention: ``"unitree"`` (raw 1000 = thumb not rotated, like every other DoF: open
            hand = all 1000) or ``"inspire_rh56dftp"`` (raw 0 = retracted, 1000 = across the palm).
    """

    dof_names = P.DOF_NAMES
    dof_joint_names = P.DOF_JOINTS
    joint_names = P.MOVING_JOINTS
    link_names = P.LINK_NAMES
    tip_link_names = ("thumb_tip", "index_tip", "middle_tip", "ring_tip", "pinky_tip")
    urdf_path = URDF_PATH

    def __init__(self, layout: InspireLayout | None = None, q_ranges=None,
                 thumb_rotation_convention: str = "unitree"):
        joints = {j.name: j for j in P.JOINTS}
        self.q_limits = np.array([joints[name].limit for name in P.DOF_JOINTS], dtype=float)
        self.q_ranges = self._check_q_ranges(self.q_limits if q_ranges is None else q_ranges)
        if thumb_rotation_convention not in THUMB_ROTATION_CONVENTIONS:
            raise ValueError(f"thumb_rotation_convention: expected one of {THUMB_ROTATION_CONVENTIONS}, "
                             f"got {thumb_rotation_convention!r}")
        self.thumb_rotation_convention = thumb_rotation_convention
        self._raw_increases_with_q = np.array([False] * 5 + [thumb_rotation_convention == "inspire_rh56dftp"])
        self.layout = layout if layout is not None else load_inspire_layout()
        self._build_kinematics(joints)
        self._build_keypoints()
        self._build_surface()
        self._build_taxels()

    # --- raw ↔ radians --------------------------------------------------------------------------------
    def _check_q_ranges(self, q_ranges) -> np.ndarray:
        q_ranges = np.asarray(q_ranges, dtype=float)
        lo, hi = self.q_limits[:, 0] - LIMIT_TOLERANCE, self.q_limits[:, 1] + LIMIT_TOLERANCE
        if (q_ranges.shape != (6, 2) or not np.isfinite(q_ranges).all() or (q_ranges[:, 0] >= q_ranges[:, 1]).any()
                or (q_ranges[:, 0] < lo).any() or (q_ranges[:, 1] > hi).any()):
            raise ValueError(f"q_ranges: expected shape (6, 2) rad with q_min < q_max inside the URDF limits "
                             f"{self.q_limits.tolist()}, got {q_ranges.tolist()}")
        return q_ranges

    def raw_to_q(self, raw) -> np.ndarray:
        """Inspire raw 0..1000 (…, 6) → radians (…, 6); 1000 = open (thumb rotation: see the convention)."""
        raw = _as_dofs(raw, "raw")
        _check_range(raw, np.zeros(6), np.full(6, RAW_MAX), "raw", "", tolerance=0.0)
        fraction_closed = np.where(self._raw_increases_with_q, raw / RAW_MAX, 1.0 - raw / RAW_MAX)
        return self.q_ranges[:, 0] + fraction_closed * (self.q_ranges[:, 1] - self.q_ranges[:, 0])

    def q_to_raw(self, q6) -> np.ndarray:
        """Radians (…, 6) inside ``q_ranges`` → Inspire raw 0..1000 (…, 6), float (the driver rounds)."""
        q6 = _as_dofs(q6, "q6")
        _check_range(q6, *self.q_ranges.T, "q6", " rad (q_ranges)")
        fraction = (np.clip(q6, *self.q_ranges.T) - self.q_ranges[:, 0]) / (self.q_ranges[:, 1] - self.q_ranges[:, 0])
        return RAW_MAX * np.where(self._raw_increases_with_q, fraction, 1.0 - fraction)

    # --- kinematics -----------------------------------------------------------------------------------
    def _build_kinematics(self, joints: dict) -> None:
        index = {name: i for i, name in enumerate(self.link_names)}
        dof = {name: i for i, name in enumerate(P.DOF_JOINTS)}
        self._coupling = np.zeros((len(self.joint_names), 6))  # q12 = coupling @ q6 + offset
        self._offset = np.zeros(len(self.joint_names))
        for k, name in enumerate(self.joint_names):
            source, mult, off = joints[name].mimic or (name, 1.0, 0.0)
            self._coupling[k, dof[source]], self._offset[k] = mult, off
        moving = {name: k for k, name in enumerate(self.joint_names)}
        self._chain = [(index[j.child], index[j.parent], _origin_rotation(j.rpy), np.array(j.xyz),
                        moving.get(j.name, -1)) for j in P.JOINTS]  # walked parent-first
        axes = np.array([joints[name].axis for name in self.joint_names], dtype=float)
        self._axis_k = np.stack([_skew(a) for a in axes])
        self._axis_k2 = self._axis_k @ self._axis_k

    def full_joint_positions(self, q6) -> np.ndarray:
        """(…, 6) actuated → (…, 12) in ``joint_names`` order, the mimic joints from their couplings."""
        q6 = self._as_q6(q6)
        return q6 @ self._coupling.T + self._offset

    def _as_q6(self, q6) -> np.ndarray:
        q6 = _as_dofs(q6, "q6")
        _check_range(q6, *self.q_limits.T, "q6", " rad (joint limits)")
        return q6

    def _frames(self, q6) -> tuple[np.ndarray, np.ndarray, tuple[int, ...]]:
        """Rotations (B, L, 3, 3) and translations (B, L, 3) of every link, batch flattened, plus the batch shape."""
        q12 = self.full_joint_positions(np.zeros(6) if q6 is None else q6)
        batch = q12.shape[:-1]
        q12 = q12.reshape(-1, q12.shape[-1])
        s, c = np.sin(q12)[..., None, None], (1.0 - np.cos(q12))[..., None, None]
        joint_rot = np.eye(3) + s * self._axis_k + c * self._axis_k2  # Rodrigues, (B, 12, 3, 3)
        rot = np.empty((len(q12), len(self.link_names), 3, 3))
        trans = np.empty((len(q12), len(self.link_names), 3))
        rot[:, 0], trans[:, 0] = np.eye(3), 0.0
        for child, parent, origin_rot, origin_xyz, k in self._chain:
            parent_rot = rot[:, parent]
            trans[:, child] = parent_rot @ origin_xyz + trans[:, parent]
            rot[:, child] = parent_rot @ (origin_rot if k < 0 else origin_rot @ joint_rot[:, k])
        return rot, trans, batch

    def link_poses(self, q6=None) -> dict[str, np.ndarray]:
        """Forward kinematics: every link's (…, 4, 4) pose in the hand frame (default q: open)."""
        rot, trans, batch = self._frames(q6)
        poses = np.zeros(rot.shape[:2] + (4, 4))
        poses[..., :3, :3], poses[..., :3, 3], poses[..., 3, 3] = rot, trans, 1.0
        poses = poses.reshape(batch + poses.shape[1:])
        return {name: poses[..., i, :, :] for i, name in enumerate(self.link_names)}

    @staticmethod
    def _place(points: np.ndarray, runs, rot: np.ndarray, trans: np.ndarray) -> np.ndarray:
        """Link-frame points (N, 3) → hand frame (B, N, 3): one GEMM per run of points on one link."""
        batch = len(rot)
        homogeneous = np.concatenate([points, np.ones((len(points), 1))], axis=1)
        out = np.empty((len(points), batch, 3))
        for link, sl in runs:
            transform = np.concatenate([rot[:, link].transpose(2, 0, 1).reshape(3, 3 * batch),
                                        trans[:, link].reshape(1, 3 * batch)])  # [R^T; t] for all poses side by side
            np.matmul(homogeneous[sl], transform, out=out[sl].reshape(-1, 3 * batch))
        return out.transpose(1, 0, 2)

    # --- keypoints ------------------------------------------------------------------------------------
    def _build_keypoints(self) -> None:
        index = {name: i for i, name in enumerate(self.link_names)}
        points = [("hand_base", 0.0), ("thumb_proximal_base", 0.0), ("thumb_proximal", 0.0), ("thumb_distal", 0.0),
                  ("thumb_tip", 0.0)]
        for finger in ("index", "middle", "ring", "pinky"):
            dip = DIP_FRACTION * P.TIP_LENGTH[finger]
            points += [(f"{finger}_proximal", 0.0), (f"{finger}_intermediate", 0.0),
                       (f"{finger}_intermediate", dip), (f"{finger}_tip", 0.0)]
        self._kp_links = np.array([index[link] for link, _ in points])
        self._kp_local = np.array([(0.0, y, 0.0) for _, y in points])

    def keypoints(self, q6=None) -> np.ndarray:
        """21 keypoints (…, 21, 3) in OpenPose order, hand frame, metres (default q: open).

        Correspondence: 0 wrist = ``hand_base`` origin (centre of the wrist mounting face); thumb 1 CMC = yaw
        joint, 2 MCP = pitch joint, 3 IP = ``thumb_distal_joint``, 4 tip = ``thumb_tip``; fingers MCP =
        proximal joint, PIP = intermediate joint, DIP = the point 55 % of the way from the intermediate joint
        to the tip (the Inspire has no DIP joint), tip = ``*_tip`` (centre of the fingertip end face).
        """
        rot, trans, batch = self._frames(q6)
        kp = np.einsum("bkij,kj->bki", rot[:, self._kp_links], self._kp_local) + trans[:, self._kp_links]
        return kp.reshape(batch + (21, 3))

    # --- surface --------------------------------------------------------------------------------------
    def _build_surface(self) -> None:
        """Link boxes as trimesh primitives in their link frames, once; poses only transform them."""
        meshes = [(i, trimesh.creation.box(extents=link.box.size,
                                           transform=trimesh.transformations.translation_matrix(link.box.center)))
                  for i, link in enumerate(P.LINKS) if link.box is not None]
        self._mesh_parts = [(i, np.asarray(m.vertices, dtype=float), np.asarray(m.faces)) for i, m in meshes]
        self._triangles = np.concatenate([m.triangles for _, m in meshes])  # (F, 3, 3) link frame
        self._triangle_link = np.concatenate([np.full(len(m.faces), i) for i, m in meshes])
        areas = np.concatenate([m.area_faces for _, m in meshes])
        self._triangle_p = areas / areas.sum()

    def _surface_samples(self, n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
        """``n`` area-uniform points in link coordinates and their link indices (sorted by link)."""
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
            raise ValueError(f"n: expected a positive int, got {n!r}")
        rng = np.random.default_rng(seed)
        tri = np.sort(rng.choice(len(self._triangles), size=n, p=self._triangle_p))  # sorted: links contiguous
        r1, r2 = np.sqrt(rng.random(n)), rng.random(n)
        weights = np.stack([1.0 - r1, r1 * (1.0 - r2), r1 * r2], axis=1)
        return np.einsum("nk,nkj->nj", weights, self._triangles[tri]), self._triangle_link[tri]

    def sample_surface(self, n: int, q6=None, seed: int = 0) -> np.ndarray:
        """``n`` area-uniform points on the hand surface at pose ``q6`` (default open): (…, n, 3).

        The same seed picks the same surface points (in link coordinates) for every pose, so a batch of
        poses gives corresponding points.
        """
        local, links = self._surface_samples(n, seed)
        rot, trans, batch = self._frames(q6)
        return self._place(local, _runs(links), rot, trans).reshape(batch + (n, 3))

    def surface_sample_links(self, n: int, seed: int = 0) -> tuple[str, ...]:
        """Link name of each point :meth:`sample_surface` returns for the same ``n`` and ``seed``."""
        return tuple(self.link_names[i] for i in self._surface_samples(n, seed)[1])

    def surface_mesh(self, q6=None) -> trimesh.Trimesh:
        """The link boxes at one pose (6,) as one (unprocessed) mesh, for rendering and inspection."""
        q6 = self._as_q6(np.zeros(6) if q6 is None else q6)
        if q6.shape != (6,):
            raise ValueError(f"q6: expected one pose of shape (6,), got shape {q6.shape}")
        poses = self.link_poses(q6)
        vertices, faces, count = [], [], 0
        for i, v, f in self._mesh_parts:
            pose = poses[self.link_names[i]]
            vertices.append(v @ pose[:3, :3].T + pose[:3, 3])
            faces.append(f + count)
            count += len(v)
        return trimesh.Trimesh(np.concatenate(vertices), np.concatenate(faces), process=False)

    # --- taxels ---------------------------------------------------------------------------------------
    def _build_taxels(self) -> None:
        """Link-frame centres of all taxels (tactile-vector order) and each patch's normal and corner offsets."""
        boxes = {link.name: link.box for link in P.LINKS}
        centres, normals, corner_offsets = [], [], []
        for patch in self.layout.patches:
            box = boxes[patch.link]
            normal, row_dir, col_dir = np.array(P.FACE_NORMALS[patch.face]), AXES[patch.row_axis], AXES[patch.col_axis]
            half, offset = np.array(box.size) / 2, np.array(patch.centre_offset)
            for field, direction, extent in (("rows", row_dir, patch.rows * patch.pitch[0]),
                                             ("cols", col_dir, patch.cols * patch.pitch[1])):
                reach, room = abs(offset @ direction) + extent / 2, half @ np.abs(direction)
                if reach > room + 1e-9:
                    raise ValueError(f"patch {patch.name!r}, fields 'centre_offset'/'pitch'/{field!r}: the grid reaches "
                                     f"{reach * 1e3:.2f} mm from the centre of the {patch.face} face of {patch.link!r} "
                                     f"along {patch.row_axis if field == 'rows' else patch.col_axis}, the face "
                                     f"{room * 1e3:.2f} mm")
            centre = np.array(box.center) + normal * (half @ np.abs(normal)) + offset
            grid = patch.grid_index() - (np.array([patch.rows, patch.cols]) - 1) / 2
            centres.append(centre + grid[:, :1] * patch.pitch[0] * row_dir + grid[:, 1:] * patch.pitch[1] * col_dir)
            u, v = row_dir * patch.pitch[0] / 2, col_dir * patch.pitch[1] / 2
            if np.cross(row_dir, col_dir) @ normal < 0:  # keep corners counter-clockwise about the normal
                u, v = v, u
            corner_offsets.append([-u - v, u - v, u + v, -u + v])
            normals.append(normal)
        index = {name: i for i, name in enumerate(self.link_names)}
        self._patch_links = np.array([index[p.link] for p in self.layout.patches])
        self._patch_vectors = np.concatenate([np.array(normals)[:, None], np.array(corner_offsets)], axis=1)
        self._patch_counts = [p.n for p in self.layout.patches]
        self._taxel_centres = np.concatenate(centres)
        taxel_links = self._patch_links[self.layout.patch_index]
        self._taxel_runs = _runs(taxel_links)
        self._taxel_static = dict(
            areas=np.repeat([p.pitch[0] * p.pitch[1] for p in self.layout.patches], self._patch_counts),
            link_names=tuple(self.link_names[i] for i in taxel_links), patch_index=self.layout.patch_index)

    def taxels(self, q6=None) -> InspireTaxels:
        """Every taxel's centre, outward normal and cell geometry at pose ``q6`` (…, 6) (default open)."""
        rot, trans, batch = self._frames(q6)
        positions = self._place(self._taxel_centres, self._taxel_runs, rot, trans)
        vectors = self._patch_vectors @ rot[:, self._patch_links].transpose(0, 1, 3, 2)  # (B, 17, 5, 3)
        normals = np.repeat(vectors[:, :, 0], self._patch_counts, axis=1)
        n = len(self._taxel_centres)
        return InspireTaxels(positions.reshape(batch + (n, 3)), normals.reshape(batch + (n, 3)),
                             vectors[:, :, 1:].reshape(batch + vectors.shape[1:2] + (4, 3)), **self._taxel_static)


def _as_dofs(values, field: str) -> np.ndarray:
    array = np.asarray(values, dtype=float)
    if array.ndim < 1 or array.shape[-1] != 6:
        raise ValueError(f"{field}: expected shape (..., 6) in Inspire DoF order {P.DOF_NAMES}, "
                         f"got shape {array.shape}")
    if not np.isfinite(array).all():
        raise ValueError(f"{field}: expected finite values, got NaN/inf at indices "
                         f"{np.argwhere(~np.isfinite(array)).tolist()[:5]}")
    return array


def _check_range(values, lo, hi, field: str, unit: str, tolerance: float = LIMIT_TOLERANCE) -> None:
    bad = (values < lo - tolerance) | (values > hi + tolerance)
    if bad.any():
        d = int(np.argwhere(bad)[0][-1])
        got = values[..., d][bad[..., d]].ravel()[0]
        raise ValueError(f"{field}[..., {d}] ({P.DOF_NAMES[d]}): expected values in "
                         f"[{lo[d]:.6g}, {hi[d]:.6g}]{unit}, got {got:.6g}")
