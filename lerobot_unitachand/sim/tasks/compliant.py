"""CompliantControl (paper §4.3, appendix C): the hand holds a fist; a person drags it in one of five
directions, and the EEF must follow. Tactile in; EEF displacement (Δx, Δy) per frame out.

The fist is the power grasp closed on a handle that is then taken away, so the fingers curl around an
empty channel; the person hooks a finger (a soft capsule) into that channel and pulls along the drag
direction until the pull reaches the drawn force. Each direction presses a different part of the palm
and of the curled fingers' inner faces (``Compliant`` in :mod:`settings` lists the directions and the
success criterion). The push is the person's, whatever the arm does; the episode is judged at its end.
"""

import numpy as np

from lerobot_unitachand.hand.rotations import rotation
from lerobot_unitachand.sim import sdf
from lerobot_unitachand.sim.objects import DEFAULT_DAMPING_TIME, SimObject
from lerobot_unitachand.sim.placement import object_rotation
from lerobot_unitachand.sim.sides import Contact
from lerobot_unitachand.sim.tasks import settings as S
from lerobot_unitachand.sim.tasks.base import TaskEnv, smoothstep
from lerobot_unitachand.sim.tasks.scene import pose

C = S.COMPLIANT
ACROSS = object_rotation(np.array([1.0, 0.0, 0.0]), 0.0)  # shape axis (z) -> hand x: across the palm
# the fist closes on the handle with the given grip, so its friction and colour play no part
HANDLE = SimObject("handle", "daily", sdf.Cylinder(C.handle_radius, C.handle_length, C.handle_rounding),
                   C.handle_stiffness, C.handle_mass, 1.0, (0.5, 0.5, 0.5), C.handle_stiffness * DEFAULT_DAMPING_TIME)
FINGER = sdf.Capsule(C.finger_radius, C.finger_length)


def direction(angle_deg: float) -> np.ndarray:
    a = np.radians(angle_deg)
    return np.array([np.cos(a), np.sin(a), 0.0])


class CompliantControlEnv(TaskEnv):
    env_type = "unitachand_compliant"
    rotation = rotation(np.array([0.0, 0.0, 1.0]), np.radians(C.hand_yaw_deg)) @ S.SIDE_GRASP

    def _begin(self, rng) -> None:
        self.direction_index = int(rng.integers(len(C.directions_deg)))
        drag = direction(C.directions_deg[self.direction_index] + rng.uniform(-1, 1) * C.direction_jitter_deg)
        self.fist = self.hand.hold(HANDLE, "power", np.zeros(3), ACROSS, C.grip)
        self.fist_pose = self.hand.at(self.fist, 1.0)
        # pull the hooked finger from the channel's axis along the drag (hand frame) until it bears the force
        centre, along = self.fist.obj_pose[:3, 3], self.rotation.T @ drag
        travel = np.arange(0.0, C.max_push + C.push_step / 2, C.push_step)
        poses = np.stack([pose(ACROSS, centre + s * along) for s in travel])
        loads = self.hand.load(self.fist_pose, FINGER, poses, C.finger_stiffness)
        bearing = np.flatnonzero(loads >= rng.uniform(*C.push_force))
        self.pull = travel[bearing[0] if len(bearing) else -1] * along
        self.centre = centre
        self.start = np.asarray(C.start_xy) + rng.uniform(-C.start_jitter, C.start_jitter, 2)
        self.eef = self.start.copy()

    def _ramp(self) -> float:
        return smoothstep((self._steps + 1) / C.ramp_steps)

    def _advance(self, action) -> bool:
        self.eef = self.eef + action
        return False

    def _succeeded(self) -> bool:
        travel = self.eef - self.start
        if np.linalg.norm(travel) < C.min_travel:
            return False
        cos = travel @ direction(C.directions_deg[self.direction_index])[:2] / np.linalg.norm(travel)
        return bool(cos >= np.cos(np.radians(C.tolerance_deg)))

    def _hand(self):
        finger = pose(ACROSS, self.centre + self._ramp() * self.pull)
        world = pose(self.rotation, np.array([*self.eef, C.height]))
        return world, self.fist_pose, [Contact(FINGER, finger[None], C.finger_stiffness)]

    def _state(self) -> np.ndarray:
        return self.eef

    def expert_action(self) -> np.ndarray:
        """Follow the felt pull: move along the drag as fast as allowed, scaled by how hard it pulls."""
        return (C.max_step * self._ramp() * direction(C.directions_deg[self.direction_index])[:2]).astype(np.float32)

    def labels(self) -> dict:
        return {**self._object_labels(None), "direction_deg": C.directions_deg[self.direction_index]}
