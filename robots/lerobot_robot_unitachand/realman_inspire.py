"""``realman_inspire``: the RealMan arm with the Inspire RH56DFTP hand (see :mod:`.inspire_rig` for how it
reads, commands and stops, and :mod:`.names` for its feature keys).

Observation: arm joints, flange pose, hand joints, hand forces, 1062 taxels, cameras. Action: the flange
pose (``action_space="eef"``, IK here) or the arm joints (``"joints"``), then the 6 hand joints.
"""

from lerobot_robot_unitachand.arm_side import ArmSide
from lerobot_robot_unitachand.config_realman_inspire import RealManInspireConfig
from lerobot_robot_unitachand.inspire_rig import InspireRig


class RealManInspire(InspireRig):
    config_class = RealManInspireConfig
    name = "realman_inspire"

    def __init__(self, config: RealManInspireConfig):
        super().__init__(config, arm=ArmSide(config), glove=None, with_forces=True)
