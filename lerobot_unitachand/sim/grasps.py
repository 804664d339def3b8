"""Human grasp synergies: a pose θ for every closure level of each finger, per grasp type.

A grasp type fixes which fingers close onto the object (``active``), each finger's joint flexion at full
closure, the thumb's opposition, and how far the uninvolved fingers curl. Closure c_f ∈ [0, 1] scales a
finger's flexion; fingers close until they touch (see :mod:`closure`). Flexion axes come from the hand's
rest skeleton: a finger flexes about the axis in the palm plane perpendicular to it (so the pad moves
palmar), the thumb about the axis perpendicular to its pad normal. The thumb's CMC first abducts (about the
palm normal, towards the fingers) and opposes (about the palm's long axis, palm-wards), then flexes.
The pinch and tripod thumb parameters were solved numerically so that at closure 0.85 the thumb tip meets
the index tip (pinch) or the index-middle midpoint (tripod) while the hand starts ~10 cm open.
"""

from dataclasses import dataclass

import numpy as np

from lerobot_unitachand.hand.base import FINGER_JOINTS, FINGERS, HandModel
from lerobot_unitachand.hand.openhand_template import skeleton
from lerobot_unitachand.hand.rotations import axis_angle, rotation

GRASP_TYPES = ("power", "pinch", "tripod", "lateral", "hook")


@dataclass(frozen=True)
class Synergy:
    active: tuple[str, ...]  # fingers that close onto the object
    flexion: dict  # finger -> full-closure flexion of its 3 joints (rad)
    opposition: float  # thumb CMC opposition (rad)
    idle_closure: float  # closure of the fingers not in ``active``
    anchor: str  # where the object sits: "palm", "pinch", "tripod", "lateral", "hook"
    abduction: float = 0.0  # thumb CMC abduction towards the fingers (rad)
    oppose_while_closing: bool = False  # the thumb opposes as it closes (wrapping grasps) instead of pre-opposed


_FOUR = ("index", "middle", "ring", "pinky")
SYNERGIES = {
    "power": Synergy(FINGERS, {**{f: (1.45, 1.65, 1.15) for f in _FOUR}, "thumb": (0.45, 0.75, 0.9)}, 0.85, 0.0, "palm",
                     oppose_while_closing=True),
    "pinch": Synergy(("thumb", "index"), {**{f: (1.0, 1.2, 0.6) for f in _FOUR}, "thumb": (0.32, 0.52, 0.34)}, 0.22, 0.3, "pinch", 0.14),
    "tripod": Synergy(("thumb", "index", "middle"), {**{f: (1.0, 1.15, 0.6) for f in _FOUR}, "thumb": (0.47, 0.1, 0.1)}, 0.57, 0.4, "tripod", 0.24),
    "lateral": Synergy(("thumb",), {**{f: (1.2, 1.4, 0.9) for f in _FOUR}, "thumb": (0.2, 0.7, 0.8)}, 0.15, 0.75, "lateral"),
    "hook": Synergy(_FOUR, {**{f: (0.35, 1.7, 1.25) for f in _FOUR}, "thumb": (0.1, 0.3, 0.3)}, 0.3, 0.0, "hook"),
}


class HumanGrasp:
    """θ(c) for one hand shape: ``pose(closure (..., 5), type) -> θ (..., 48)`` (closure in FINGERS order)."""

    def __init__(self, hand: HandModel):
        if getattr(hand, "hand_id", "") != "openhand-v1":
            raise ValueError(f"HumanGrasp synergies are defined on the open hand's skeleton, not on {hand.hand_id!r}")
        _, frames = skeleton()  # finger -> (bone direction d, pad normal n, lateral l)
        z = np.array([0.0, 0.0, 1.0])
        self.axes = {f: np.cross(d, z) / np.linalg.norm(np.cross(d, z)) for f, (d, _, _) in frames.items()}
        self.axes["thumb"] = np.cross(*frames["thumb"][:2])  # curls the pad side
        self.axes["opposition"] = np.array([0.0, -1.0, 0.0])
        self.axes["abduction"] = z

    def pose(self, closure, grasp: str) -> np.ndarray:
        s = SYNERGIES[grasp]
        closure = np.asarray(closure, dtype=np.float64)
        theta = np.zeros(closure.shape[:-1] + (16, 3))
        for k, finger in enumerate(FINGERS):
            c = closure[..., k : k + 1]
            for n, joint in enumerate(FINGER_JOINTS[finger]):
                theta[..., joint, :] = c * s.flexion[finger][n] * self.axes[finger]
        cmc = FINGER_JOINTS["thumb"][0]
        flat = theta.reshape(-1, 16, 3)
        for i, c in enumerate(closure[..., 0].reshape(-1)):
            oppose = c if s.oppose_while_closing else 1.0
            opp = rotation(self.axes["abduction"], s.abduction * oppose) @ rotation(self.axes["opposition"], s.opposition * oppose)
            flat[i, cmc] = axis_angle(opp @ rotation(self.axes["thumb"], c * s.flexion["thumb"][0]))
        return theta.reshape(closure.shape[:-1] + (48,))

    @staticmethod
    def closure(grasp: str, active_level) -> np.ndarray:
        """Closure vector (..., 5): ``active_level`` (..., len(active)) for the active fingers, idle for the rest."""
        s = SYNERGIES[grasp]
        level = np.asarray(active_level, dtype=np.float64)
        out = np.full(level.shape[:-1] + (5,), s.idle_closure)
        out[..., [FINGERS.index(f) for f in s.active]] = level
        return out
