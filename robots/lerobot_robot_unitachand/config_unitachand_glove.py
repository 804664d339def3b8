"""Configuration of the ``unitachand_glove`` teleoperator: glove keypoints → Inspire joints (DexPilot),
wrist pose → arm target (flange pose, or joints by IK)."""

from dataclasses import dataclass, field

from lerobot.teleoperators import TeleoperatorConfig

from lerobot_robot_unitachand.config_realman_inspire import HOME_JOINTS_DEG, check_home_joints
from lerobot_robot_unitachand.glove_hub import GloveStreamConfig
from lerobot_robot_unitachand.names import check_action_space
from lerobot_unitachand.kinematics.dexpilot import DEFAULT_SCALING


@TeleoperatorConfig.register_subclass("unitachand_glove")
@dataclass
class UnitachandGloveConfig(TeleoperatorConfig):
    glove: GloveStreamConfig = field(default_factory=GloveStreamConfig)
    action_space: str = "eef"  # the robot's: "eef" (flange pose), "joints" (IK here) or "hand" (no arm part)
    arm_model: str = "RM65"
    home_joints_deg: list[float] = field(default_factory=lambda: list(HOME_JOINTS_DEG))  # the robot's home
    retarget_scaling: float = DEFAULT_SCALING  # Inspire / human hand size for DexPilot
    # used by calibrate() (then stored in the calibration file, which wins over these afterwards):
    scale: float = 1.0  # arm translation per wrist translation
    world_to_base_rpy_deg: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])  # glove world axes → arm base

    def __post_init__(self):
        check_action_space(self.action_space)
        check_home_joints(self.arm_model, self.home_joints_deg)
        if len(self.world_to_base_rpy_deg) != 3 or not 0 < self.scale <= 10:
            raise ValueError(f"world_to_base_rpy_deg / scale: expected 3 angles and a scale in (0, 10], got "
                             f"{self.world_to_base_rpy_deg} / {self.scale}")
