"""The RealMan arm of ``realman_inspire``: connection, state poller, safe targets, servo stream.

The state is read on a :class:`Poller` (the driver serves it from the controller's UDP push); targets pass
:class:`ArmLimits` and go to the driver's ``movej_canfd`` stream, which never waits on the network.
"""

import numpy as np

from lerobot_robot_unitachand import names
from lerobot_robot_unitachand.config_realman_inspire import RealManInspireConfig
from lerobot_robot_unitachand.poller import Poller
from lerobot_robot_unitachand.safety import ArmLimits, unwrap_angles
from lerobot_unitachand.drivers.errors import DeviceConnectionError
from lerobot_unitachand.drivers.realman import ArmState, RealManArm
from lerobot_unitachand.kinematics.realman import AlgoKinematics, arm_model


class ArmSide:
    def __init__(self, config: RealManInspireConfig):
        self.config = config
        dof = arm_model(config.arm_model).dof
        self.state_keys = names.arm_joints(dof) + names.EEF
        self.action_keys = names.arm_action(config.action_space, dof)
        self.arm: RealManArm | None = None
        self.poller: Poller[ArmState] | None = None

    def connect(self) -> Poller[ArmState]:
        """Connect, go home if configured, start streaming; returns the state poller (for the watchdog)."""
        c = self.config
        self.kinematics = AlgoKinematics(c.arm_model)
        self.limits = ArmLimits(self.kinematics.model, self.kinematics, c.joint_margin_deg, c.workspace_min_m,
                                c.workspace_max_m, c.max_joint_step_deg)
        self.arm = RealManArm(c.arm_host, c.arm_port, model=c.arm_model, timeout_s=c.io_timeout_s,
                              reconnect_timeout_s=c.device_timeout_s, speed_scale=c.servo_speed_scale).connect()
        if c.move_home_on_connect:
            self.arm.move_joints(np.radians(c.home_joints_deg), speed=c.home_speed)
        self.arm.start_servo()
        self._q_cmd = self.arm.state().q
        self._eef: np.ndarray | None = None
        self.poller = Poller(self.arm.device, self.arm.state, c.arm_rate_hz).start(c.device_timeout_s)
        return self.poller

    @property
    def device(self) -> str:
        return self.arm.device

    def values(self) -> np.ndarray:
        """Joints, then the flange pose (by the FK the IK uses), Euler angles continuous across calls."""
        q = self.poller.value.q
        self._eef = self._pose(q)
        return np.concatenate([q, self._eef])

    def _pose(self, q: np.ndarray) -> np.ndarray:
        pose = self.kinematics.fk(q)
        return np.concatenate([pose[:3], unwrap_angles(pose[3:], None if self._eef is None else self._eef[3:])])

    def command(self, target: np.ndarray) -> np.ndarray:
        """Stream the checked target; returns it in the action's terms (flange pose or joints)."""
        measured = self.poller.value.q
        if self.config.action_space == "eef":
            self._q_cmd = self.limits.from_pose(target, self._q_cmd, measured)
            sent = self._pose(self._q_cmd)
        else:
            self._q_cmd = sent = self.limits.from_joints(target, self._q_cmd, measured)
        try:
            self.arm.servo(self._q_cmd)
        except RuntimeError as err:  # the driver stopped its stream: the controller could not be reconnected
            raise DeviceConnectionError(self.device, f"servo stream stopped ({err})") from err
        return sent

    def resume(self) -> None:
        """Restart streaming after :meth:`stop`, holding the measured joints until the next target."""
        self.arm.start_servo()
        self._q_cmd = self.poller.value.q

    def stop(self) -> None:
        self.arm.stop()

    def close(self) -> None:
        if self.poller is not None:
            self.poller.stop()
        if self.arm is not None:
            self.arm.close()  # stops the servo stream first
        self.arm = self.poller = None
