"""ObjectLocating (paper §4.2, appendix C): the flat hand touches the object from a fixed pose, and the policy
moves the EEF to where a direct grasp would succeed. Tactile in; EEF position (x, y) target out.

The object (the library set ``locating``) stands anywhere in a 20 × 10 cm area under the hand (``Locating``
in :mod:`settings`); the hand, palm down, comes down on it until it presses with ``touch_force``, so the
offset decides which part of the hand feels it — the palm or the finger pads, the thumb side or the pinky
side, or, where the Inspire has no taxels (its wrist end, its proximal phalanges), nothing. The hand keeps
that contact while the EEF stays at the touch pose and hovers clear of the object once it moves. The
episode runs its full length and is judged at the end.
"""

import numpy as np

from lerobot_unitachand.sim.placement import object_rotation, settle_on_palm
from lerobot_unitachand.sim.sides import Contact
from lerobot_unitachand.sim.tasks import settings as S
from lerobot_unitachand.sim.tasks.base import TaskEnv, approach
from lerobot_unitachand.sim.tasks.render import Shape
from lerobot_unitachand.sim.tasks.scene import canonical_anchor, hull, pose, standing, transform

L = S.LOCATING


class ObjectLocatingEnv(TaskEnv):
    env_type = "unitachand_locating"
    rotation = S.PALM_DOWN

    def __init__(self, domain: str = "robot", render_mode: str | None = "rgb_array", image_size: int = S.IMAGE_SIZE):
        super().__init__(domain, render_mode, image_size)
        (self.obj,) = self.library.subset("locating")
        self.touch_xy = np.asarray(L.touch_xy, dtype=np.float64)
        reference = self.rotation @ np.array([*L.touch_point, 0.0])
        self.area_centre = self.touch_xy + reference[:2]
        # the EEF of a grasp puts the canonical power-grasp anchor over the object
        self.grasp_offset = (self.rotation @ canonical_anchor(self.projector, "power"))[:2]

    def _begin(self, rng) -> None:
        offset = rng.uniform(-0.5, 0.5, 2) * L.area
        self.obj_world = standing(self.obj, object_rotation(np.array([0.0, 0.0, 1.0]), rng.uniform(0, 2 * np.pi)),
                                  self.area_centre + offset)
        self.grasp_xy = self.obj_world[:2, 3] - self.grasp_offset
        self.touch_pose = self._guarded_touch()
        self.touch_height = self.obj_world[2, 3] + self.touch_pose[2, 3]  # the hand frame's z points down
        self.eef = self.touch_xy.copy()

    def _guarded_touch(self) -> np.ndarray:
        """The object's pose in the hand frame once the flat hand, lowered over the touch point, presses on it
        with ``touch_force`` (or as hard as ``touch_depth`` past the first contact allows)."""
        in_hand = self.rotation.T @ (self.obj_world[:3, 3] - [*self.touch_xy, 0.0])
        points, _ = self.hand.surface(self.hand.flat())
        first = settle_on_palm(self.obj, points, np.array([in_hand[0], in_hand[1], 0.0]),
                               self.rotation.T @ self.obj_world[:3, :3], 0.0)
        depths = np.arange(0.0, L.touch_depth, L.touch_step)
        poses = np.repeat(first[None], len(depths), 0)
        poses[:, 2, 3] -= depths  # towards the palm
        loads = self.hand.load(self.hand.flat(), self.obj, poses, self.obj.stiffness)
        pressing = np.flatnonzero(loads >= L.touch_force)
        return poses[pressing[0] if len(pressing) else -1]

    def _touching(self) -> bool:
        return bool(np.linalg.norm(self.eef - self.touch_xy) <= L.touch_slip)

    def _advance(self, action) -> bool:
        self.eef = approach(self.eef, action, L.eef_speed / S.FPS)
        return False

    def _succeeded(self) -> bool:
        return bool(np.linalg.norm(self.eef - self.grasp_xy) <= L.tolerance)

    def _hand(self):
        touching = self._touching()
        world = pose(self.rotation, np.array([*self.eef, self.touch_height + (0.0 if touching else L.hover)]))
        contacts = [Contact(self.obj, self.touch_pose[None], self.obj.stiffness)] if touching else []
        return world, self.hand.flat(), contacts

    def _state(self) -> np.ndarray:
        return self.eef

    def expert_action(self) -> np.ndarray:
        """Keep touching for ``touch_steps`` frames, then go straight to the grasp pose and stay."""
        target = self.touch_xy if self._steps < L.touch_steps else self.grasp_xy
        return approach(self.eef, target, L.eef_speed / S.FPS).astype(np.float32)

    def labels(self) -> dict:
        offset = self.obj_world[:2, 3] - self.area_centre
        return {**self._object_labels(self.obj), "offset_m": [round(float(v), 4) for v in offset]}

    def _shapes(self) -> list[Shape]:
        return [Shape(transform(self.obj_world, hull(self.obj)), self.obj.color)]
