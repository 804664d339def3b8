"""LeRobot plugin of lerobot-unitachand (discovered by its distribution name, ``lerobot_robot_*``).

Registers the robots ``realman_inspire`` (RealMan arm + Inspire hand), ``unitachand_paired`` (Inspire hand +
the glove that drives it) and ``unitachand_human`` (human-only recording), the teleoperator
``unitachand_glove`` and the camera ``unitachand_sim``, plus UniTacHand's processor steps. Feature keys:
:mod:`.names`.
"""

from lerobot_unitachand import register

from lerobot_robot_unitachand.config_realman_inspire import RealManInspireConfig
from lerobot_robot_unitachand.config_sim_camera import UnitachandSimCameraConfig
from lerobot_robot_unitachand.config_unitachand_glove import UnitachandGloveConfig
from lerobot_robot_unitachand.config_unitachand_human import UnitachandHumanConfig
from lerobot_robot_unitachand.config_unitachand_paired import UnitachandPairedConfig
from lerobot_robot_unitachand.realman_inspire import RealManInspire
from lerobot_robot_unitachand.sim_camera import UnitachandSimCamera
from lerobot_robot_unitachand.unitachand_glove import UnitachandGlove
from lerobot_robot_unitachand.unitachand_human import UnitachandHuman
from lerobot_robot_unitachand.unitachand_paired import UnitachandPaired

register()

__all__ = ["RealManInspire", "RealManInspireConfig", "UnitachandGlove", "UnitachandGloveConfig", "UnitachandHuman",
           "UnitachandHumanConfig", "UnitachandPaired", "UnitachandPairedConfig", "UnitachandSimCamera",
           "UnitachandSimCameraConfig"]
