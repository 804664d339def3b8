"""World geometry the tasks share: rigid poses, objects standing on the table, the canonical grasp anchor,
and the RealMan arm carrying the hand (one-shot task)."""

from functools import lru_cache

import numpy as np
from scipy.spatial.transform import Rotation

from lerobot_unitachand.kinematics.realman import AlgoKinematics, arm_model, dh_fk, matrix_to_pose
from lerobot_unitachand.sim.grasps import SYNERGIES
from lerobot_unitachand.sim.placement import anchor, object_rotation, pose
from lerobot_unitachand.sim.sides import HumanSide
from lerobot_unitachand.tactile.canonical import TactileProjector

__all__ = ["Arm", "canonical_anchor", "canonical_hold", "hull", "lowest_point", "pose", "quaternion", "standing",
           "transform"]


def transform(pose4: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Points (N,3) in a frame -> the parent frame of the 4×4 ``pose4``."""
    return np.asarray(points) @ pose4[:3, :3].T + pose4[:3, 3]


def quaternion(rot: np.ndarray) -> np.ndarray:
    """(x, y, z, w) of a rotation matrix, as ``observation.glove.wrist_pose`` stores it."""
    return Rotation.from_matrix(rot).as_quat()


_HULLS: dict[str, np.ndarray] = {}


def hull(obj) -> np.ndarray:
    """Vertices (N,3) of the object's convex hull, object frame: its silhouette and its lowest point."""
    if obj.name not in _HULLS:
        _HULLS[obj.name] = np.asarray(obj.surface_mesh().convex_hull.vertices, dtype=np.float64)
    return _HULLS[obj.name]


def lowest_point(obj, world_pose: np.ndarray) -> float:
    """Height (m) of the object's lowest point above the table (z = 0)."""
    return float(transform(world_pose, hull(obj))[:, 2].min())


def standing(obj, rot: np.ndarray, xy) -> np.ndarray:
    """World pose of ``obj`` oriented ``rot`` (world <- object) with its centre over ``xy``, resting on the table."""
    out = pose(rot, np.array([xy[0], xy[1], 0.0]))
    out[2, 3] -= lowest_point(obj, out)
    return out


@lru_cache(maxsize=8)
def canonical_anchor(projector: TactileProjector, grasp: str) -> np.ndarray:
    """Where the canonical hand (shape β*) holds objects in a grasp type (hand frame): the task geometry's
    reference for both domains."""
    side = HumanSide(projector)
    return anchor(side.anchor_keypoints(grasp, projector.betas), SYNERGIES[grasp].anchor)


_HELD: dict[tuple[str, str, str], np.ndarray] = {}


def canonical_hold(projector: TactileProjector, obj, grasp: str) -> np.ndarray:
    """Where ``obj`` (unrolled, its axis across the palm) sits in the canonical hand's grasp (hand frame): a
    task's grasp pose puts the EEF so that the object is there; a hand that is off holds it off by as much."""
    key = (projector.metadata()["fingerprint"], obj.name, grasp)
    if key not in _HELD:
        across = object_rotation(np.array([1.0, 0.0, 0.0]), 0.0)
        placed = HumanSide(projector).place(obj, grasp, projector.betas, canonical_anchor(projector, grasp), across)
        _HELD[key] = placed[:3, 3]
    return _HELD[key]


class Arm:
    """A RealMan arm whose flange carries the hand: joints (6,) <-> the hand's world pose (4×4)."""

    def __init__(self, model: str, flange_to_hand):
        self.model = arm_model(model)
        self.mount = np.asarray(flange_to_hand, dtype=np.float64)  # rotation flange <- hand
        self.low, self.high = self.model.limits_rad
        self._ik = AlgoKinematics(model)

    def hand_pose(self, q: np.ndarray) -> np.ndarray:
        flange = dh_fk(self.model, q)
        return pose(flange[:3, :3] @ self.mount, flange[:3, 3])

    def ik(self, hand_pose: np.ndarray, seed: np.ndarray) -> np.ndarray:
        """Joints putting the hand at ``hand_pose`` nearest ``seed``; ValueError where the arm cannot."""
        flange = pose(hand_pose[:3, :3] @ self.mount.T, hand_pose[:3, 3])
        return self._ik.ik(matrix_to_pose(flange), seed)
