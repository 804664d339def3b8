"""Configuration of ``unitachand_human``: the passive "robot" of human-only recording (glove, no arm)."""

from dataclasses import dataclass, field

from lerobot.cameras import CameraConfig
from lerobot.robots import RobotConfig

from lerobot_robot_unitachand.config_realman_inspire import HOME_JOINTS_DEG, check_home_joints
from lerobot_robot_unitachand.glove_hub import GloveStreamConfig
from lerobot_robot_unitachand.names import check_action_space


@RobotConfig.register_subclass("unitachand_human")
@dataclass
class UnitachandHumanConfig(RobotConfig):
    glove: GloveStreamConfig = field(default_factory=GloveStreamConfig)  # the teleoperator's stream
    action_space: str = "eef"  # the action keys of the robot the demonstrations are for (as the teleop's)
    arm_model: str = "RM65"
    home_joints_deg: list[float] = field(default_factory=lambda: list(HOME_JOINTS_DEG))  # the state before an action
    cameras: dict[str, CameraConfig] = field(default_factory=dict)

    def __post_init__(self):
        super().__post_init__()
        check_action_space(self.action_space)
        check_home_joints(self.arm_model, self.home_joints_deg)
