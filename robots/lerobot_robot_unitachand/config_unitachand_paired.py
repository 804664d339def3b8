"""Configuration of ``unitachand_paired``: the Inspire hand teleoperated by the glove, both recorded."""

from dataclasses import dataclass, field

from lerobot.robots import RobotConfig

from lerobot_robot_unitachand.config_inspire_rig import InspireRigConfig
from lerobot_robot_unitachand.glove_hub import GloveStreamConfig


@RobotConfig.register_subclass("unitachand_paired")
@dataclass
class UnitachandPairedConfig(InspireRigConfig):
    glove: GloveStreamConfig = field(default_factory=GloveStreamConfig)  # the teleoperator's stream
