"""SoftHardPickPlace (paper §4.2, appendix C): pick the object up, soft ones to the left basket, hard ones to
the right. Tactile + EEF position (x, y, z) in; EEF position target out.

The objects are the library set ``softhard_seen`` (the human demonstrations' objects) or ``softhard_unseen``
(``objects="unseen"``), two soft and two hard each; soft means stiffness below ``SOFT_MAX_STIFFNESS``, and
only the contact it makes reaches the readings.
"""

import numpy as np

from lerobot_unitachand.sim.tasks import settings as S
from lerobot_unitachand.sim.tasks.base import approach
from lerobot_unitachand.sim.tasks.pickplace import PickPlaceEnv
from lerobot_unitachand.sim.tasks.scene import pose
from lerobot_unitachand.sim.tasks.spec import check_objects


class SoftHardPickPlaceEnv(PickPlaceEnv):
    env_type = "unitachand_softhard"

    def __init__(self, domain: str = "robot", objects: str = "seen", render_mode: str | None = "rgb_array",
                 image_size: int = S.IMAGE_SIZE):
        self.objects = check_objects(objects)
        super().__init__(domain, render_mode, image_size)
        self.pool = self.library.subset(f"softhard_{objects}")

    def _candidates(self) -> list:
        return self.pool

    def _destination(self, obj):
        return S.SOFTHARD.soft if obj.softness == "soft" else S.SOFTHARD.hard

    def _areas(self) -> list:
        return [S.SOFTHARD.soft, S.SOFTHARD.hard]

    def _start(self, eef) -> None:
        self.eef = np.clip(eef, self.action_space.low, self.action_space.high)

    def _move(self, action) -> None:
        self.eef = approach(self.eef, action, S.PICK_PLACE.eef_speed / S.FPS)

    def _eef(self) -> np.ndarray:
        return pose(self.rotation, self.eef)

    def _command(self, eef) -> np.ndarray:
        return eef.astype(np.float32)

    def _state(self) -> np.ndarray:
        return self.eef

    def labels(self) -> dict:
        return {**super().labels(), "softness": self.obj.softness, "objects": self.objects}
