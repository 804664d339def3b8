"""Every parameter of the task environments, in one place (SI units: m, s, rad, N).

World frame: the RealMan arm's base frame (``kinematics.realman``), z up, x forward (away from the arm), y to
the arm's left; the table top is the plane z = 0. The end effector (EEF) is the hand frame's origin
(docs/architecture.md: the canonical wrist joint, the Inspire's wrist mounting face); each task holds the
hand at one fixed orientation and moves only the EEF position. Both domains share the world and its
geometry: an EEF pose means the same in human demonstrations and robot episodes.

Rates and lengths: every task runs at ``FPS`` (20 Hz: a control loop at half the paper's 40 Hz recording
rate, so an action chunk of 16 covers 0.8 s and one of 64 covers 3.2 s). ``episode_steps`` is each task's
time limit (``max_episode_steps`` of its gym id); a task also ends earlier when its outcome is decided
(an object released, or the time limit for tasks judged at the end).
"""

from dataclasses import dataclass

import numpy as np

FPS = 20
IMAGE_SIZE = 96  # px, square: the one-shot camera's default size, and the size of every render()
IMAGE_SIZE_RANGE = (32, 512)


def hand_orientation(distal, palmar) -> np.ndarray:
    """Rotation world <- hand (columns: the hand's radial x, distal y, palmar z in the world)."""
    y, z = np.asarray(distal, dtype=float), np.asarray(palmar, dtype=float)
    y, z = y / np.linalg.norm(y), z / np.linalg.norm(z)
    return np.stack([np.cross(y, z), y, z], axis=1)


# fingers forward, palm facing left, thumb up: side grasps of upright objects (their axis along the thumb)
SIDE_GRASP = hand_orientation([1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
# fingers forward, palm down, thumb left: the flat hand touches objects from above
PALM_DOWN = hand_orientation([1.0, 0.0, 0.0], [0.0, 0.0, -1.0])


@dataclass(frozen=True)
class Area:
    """A rectangle on the table (a basket or a placing spot), axis-aligned."""

    name: str
    centre: tuple[float, float]  # m, world x, y
    half_size: tuple[float, float]  # m
    color: tuple[float, float, float]  # RGB in [0, 1], for rendering

    def contains(self, xy) -> bool:
        return bool(np.all(np.abs(np.asarray(xy)[:2] - self.centre) <= self.half_size))


@dataclass(frozen=True)
class PickPlace:
    """Shared by SoftHardPickPlace and OneShotManipulation: pick at a fixed spot, carry, place.

    The hand grasps by a reflex: once the EEF is within ``grasp_tolerance`` of the object's grasp pose, the
    power grasp closes over ``close_steps`` frames and holds. The held object counts as lifted once its
    lowest point is ``lift_clearance`` above the table; lowered again to ``release_clearance``, the hand
    opens and the episode ends: success iff the object's centre is then over the correct area. The grasp
    pose is where the canonical hand (shape β*) would hold the object in a power grasp; each hand then
    holds it at its own anchor, offset by how far the EEF is from that pose (as in the paired data, where
    each hand holds its own copy)."""

    pick_xy: tuple[float, float] = (0.46, 0.0)
    grasp: str = "power"  # the synergy (sim.grasps) of the reflex
    grasp_tolerance: float = 0.02  # m, EEF distance from the grasp pose at which the reflex fires
    close_steps: int = 10  # frames the reflex takes to close (0.5 s)
    lift_clearance: float = 0.05  # m
    release_clearance: float = 0.03  # m
    start_height: float = 0.12  # m, the episode starts with the EEF this far above the grasp pose ...
    start_jitter: float = 0.03  # m, ... plus a uniform offset of up to this much per axis
    carry_height: float = 0.14  # m above the grasp pose: how high the expert carries
    eef_speed: float = 0.3  # m/s, the EEF's top speed (the policy's target is approached at it)
    object_jitter: float = 0.003  # m, s.d. of the in-hand placement noise (the paired data's)
    orientation_tolerance_deg: float = 20.0  # the reflex needs the hand about upright (joint-space policies)
    pick_marker_radius: float = 0.045  # m, the drawn pick spot
    expert_aligned: float = 0.005  # m: the expert moves on to its next waypoint once this close


@dataclass(frozen=True)
class SoftHard:
    """SoftHardPickPlace: soft objects (stiffness < SOFT_MAX_STIFFNESS) go left, hard ones right."""

    episode_steps: int = 160  # 8 s; the expert needs about 4 s
    soft: Area = Area("soft basket (left)", (0.42, 0.24), (0.08, 0.08), (0.45, 0.75, 0.45))
    hard: Area = Area("hard basket (right)", (0.42, -0.24), (0.08, 0.08), (0.45, 0.55, 0.85))
    workspace: tuple[tuple[float, ...], tuple[float, ...]] = ((0.15, -0.40, 0.0), (0.60, 0.40, 0.35))  # EEF box
    object_sets: tuple[str, ...] = ("seen", "unseen")  # -> library sets softhard_seen / softhard_unseen


@dataclass(frozen=True)
class OneShot:
    """OneShotManipulation: full bottles to their own spot (one per bottle type), empty ones to a basket.

    The arm is a RealMan RM65 (``arm_model``) whose flange carries the hand (``flange_to_hand``); the policy
    commands its 6 joints, which move towards the targets at ``joint_speed``."""

    episode_steps: int = 200  # 10 s; the expert needs about 5 s
    arm_model: str = "RM65"
    joint_speed: float = 1.5  # rad/s
    # rotation flange <- hand, row by row (its columns are the hand's x, y, z in the flange frame): the fingers
    # point along the flange's z; this mount keeps the side-grasp flange pose clear of the Euler singularity
    flange_to_hand: tuple = ((0.0, 0.0, 1.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
    empty: Area = Area("empty basket", (0.44, -0.24), (0.07, 0.07), (0.55, 0.45, 0.35))
    # one placing spot per bottle pair (library bottle_pairs() order), drawn in its bottle's colour; the layout
    # keeps every pose the expert passes through within the RM65's reach with the hand in side-grasp pose
    full_spots: tuple[tuple[float, float], ...] = ((0.40, 0.17), (0.54, 0.17), (0.47, 0.31))
    spot_half_size: float = 0.05
    camera: str = "front"  # the dataset key observation.images.<camera>
    home_seed_deg: tuple[float, ...] = (0.0, -60.0, -120.0, 0.0, 95.0, -90.0)  # IK seed of the start pose


@dataclass(frozen=True)
class Locating:
    """ObjectLocating: the flat hand, palm down, touches the object from a fixed pose; the policy then moves
    the EEF (x, y) to where a direct grasp would succeed.

    The object stands anywhere in ``area`` (uniform): 20 cm along the fingers (world x) by 10 cm across
    (world y), centred under the hand point ``touch_point`` (hand frame) when the EEF is at ``touch_xy``;
    which part of the hand it touches follows from the offset. The touch is a guarded move: the hand comes
    down until it presses on the object with ``touch_force`` (searched in ``touch_step`` steps, at most
    ``touch_depth`` past the first contact), and stays in contact while the EEF is within ``touch_slip`` of
    the touch pose (elsewhere it hovers clear). Success: at the end, the EEF is within ``tolerance`` of the
    grasp pose that puts the canonical hand's power-grasp anchor over the object."""

    episode_steps: int = 64  # 3.2 s: one action chunk of 64 (the paper's)
    touch_xy: tuple[float, float] = (0.30, 0.0)
    touch_point: tuple[float, float] = (0.0, 0.12)  # hand frame (x radial, y distal): mid-hand
    area: tuple[float, float] = (0.20, 0.10)  # m, full extent along world x, y
    touch_force: float = 5.0  # N
    touch_step: float = 0.00025  # m
    touch_depth: float = 0.012  # m
    touch_slip: float = 0.004  # m
    touch_steps: int = 8  # frames the expert keeps touching before it moves (0.4 s)
    hover: float = 0.03  # m the hand lifts off once it moves (drawn only)
    tolerance: float = 0.025  # m
    eef_speed: float = 0.2  # m/s
    # the EEF box: every grasp pose (touch_xy + the touch point's offset from the grasp anchor + the area),
    # with about 7 cm to spare
    workspace: tuple[tuple[float, ...], tuple[float, ...]] = ((0.18, -0.12), (0.52, 0.12))


@dataclass(frozen=True)
class Compliant:
    """CompliantControl: the hand holds a fist closed around a handle (a cylinder of ``handle_radius``, then
    taken away); a person hooks a finger (a capsule) into it and drags it in one of ``directions``.

    The finger pushes from the handle's axis along the drag direction (jittered by ``direction_jitter``)
    until it presses with a force drawn from ``push_force``, ramping up over ``ramp_steps`` frames. The hand
    is yawed by ``hand_yaw`` so that the five drags, which land on the palm and the inner faces of the
    curled fingers in both hands (the channel is open on its proximal-palmar side, where a pull would slip
    out), read as the world directions right, forward-right, forward, forward-left and left. The policy
    outputs EEF displacements (Δx, Δy) per frame, each component within ``max_step``;
    success: the EEF's net displacement is at least ``min_travel`` long and within ``tolerance`` of the drag
    direction (half the spacing of the directions)."""

    episode_steps: int = 20  # 1 s
    directions_deg: tuple[float, ...] = (-80.0, -40.0, 0.0, 40.0, 80.0)  # world, from +x towards +y
    hand_yaw_deg: float = 30.0
    handle_radius: float = 0.018
    handle_length: float = 0.12
    handle_rounding: float = 0.003  # m, its rims
    handle_stiffness: float = 50000.0  # N/m, a rigid handle
    handle_mass: float = 0.1  # kg
    grip: float = 8.0  # N the fist squeezed the handle with
    finger_radius: float = 0.008
    finger_length: float = 0.08
    finger_stiffness: float = 3000.0  # N/m, a person's finger
    push_force: tuple[float, float] = (4.0, 10.0)  # N, uniform
    max_push: float = 0.04  # m the finger travels at most ...
    push_step: float = 0.0005  # m ... searched in steps of this much for the drawn force
    direction_jitter_deg: float = 4.0
    ramp_steps: int = 4
    max_step: float = 0.01  # m per frame and axis
    min_travel: float = 0.01  # m
    tolerance_deg: float = 20.0
    start_xy: tuple[float, float] = (0.35, 0.0)
    start_jitter: float = 0.02  # m, uniform per axis
    height: float = 0.20  # m, EEF height


@dataclass(frozen=True)
class Classification:
    """ObjectClassification: the hand holds one of the ``classification`` set's ten classes (nine objects
    and "empty", the hand closed on nothing), in a grasp a person would use for it (``paired.grasp_options``;
    any type for "empty"), wobbling slightly in the hand. The action is a score per class, in the set's
    order; the prediction is the argmax of the scores summed over the episode, judged at its end."""

    episode_steps: int = 10  # 0.5 s
    hold_xy: tuple[float, float] = (0.35, 0.0)
    hold_height: float = 0.20  # m
    hold_jitter: float = 0.05  # m, uniform per axis: where the hand holds the object (the state)
    wobble_shift: float = 0.0015  # m, s.d. of the in-hand motion's amplitude (the paired data's)
    wobble_angle_deg: tuple[float, float] = (3.0, 8.0)  # amplitude range of the in-hand rotation
    object_jitter: float = 0.003  # m, s.d. of the in-hand placement


@dataclass(frozen=True)
class Camera:
    """The fixed third-person pinhole camera of the renderer (world frame)."""

    position: tuple[float, float, float] = (0.95, 0.0, 0.62)
    target: tuple[float, float, float] = (0.38, 0.0, 0.04)
    fov_deg: float = 58.0
    supersample: int = 2  # drawn at this multiple of the size, then area-averaged (anti-aliasing)


@dataclass(frozen=True)
class Scene:
    """What the renderer draws besides the task's areas and objects."""

    table: tuple[tuple[float, float], tuple[float, float]] = ((0.10, -0.50), (0.75, 0.50))  # (x0, y0), (x1, y1)
    table_color: tuple[float, float, float] = (0.62, 0.55, 0.47)
    floor_color: tuple[float, float, float] = (0.25, 0.25, 0.28)
    skin_color: tuple[float, float, float] = (0.92, 0.72, 0.60)  # the human hand and forearm
    robot_color: tuple[float, float, float] = (0.60, 0.62, 0.65)  # the Inspire and the arm
    forearm_length: float = 0.25  # m drawn behind the wrist (human forearm, robot's last links)
    forearm_width: float = 0.05


PICK_PLACE, SOFTHARD, ONESHOT = PickPlace(), SoftHard(), OneShot()
LOCATING, COMPLIANT, CLASSIFICATION = Locating(), Compliant(), Classification()
CAMERA, SCENE = Camera(), Scene()
