"""``unitachand_paired``: paired human–robot touch with stock ``lerobot-record``.

The operator wears the glove and drives the Inspire hand through the ``unitachand_glove`` teleoperator
(``action_space="hand"``); both touch the same objects. Each frame records the hand (joints, 1062 taxels)
and the glove (pressures, keypoints, wrist) from the teleoperator's own stream, so the two are paired frame
by frame; the action is the retargeted hand target. The arm is not involved (mount the hand, or leave the
arm still): the recording converts to the UniTacHand "paired" schema as it is.
"""

from lerobot_robot_unitachand.config_unitachand_paired import UnitachandPairedConfig
from lerobot_robot_unitachand.inspire_rig import InspireRig


class UnitachandPaired(InspireRig):
    config_class = UnitachandPairedConfig
    name = "unitachand_paired"

    def __init__(self, config: UnitachandPairedConfig):
        super().__init__(config, arm=None, glove=config.glove, with_forces=False)
