"""Configuration of ``realman_inspire``: the RealMan arm with the Inspire RH56DFTP hand."""

from dataclasses import dataclass, field

from lerobot.robots import RobotConfig

from lerobot_robot_unitachand.config_inspire_rig import InspireRigConfig
from lerobot_robot_unitachand.names import check_action_space
from lerobot_unitachand.drivers.realman import DEFAULT_HOST as ARM_HOST
from lerobot_unitachand.drivers.realman import DEFAULT_PORT as ARM_PORT
from lerobot_unitachand.kinematics.realman import arm_model

HOME_JOINTS_DEG = [0.0, -30.0, -60.0, 0.0, -90.0, 0.0]  # RM65: flange ~0.34 m in front, ~0.32 m up, hand down


def check_home_joints(model: str, home_joints_deg: list[float]) -> None:
    dof = arm_model(model).dof
    if len(home_joints_deg) != dof:
        raise ValueError(f"home_joints_deg: expected {dof} angles for {model}, got {home_joints_deg}")


@RobotConfig.register_subclass("realman_inspire")
@dataclass
class RealManInspireConfig(InspireRigConfig):
    arm_host: str = ARM_HOST
    arm_port: int = ARM_PORT
    arm_model: str = "RM65"  # or "RM75"
    # action: "eef" = flange pose [x, y, z, rx, ry, rz] (IK here), "joints" = arm joints; then 6 hand joints
    action_space: str = "eef"
    home_joints_deg: list[float] = field(default_factory=lambda: list(HOME_JOINTS_DEG))
    move_home_on_connect: bool = True  # planned move at home_speed before streaming starts
    home_speed: float = 0.2  # fraction of the joint speed limits
    joint_margin_deg: float = 2.0  # targets stay this far inside the joint limits
    workspace_min_m: list[float] = field(default_factory=lambda: [-0.65, -0.65, 0.05])  # flange box, base frame
    workspace_max_m: list[float] = field(default_factory=lambda: [0.65, 0.65, 1.0])
    max_joint_step_deg: float = 2.0  # per send_action, from the measured joints (80 deg/s at 40 Hz)
    servo_speed_scale: float = 0.5  # the servo stream's own cap, fraction of the joint speed limits
    arm_rate_hz: float = 100.0  # arm state (UDP push, or a TCP query when the push is stale)

    def __post_init__(self):
        super().__post_init__()
        if check_action_space(self.action_space) == "hand":
            raise ValueError("action_space: realman_inspire moves the arm: 'eef' or 'joints' "
                             "(hand only: unitachand_paired)")
        check_home_joints(self.arm_model, self.home_joints_deg)
