"""OneShotManipulation (paper §4.4, appendix C): pick up a bottle and place it where it belongs — a full
bottle on its own spot (one per bottle type), an empty one in the basket. RGB image + tactile + the RealMan
arm's 6 joints in; 6 joint targets out.

The three bottle pairs look alike within a pair (same mesh, same colour), so the camera tells the bottle
type and only touch (stiffness, and the grip a heavier bottle needs) tells full from empty. The camera
image is drawn by :mod:`render`: the table, the basket, the spots in their bottles' colours, the bottle and
the hand (skin for the person, grey for the Inspire). In the human domain the joints are those of the
same arm holding the hand where the person's wrist is: the demonstration's actions are the robot's.
"""

import numpy as np

from lerobot_unitachand.sim.tasks import settings as S
from lerobot_unitachand.sim.tasks.pickplace import PickPlaceEnv
from lerobot_unitachand.sim.tasks.scene import Arm, pose

O = S.ONESHOT


class OneShotManipulationEnv(PickPlaceEnv):
    env_type = "unitachand_oneshot"

    def __init__(self, domain: str = "robot", render_mode: str | None = "rgb_array", image_size: int = S.IMAGE_SIZE):
        super().__init__(domain, render_mode, image_size)
        self.arm = Arm(O.arm_model, O.flange_to_hand)
        self.pairs = self.library.bottle_pairs()
        if len(self.pairs) != len(O.full_spots):
            raise ValueError(f"full_spots: expected one spot per bottle pair ({len(self.pairs)}), got "
                             f"{len(O.full_spots)}")
        self.spots = {full.name: S.Area(f"{full.name} spot", xy, (O.spot_half_size,) * 2, full.color)
                      for (_, full), xy in zip(self.pairs, O.full_spots)}
        self.max_joint_step = O.joint_speed / S.FPS

    def _candidates(self) -> list:
        return [bottle for pair in self.pairs for bottle in pair]

    def _destination(self, obj):
        return self.spots[obj.name] if obj.fill.level > 0 else O.empty

    def _areas(self) -> list:
        return [O.empty, *self.spots.values()]

    def _start(self, eef) -> None:
        self.q = self.arm.ik(pose(self.rotation, eef), np.radians(O.home_seed_deg))

    def _move(self, action) -> None:
        step = np.clip(action - self.q, -self.max_joint_step, self.max_joint_step)
        self.q = np.clip(self.q + step, self.arm.low, self.arm.high)

    def _eef(self) -> np.ndarray:
        return self.arm.hand_pose(self.q)

    def _command(self, eef) -> np.ndarray:
        try:
            return self.arm.ik(pose(self.rotation, eef), self.q).astype(np.float32)
        except ValueError:  # out of reach: hold still
            return self.q.astype(np.float32)

    def _state(self) -> np.ndarray:
        return self.q

    def labels(self) -> dict:
        return {**super().labels(), "full": bool(self.obj.fill.level > 0)}
