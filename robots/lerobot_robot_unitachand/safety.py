"""What an arm target must pass before it is streamed: workspace box, joint limits, per-tick step.

Applied to every ``send_action`` (teleop, replay and policy alike), on top of the driver's own servo speed
cap and stale-target hold. A flange target outside the workspace box is moved onto the box; a joint target
whose flange leaves the box, or a pose without IK solution, keeps the previous target (logged).
"""

import logging

import numpy as np

from lerobot_unitachand.kinematics.realman import AlgoKinematics, ArmModel

log = logging.getLogger(__name__)


def unwrap_angles(angles: np.ndarray, reference: np.ndarray | None) -> np.ndarray:
    """``angles`` shifted by multiples of 2π to lie within π of ``reference``: Euler angles near ±π
    stay continuous from one frame to the next (the same rotation; IK accepts any turn)."""
    if reference is None:
        return angles
    return reference + (angles - reference + np.pi) % (2 * np.pi) - np.pi


class ArmLimits:
    def __init__(self, model: ArmModel, kinematics: AlgoKinematics, margin_deg: float, workspace_min, workspace_max,
                 max_step_deg: float):
        low, high = model.limits_rad
        margin = np.radians(margin_deg)
        self.low, self.high = low + margin, high - margin
        self.box_min, self.box_max = np.asarray(workspace_min, float), np.asarray(workspace_max, float)
        if self.box_min.shape != (3,) or self.box_max.shape != (3,) or np.any(self.box_min >= self.box_max):
            raise ValueError(f"workspace_min_m / workspace_max_m: expected 3 values each with min < max, got "
                             f"{workspace_min} / {workspace_max}")
        self.max_step = np.radians(max_step_deg)
        self.kinematics = kinematics
        self.rejected = 0  # targets refused (unreachable, or a flange outside the box)

    def in_workspace(self, pose: np.ndarray) -> bool:
        return bool(np.all((pose[:3] >= self.box_min) & (pose[:3] <= self.box_max)))

    def from_pose(self, pose: np.ndarray, previous: np.ndarray, measured: np.ndarray) -> np.ndarray:
        """Joint command for a flange target (box-clamped, IK seeded by the previous command)."""
        clamped = np.concatenate([np.clip(pose[:3], self.box_min, self.box_max), pose[3:]])
        try:
            q = self.kinematics.ik(clamped, previous)
        except ValueError as err:
            return self._refuse(previous, measured, str(err))
        return self.step(q, measured)

    def from_joints(self, q: np.ndarray, previous: np.ndarray, measured: np.ndarray) -> np.ndarray:
        q = self.step(q, measured)
        if not self.in_workspace(self.kinematics.fk(q)):
            return self._refuse(previous, measured, f"flange of joints {np.degrees(q).round(1).tolist()} deg "
                                "leaves the workspace box")
        return q

    def step(self, q: np.ndarray, measured: np.ndarray) -> np.ndarray:
        """At most ``max_step`` from the measured joints, inside the joint limits."""
        return np.clip(np.clip(q, measured - self.max_step, measured + self.max_step), self.low, self.high)

    def _refuse(self, previous: np.ndarray, measured: np.ndarray, why: str) -> np.ndarray:
        self.rejected += 1
        if self.rejected == 1 or self.rejected % 40 == 0:
            log.warning("arm target refused (%d so far), holding the previous one: %s", self.rejected, why)
        return self.step(previous, measured)
