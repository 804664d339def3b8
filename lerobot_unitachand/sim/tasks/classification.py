"""ObjectClassification (paper §4.3, appendix C): tell which of ten classes the hand holds — the nine objects of
the library set ``classification`` and "empty" (the hand closed on nothing). Tactile in; a score per class
out (``Classification`` in :mod:`settings`: the argmax of the summed scores is the answer).

Each episode the hand grasps the object the way a person would for its size and shape (the paired data's
``grasp_options``), at a random roll and with the paired data's placement noise, squeezing with the grip
its weight needs; the object then wobbles slightly in the hand. Only its geometry, stiffness and weight
reach the readings; the class never does.
"""

import numpy as np

from lerobot_unitachand.hand.rotations import rotation
from lerobot_unitachand.sim.episode import long_axis
from lerobot_unitachand.sim.grasps import GRASP_TYPES, SYNERGIES
from lerobot_unitachand.sim.objects import EMPTY
from lerobot_unitachand.sim.paired import grasp_options
from lerobot_unitachand.sim.placement import object_rotation
from lerobot_unitachand.sim.sides import Contact, grip_target
from lerobot_unitachand.sim.tasks import settings as S
from lerobot_unitachand.sim.tasks.base import TaskEnv
from lerobot_unitachand.sim.tasks.render import Shape
from lerobot_unitachand.sim.tasks.scene import hull, pose, transform
from lerobot_unitachand.sim.tasks.spec import CLASSES, CLASSES_SET

K = S.CLASSIFICATION


class ObjectClassificationEnv(TaskEnv):
    env_type = "unitachand_classification"
    rotation = S.PALM_DOWN

    def __init__(self, domain: str = "robot", render_mode: str | None = "rgb_array", image_size: int = S.IMAGE_SIZE):
        super().__init__(domain, render_mode, image_size)
        if tuple(self.library.sets[CLASSES_SET]) != CLASSES:
            raise ValueError(f"object library: set {CLASSES_SET!r} is {self.library.sets[CLASSES_SET]}, but the env "
                             f"declares the classes {list(CLASSES)}")
        self.objects = [None if name == EMPTY else self.library.get(name) for name in CLASSES]

    def _begin(self, rng) -> None:
        self.label = int(rng.integers(len(CLASSES)))
        self.obj = self.objects[self.label]
        options = GRASP_TYPES if self.obj is None else grasp_options(self.obj)
        self.grasp = str(options[int(rng.integers(len(options)))])
        kp = self.hand.keypoints(self.hand.open(self.grasp))
        rot = object_rotation(long_axis(kp, SYNERGIES[self.grasp].anchor, rng), rng.uniform(0, 2 * np.pi))
        grip = grip_target(self.obj, rng) if self.obj is not None else 0.0
        self.hold = self.hand.hold(self.obj, self.grasp, rng.normal(0.0, K.object_jitter, 3), rot, grip)
        self.hand_pose = self.hand.at(self.hold, 1.0)
        self.position = np.array([*K.hold_xy, K.hold_height]) + rng.uniform(-K.hold_jitter, K.hold_jitter, 3)
        axis = rng.normal(size=3)
        self.wobble_axis = axis / np.linalg.norm(axis)
        self.wobble_angle = np.radians(rng.uniform(*K.wobble_angle_deg))
        self.wobble_shift = rng.normal(0.0, K.wobble_shift, 3)
        self.scores = np.zeros(len(CLASSES))

    def _object_pose(self) -> np.ndarray:
        """The held object's pose in the hand: its grasp pose moved along the episode's wobble."""
        envelope = np.sin(np.pi * (self._steps + 1) / (K.episode_steps + 1))
        out = self.hold.obj_pose.copy()
        out[:3, :3] = rotation(self.wobble_axis, envelope * self.wobble_angle) @ out[:3, :3]
        out[:3, 3] += envelope * self.wobble_shift
        return out

    def _advance(self, action) -> bool:
        self.scores += action
        return False

    def _succeeded(self) -> bool:
        return int(np.argmax(self.scores)) == self.label

    def _hand(self):
        contacts = [] if self.obj is None else [Contact(self.obj, self._object_pose()[None], self.obj.stiffness)]
        return pose(self.rotation, self.position), self.hand_pose, contacts

    def _state(self) -> np.ndarray:
        return self.position

    def expert_action(self) -> np.ndarray:
        return np.eye(len(CLASSES), dtype=np.float32)[self.label]

    def labels(self) -> dict:
        return {**self._object_labels(self.obj), "class": CLASSES[self.label], "class_index": self.label,
                "grasp": self.grasp}

    def _shapes(self) -> list[Shape]:
        if self.obj is None:
            return []
        return [Shape(transform(self._world @ self._object_pose(), hull(self.obj)), self.obj.color)]
