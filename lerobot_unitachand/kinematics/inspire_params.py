"""Parameter table of our authored Inspire RH56DFTP (right hand) model: the one source of its numbers.

Published joint facts (research hardware.md §1.5): joint limits, mimic multipliers/offsets, tip distances
past the intermediate joint, base→proximal joints 0.136 m, proximal→intermediate 0.032 m. Everything else
(palm 75 × 136 × 30 mm, 19 mm finger spacing, link cross-sections, thumb placement and lengths, masses) is
our own plausible choice; no vendor mesh or third-party URDF was used.

Frames (docs/architecture.md): ``hand_base`` has its origin at the centre of the wrist mounting face,
+x radial, +y distal, +z palmar. Every other link frame follows one convention, so fingers and thumb share
the geometry code: +y runs along the link towards its tip, +z points out of its pad (the flexion side),
and its joint turns about +x, so a positive angle curls the tip towards +z. Each link body is one box.
"""

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

FINGERS = ("pinky", "ring", "middle", "index")  # Inspire DoF order
DOF_NAMES = ("pinky", "ring", "middle", "index", "thumb_bend", "thumb_rotation")
DOF_JOINTS = (
    "pinky_proximal_joint",
    "ring_proximal_joint",
    "middle_proximal_joint",
    "index_proximal_joint",
    "thumb_proximal_pitch_joint",
    "thumb_proximal_yaw_joint",
)
ROOT_LINK = "hand_base"
# Faces of a link box that carry taxels, by their outward normal in link axes.
FACE_NORMALS = {"palmar": (0.0, 0.0, 1.0), "tip": (0.0, 1.0, 0.0)}

# --- palm and fingers -----------------------------------------------------------------------------------
PALM_SIZE = (0.075, 0.136, 0.030)  # x width, y wrist face → proximal joints, z thickness
FINGER_X = {"pinky": -0.0285, "ring": -0.0095, "middle": 0.0095, "index": 0.0285}  # 19 mm spacing
PROXIMAL_JOINT_Y = 0.136  # published
PROXIMAL_JOINT_Z = 0.005  # joint axis slightly palmar of the palm mid-plane: pads nearly flush with the palm
PROXIMAL_LENGTH = 0.032  # published, proximal → intermediate joint
TIP_LENGTH = {"pinky": 0.037, "ring": 0.045, "middle": 0.048, "index": 0.045}  # published, intermediate → tip
PROXIMAL_SECTION = (0.016, 0.014)  # link box width (x) × thickness (z)
INTERMEDIATE_SECTION = (0.015, 0.012)
FINGER_LIMIT = (0.0, 1.47)  # published
INTERMEDIATE_MIMIC = (1.06399, -0.04545)  # published: q_intermediate = 1.06399 q_proximal − 0.04545

# --- thumb ----------------------------------------------------------------------------------------------
THUMB_YAW_ORIGIN = (0.030, 0.045, 0.008)  # on the radial, palmar side of the lower palm
THUMB_YAW_AXIS = (0.0, -1.0, 0.0)  # along the palm: positive yaw swings the thumb from +x towards +z
THUMB_YAW_LIMIT = (0.0, 1.308)  # published
THUMB_PITCH_ORIGIN = (0.018, 0.006, 0.012)  # in thumb_proximal_base (= hand axes at yaw 0)
THUMB_SPREAD_DEG = 40.0  # at q = 0 the thumb points this far from +y towards +x, in the palm plane
THUMB_PAD_TILT_DEG = 45.0  # ... with its pad facing the fingers, tilted this far towards +z
THUMB_PITCH_LIMIT = (0.0, 0.6)  # published
THUMB_MIMIC = {"thumb_intermediate": 1.334, "thumb_distal": 0.667}  # published, × pitch
THUMB_BASE_BOX = ((0.026, 0.020, 0.018), (0.009, 0.003, 0.003))  # (size, centre) in thumb_proximal_base
THUMB_LENGTH = {"thumb_proximal": 0.050, "thumb_intermediate": 0.022, "thumb_distal": 0.032}
THUMB_SECTION = {"thumb_proximal": (0.018, 0.016), "thumb_intermediate": (0.017, 0.015), "thumb_distal": (0.016, 0.014)}

# Nominal values for simulators, not measurements: total mass spread over the boxes at one density.
TOTAL_MASS = 0.54
JOINT_EFFORT = 1.0
JOINT_VELOCITY = 3.0


@dataclass(frozen=True)
class Box:
    size: tuple[float, float, float]
    center: tuple[float, float, float]


@dataclass(frozen=True)
class Link:
    name: str
    box: Box | None  # None for the massless tip frames


@dataclass(frozen=True)
class Joint:
    name: str
    parent: str
    child: str
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    axis: tuple[float, float, float] | None  # None: fixed joint
    limit: tuple[float, float] | None = None
    mimic: tuple[str, float, float] | None = None  # (source joint, multiplier, offset)


def _phalanx_box(length: float, section: tuple[float, float]) -> Box:
    return Box((section[0], length, section[1]), (0.0, length / 2, 0.0))


def _mimic_limit(limit: tuple[float, float], multiplier: float, offset: float) -> tuple[float, float]:
    return (multiplier * limit[0] + offset, multiplier * limit[1] + offset)


def _finger(name: str) -> tuple[list[Link], list[Joint]]:
    proximal, intermediate, tip = f"{name}_proximal", f"{name}_intermediate", f"{name}_tip"
    links = [
        Link(proximal, _phalanx_box(PROXIMAL_LENGTH, PROXIMAL_SECTION)),
        Link(intermediate, _phalanx_box(TIP_LENGTH[name], INTERMEDIATE_SECTION)),
        Link(tip, None),
    ]
    mult, off = INTERMEDIATE_MIMIC
    joints = [
        Joint(f"{proximal}_joint", ROOT_LINK, proximal, (FINGER_X[name], PROXIMAL_JOINT_Y, PROXIMAL_JOINT_Z),
              (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), FINGER_LIMIT),
        Joint(f"{intermediate}_joint", proximal, intermediate, (0.0, PROXIMAL_LENGTH, 0.0), (0.0, 0.0, 0.0),
              (1.0, 0.0, 0.0), _mimic_limit(FINGER_LIMIT, mult, off), (f"{proximal}_joint", mult, off)),
        Joint(f"{tip}_joint", intermediate, tip, (0.0, TIP_LENGTH[name], 0.0), (0.0, 0.0, 0.0), None),
    ]
    return links, joints


def thumb_rotation() -> np.ndarray:
    """Orientation of the thumb's link frames in hand axes at q = 0 (columns: flexion axis, length, pad)."""
    spread, tilt = np.radians(THUMB_SPREAD_DEG), np.radians(THUMB_PAD_TILT_DEG)
    along = np.array([np.sin(spread), np.cos(spread), 0.0])
    towards_fingers = np.array([-np.cos(spread), np.sin(spread), 0.0])
    pad = np.cos(tilt) * towards_fingers + np.sin(tilt) * np.array([0.0, 0.0, 1.0])
    return np.column_stack([np.cross(along, pad), along, pad])


def _thumb() -> tuple[list[Link], list[Joint]]:
    links = [Link("thumb_proximal_base", Box(*THUMB_BASE_BOX))]
    links += [Link(name, _phalanx_box(THUMB_LENGTH[name], THUMB_SECTION[name])) for name in THUMB_LENGTH]
    links.append(Link("thumb_tip", None))
    rpy = tuple(float(a) for a in Rotation.from_matrix(thumb_rotation()).as_euler("xyz"))  # URDF rpy
    zero, x_axis = (0.0, 0.0, 0.0), (1.0, 0.0, 0.0)
    pitch = "thumb_proximal_pitch_joint"
    joints = [
        Joint("thumb_proximal_yaw_joint", ROOT_LINK, "thumb_proximal_base", THUMB_YAW_ORIGIN, zero,
              THUMB_YAW_AXIS, THUMB_YAW_LIMIT),
        Joint(pitch, "thumb_proximal_base", "thumb_proximal", THUMB_PITCH_ORIGIN, rpy, x_axis, THUMB_PITCH_LIMIT),
    ]
    chain = list(THUMB_LENGTH)
    for parent, child in zip(chain, chain[1:]):
        mult = THUMB_MIMIC[child]
        joints.append(Joint(f"{child}_joint", parent, child, (0.0, THUMB_LENGTH[parent], 0.0), zero, x_axis,
                            _mimic_limit(THUMB_PITCH_LIMIT, mult, 0.0), (pitch, mult, 0.0)))
    joints.append(Joint("thumb_tip_joint", chain[-1], "thumb_tip", (0.0, THUMB_LENGTH[chain[-1]], 0.0), zero, None))
    return links, joints


def _table() -> tuple[tuple[Link, ...], tuple[Joint, ...]]:
    links = [Link(ROOT_LINK, Box(PALM_SIZE, (0.0, PALM_SIZE[1] / 2, 0.0)))]
    joints: list[Joint] = []
    for part in [_finger(name) for name in FINGERS] + [_thumb()]:
        links += part[0]
        joints += part[1]
    return tuple(links), tuple(joints)


LINKS, JOINTS = _table()  # joints parent-first, so forward kinematics can walk them in order
LINK_NAMES = tuple(link.name for link in LINKS)
SURFACE_LINKS = tuple(link.name for link in LINKS if link.box is not None)  # links that can carry taxels
MOVING_JOINTS = tuple(j.name for j in JOINTS if j.axis is not None)  # the 12 revolute joints, mimics included
