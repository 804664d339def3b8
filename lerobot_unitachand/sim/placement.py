"""Where an object sits in a hand for a grasp type, computed from that hand's own keypoints.

Both hands place their own copy of the object with the same rule (the paper's paired collection: the human
and the teleoperated robot each hold one), so a pinch sits between each hand's own thumb and index tips,
and a power-grasped object rests on each hand's own palm.
"""

import numpy as np

from lerobot_unitachand.hand.rotations import rotation, swing
from lerobot_unitachand.sim.contact import signed_distance

PALM_PRESS = 0.0015  # m: how deep a power-grasped object settles into the palm


def anchor(keypoints: np.ndarray, kind: str) -> np.ndarray:
    """Object centre (3,) for an anchor kind, from the hand's keypoints (21,3) at its grasp configuration."""
    kp = keypoints
    if kind == "palm":
        return 0.35 * kp[0] + 0.65 * kp[[5, 9, 13, 17]].mean(0)
    if kind == "pinch":
        return (kp[4] + kp[8]) / 2
    if kind == "tripod":
        return (kp[4] + (kp[8] + kp[12]) / 2) / 2
    if kind == "lateral":
        return (kp[4] + kp[7]) / 2
    if kind == "hook":
        return kp[[6, 7, 10, 11, 14, 15, 18, 19]].mean(0)
    raise ValueError(f"anchor kind: expected palm, pinch, tripod, lateral or hook, got {kind!r}")


def object_rotation(long_axis: np.ndarray, roll: float) -> np.ndarray:
    """Rotation taking the object's symmetry axis (+z) onto ``long_axis``, rolled about it."""
    return swing(np.array([0.0, 0.0, 1.0]), long_axis) @ rotation(np.array([0.0, 0.0, 1.0]), roll)


def pose(rot: np.ndarray, centre: np.ndarray) -> np.ndarray:
    out = np.eye(4)
    out[:3, :3], out[:3, 3] = rot, centre
    return out


def settle_on_palm(shape, palm_points: np.ndarray, centre: np.ndarray, rot: np.ndarray, press: float = PALM_PRESS,
                   iterations: int = 16) -> np.ndarray:
    """Lower the object along the palm normal (-z) until it presses ``press`` metres into the palm points."""
    lo, hi = -0.03, 0.15  # offsets of the centre above ``centre``: deep .. clear
    for _ in range(iterations):
        mid = (lo + hi) / 2
        depth = -signed_distance(shape, pose(rot, centre + [0.0, 0.0, mid])[None], palm_points[None])[0].min()
        lo, hi = (lo, mid) if depth < press else (mid, hi)  # too shallow: go lower
    return pose(rot, centre + [0.0, 0.0, hi])
