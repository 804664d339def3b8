"""The scalar feature keys of our robots and teleoperator, in one place.

LeRobot stores every ``float`` feature of a robot in ``observation.state`` (names in key order) and
``lerobot-rollout`` keeps only the keys ending in ``.pos`` or ``.vel``. So **every scalar key here ends in
``.pos``** — "pos" reads as "a scalar channel", also for forces and taxels — and a policy trained on a
``lerobot-record`` dataset is fed the very same ``observation.state`` by stock ``lerobot-rollout``. The
groups follow the UniTacHand converter's scheme (``lerobot_unitachand.datasets``):

=================  ===========================================  =====================================
group              key                                          unit
=================  ===========================================  =====================================
arm joints         ``arm.j1.pos`` .. ``arm.j<dof>.pos``          rad
end effector       ``eef.{x,y,z,rx,ry,rz}.pos``                  m, rad (flange, R = Rz·Ry·Rx)
hand joints        ``hand.<dof>.pos``                            rad, Inspire DoF order
hand forces        ``force.<dof>.pos``                           N (FORCE_ACT)
taxels             ``tactile.<patch>_r<row>_c<col>.pos``          counts 0..4095, Modbus address order
glove pressures    ``glove.p000.pos`` .. ``glove.p136.pos``      device counts, glove_137 order
keypoints          ``mocap.kp00_x.pos`` .. ``mocap.kp20_z.pos``   m, hand frame
wrist              ``wrist.{x,y,z,qx,qy,qz,qw}.pos``             m, unit quaternion (world ← hand)
=================  ===========================================  =====================================
"""

from lerobot_unitachand.datasets.schema import keypoint_names
from lerobot_unitachand.drivers.glove_stream import N_PRESSURES
from lerobot_unitachand.drivers.inspire_protocol import DOF_NAMES
from lerobot_unitachand.tactile.inspire_layout import InspireLayout, load_inspire_layout

ACTION_SPACES = ("eef", "joints", "hand")  # arm flange pose, arm joints, or no arm part (hand only)
EEF_AXES = ("x", "y", "z", "rx", "ry", "rz")
WRIST_AXES = ("x", "y", "z", "qx", "qy", "qz", "qw")


def _keys(group: str, names) -> list[str]:
    return [f"{group}.{name}.pos" for name in names]


def arm_joints(dof: int) -> list[str]:
    return _keys("arm", (f"j{i}" for i in range(1, dof + 1)))


EEF = _keys("eef", EEF_AXES)
HAND = _keys("hand", DOF_NAMES)
FORCE = _keys("force", DOF_NAMES)
GLOVE = _keys("glove", (f"p{i:03d}" for i in range(N_PRESSURES)))
MOCAP = _keys("mocap", keypoint_names())
WRIST = _keys("wrist", WRIST_AXES)


def taxel_names(layout: InspireLayout | None = None) -> list[str]:
    """``<patch>_r<row>_c<col>`` of every taxel in tactile-vector order (each patch's storage order)."""
    layout = layout if layout is not None else load_inspire_layout()
    return [f"{p.name}_r{r}_c{c}" for p in layout.patches for r, c in p.grid_index()]


def taxels(layout: InspireLayout | None = None) -> list[str]:
    return _keys("tactile", taxel_names(layout))


def check_action_space(action_space: str) -> str:
    if action_space not in ACTION_SPACES:
        raise ValueError(f"action_space: expected one of {ACTION_SPACES}, got {action_space!r}")
    return action_space


def arm_action(action_space: str, dof: int) -> list[str]:
    """The arm part of the action: the flange pose (IK on the robot side), the joints, or none."""
    return {"eef": EEF, "joints": arm_joints(dof), "hand": []}[check_action_space(action_space)]


def action(action_space: str, dof: int) -> list[str]:
    """Arm targets (if any), then the 6 Inspire joint targets: the same keys for the robots, the passive human
    robot and the glove teleoperator."""
    return arm_action(action_space, dof) + HAND


HUMAN = GLOVE + MOCAP + WRIST  # what the glove records
