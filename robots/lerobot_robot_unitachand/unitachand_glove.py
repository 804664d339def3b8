"""``unitachand_glove``: the operator's glove as a LeRobot teleoperator.

Each action comes from the newest glove frame: the 21 keypoints through DexPilot onto the 6 Inspire joints,
the wrist pose through the calibration (:mod:`calibration`) onto the arm's flange pose, or onto its joints by
IK when ``action_space="joints"`` (no arm part with ``"hand"``, for ``unitachand_paired``). Frames come from
the process's :class:`GloveHub`, so a robot recording the same glove (paired, human-only) sees the same
stream. When the stream drops, ``get_action`` waits for a frame up to ``glove.timeout_s`` and then raises;
the robot's watchdog stops the arm meanwhile (its ``action_timeout_s`` is shorter).
"""

import logging
import sys

import numpy as np

from lerobot.teleoperators import Teleoperator
from lerobot.utils.errors import DeviceNotConnectedError
from lerobot_robot_unitachand import names
from lerobot_robot_unitachand.calibration import WristCalibration
from lerobot_robot_unitachand.config_unitachand_glove import UnitachandGloveConfig
from lerobot_robot_unitachand.glove_hub import GloveHub
from lerobot_robot_unitachand.safety import unwrap_angles
from lerobot_unitachand.drivers.glove_stream import GloveFrame
from lerobot_unitachand.kinematics.dexpilot import DexPilotRetargeter
from lerobot_unitachand.kinematics.realman import AlgoKinematics, arm_model

log = logging.getLogger(__name__)


class UnitachandGlove(Teleoperator):
    config_class = UnitachandGloveConfig
    name = "unitachand_glove"

    def __init__(self, config: UnitachandGloveConfig):
        self.config = config
        self._keys = names.action(config.action_space, arm_model(config.arm_model).dof)
        self.hub: GloveHub | None = None
        super().__init__(config)  # loads the calibration file when there is one (our format: see below)

    def _load_calibration(self, fpath=None) -> None:
        self.calibration = WristCalibration.load(fpath or self.calibration_fpath)

    def _save_calibration(self, fpath=None) -> None:
        self.calibration.save(fpath or self.calibration_fpath)

    @property
    def action_features(self) -> dict:
        return dict.fromkeys(self._keys, float)

    @property
    def feedback_features(self) -> dict:
        return {}

    @property
    def is_connected(self) -> bool:
        return self.hub is not None

    @property
    def is_calibrated(self) -> bool:
        return self.config.action_space == "hand" or isinstance(self.calibration, WristCalibration)

    def connect(self, calibrate: bool = True) -> None:
        c = self.config
        self.kinematics = AlgoKinematics(c.arm_model)
        self.retargeter = DexPilotRetargeter(scaling=c.retarget_scaling)
        self._q_seed = np.radians(c.home_joints_deg)
        self._pose: np.ndarray | None = None
        self._frame: GloveFrame | None = None
        self.hub = GloveHub.acquire(c.glove)
        try:
            self._newest()  # the first frame, or the stream's timeout error
            if calibrate and not self.is_calibrated:
                self.calibrate()
        except BaseException:
            self.disconnect()
            raise
        log.info("%s connected to %s (%s)", self, self.hub.device,
                 "calibrated" if self.is_calibrated else "NOT calibrated")

    def calibrate(self) -> None:
        """Anchor the mapping: the wrist now ↔ the flange at the robot's home (``home_joints_deg``)."""
        if sys.stdin.isatty():
            input("Hold the gloved hand in the neutral pose that matches the robot's home pose, then press ENTER...")
        frame = self._newest()
        home = self.kinematics.fk(np.radians(self.config.home_joints_deg))
        self.calibration = WristCalibration.at(frame.wrist_pose, home, self.config.world_to_base_rpy_deg,
                                               self.config.scale)
        self._save_calibration()
        log.info("%s: calibration saved to %s", self, self.calibration_fpath)

    def configure(self) -> None:
        pass

    def _newest(self) -> GloveFrame:
        return self.hub.frame(self.config.glove.max_age_s, self.config.glove.timeout_s)

    def get_action(self) -> dict:
        if not self.is_connected:
            raise DeviceNotConnectedError(f"{self} is not connected")
        if not self.is_calibrated:
            raise RuntimeError(f"{self}: not calibrated; run lerobot-calibrate --teleop.type={self.name} "
                               f"--teleop.id={self.id}")
        frame = self._newest()
        if frame is not self._frame:  # the record loop may outpace the glove: retarget each frame once
            self._frame = frame
            values = [self._arm(frame.wrist_pose)] if self.config.action_space != "hand" else []
            values.append(self.retargeter.retarget(frame.keypoints))
            self._action = dict(zip(self._keys, np.concatenate(values).tolist()))
        return self._action

    def _arm(self, wrist_pose: np.ndarray) -> np.ndarray:
        pose = self.calibration.flange_target(wrist_pose)
        pose[3:] = unwrap_angles(pose[3:], None if self._pose is None else self._pose[3:])
        self._pose = pose
        return pose if self.config.action_space == "eef" else self._ik(pose)

    def _ik(self, pose: np.ndarray) -> np.ndarray:
        try:
            self._q_seed = self.kinematics.ik(pose, self._q_seed)
        except ValueError as err:
            log.warning("%s: %s; holding the previous joints", self, err)
        return self._q_seed

    def send_feedback(self, feedback: dict) -> None:
        pass

    def disconnect(self) -> None:
        if self.hub is not None:
            self.hub.release()
            self.hub = None
