"""``unitachand_human``: human-only demonstrations with stock ``lerobot-record``.

``lerobot-record`` needs a robot; this one observes the glove (pressures, keypoints, wrist) and cameras and
actuates nothing. Its action keys are a robot's (``realman_inspire``, or the hand alone), filled by the
``unitachand_glove`` teleoperator's retargeting, so the dataset's actions are already in the robot's action
space. Its state is that of a robot that follows every action exactly: the last action (home and an open hand
before the first), under the action's keys, so human and robot episodes carry the same kind of state.
"""

import numpy as np

from lerobot.cameras import make_cameras_from_configs
from lerobot.robots import Robot
from lerobot.utils.errors import DeviceNotConnectedError
from lerobot_robot_unitachand import names
from lerobot_robot_unitachand.config_unitachand_human import UnitachandHumanConfig
from lerobot_robot_unitachand.glove_hub import GloveRecorder
from lerobot_unitachand.kinematics.realman import AlgoKinematics, arm_model


class UnitachandHuman(Robot):
    config_class = UnitachandHumanConfig
    name = "unitachand_human"

    def __init__(self, config: UnitachandHumanConfig):
        super().__init__(config)
        self.config = config
        self.cameras = make_cameras_from_configs(config.cameras)
        self.glove = GloveRecorder(config.glove)
        self._action_keys = names.action(config.action_space, arm_model(config.arm_model).dof)
        self._connected = False

    @property
    def observation_features(self) -> dict:
        return {**dict.fromkeys(self._action_keys + names.HUMAN, float),
                **{key: (cam.height, cam.width, 3) for key, cam in self.config.cameras.items()}}

    @property
    def action_features(self) -> dict:
        return dict.fromkeys(self._action_keys, float)

    @property
    def is_connected(self) -> bool:
        return self._connected

    @property
    def is_calibrated(self) -> bool:
        return True

    def calibrate(self) -> None:
        pass

    def configure(self) -> None:
        pass

    def connect(self, calibrate: bool = True) -> None:
        arm = np.radians(self.config.home_joints_deg)
        if self.config.action_space == "eef":
            arm = AlgoKinematics(self.config.arm_model).fk(arm)
        elif self.config.action_space == "hand":
            arm = arm[:0]
        self._state = np.concatenate([arm, np.zeros(len(names.HAND))])  # q = 0: the open hand
        self.glove.connect()
        for cam in self.cameras.values():
            cam.connect()
        self._connected = True

    def get_observation(self) -> dict:
        if not self._connected:
            raise DeviceNotConnectedError(f"{self} is not connected")
        obs = dict(zip(self._action_keys + names.HUMAN, np.concatenate([self._state, self.glove.values()]).tolist()))
        for key, cam in self.cameras.items():
            obs[key] = cam.read_latest()
        return obs

    def send_action(self, action: dict) -> dict:
        """Nothing to actuate: the action is recorded as given and becomes the next state."""
        self._state = np.array([float(action[key]) for key in self._action_keys])
        return dict(zip(self._action_keys, self._state.tolist()))

    def disconnect(self) -> None:
        self._connected = False
        self.glove.disconnect()
        for cam in self.cameras.values():
            if cam.is_connected:
                cam.disconnect()
