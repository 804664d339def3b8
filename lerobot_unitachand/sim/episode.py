"""One paired demonstration: a human grasps an object while the teleoperated Inspire grasps its own copy.

Human side: the subject's canonical hand (shape β) follows a grasp synergy whose fingers close until they
touch the object, then squeeze to a grip force set by the object's weight and friction (2 m g / μ, with a
per-trial spread); mocap keypoints carry a per-trial bias and per-frame noise; the glove reads the contact
through its sensor model. Robot side: the mocap keypoints are retargeted with DexPilot (as in the paper's
teleoperation); the fingers that hold the object then close like the Inspire's force control, until their
load reaches the operator's grip; the taxels read the contact through the Inspire's sensor model.

Nothing but the object's geometry, stiffness, mass and friction reaches the readings; the object's name,
category and split are only written to the episode's metadata.
"""

import time
from dataclasses import asdict, dataclass

import numpy as np
import torch

from lerobot_unitachand.hand.base import FINGERS
from lerobot_unitachand.hand.rotations import rotation
from lerobot_unitachand.kinematics.dexpilot import DexPilotRetargeter
from scipy.spatial.transform import Rotation

from lerobot_unitachand.sim.closure import close_fingers, finger_loads
from lerobot_unitachand.sim.contact import load, signed_distance
from lerobot_unitachand.sim.grasps import SYNERGIES, HumanGrasp
from lerobot_unitachand.sim.hands import ROBOT_SKIN_SAMPLES, HumanHand, RobotHand
from lerobot_unitachand.sim.params import GRAVITY, SimParams
from lerobot_unitachand.sim.placement import PALM_PRESS, anchor, object_rotation, pose, settle_on_palm
from lerobot_unitachand.sim.timeline import PHASES, Timeline
from lerobot_unitachand.tactile.canonical import TactileProjector
from lerobot_unitachand.utils.threads import single_threaded

ORIENTATIONS = {  # wrist rotation in the world for each way of holding the hand
    "palm_up": rotation(np.array([1.0, 0.0, 0.0]), np.pi),
    "palm_side": rotation(np.array([0.0, 1.0, 0.0]), -np.pi / 2),
    "palm_down": np.eye(3),
}
INSPIRE_DOF_OF_FINGER = {"thumb": 4, "index": 3, "middle": 2, "ring": 1, "pinky": 0}
APPROACH_DISTANCE = 0.05  # m the object travels in the approach and release phases
SAG_STIFFNESS = 4000.0  # N/m: how far a held object settles along gravity (m g / k, capped)
MAX_SAG = 0.003
MOCAP_NOISE, MOCAP_BIAS = 0.002, 0.0015  # m
SAFETY_FACTOR, MIN_GRIP, MAX_GRIP = 2.5, 3.0, 25.0  # N: people hold even light objects with a few newtons


@dataclass(frozen=True)
class EpisodeSpec:
    index: int
    seed: int
    object: str
    grasp: str
    subject: int
    betas: tuple[float, ...]
    orientation: str
    split: str
    fps: float = 40.0


def grip_target(obj, rng) -> float:
    """Normal load (N) a person applies to hold ``obj``: enough friction for its weight, with a margin."""
    return float(np.clip(SAFETY_FACTOR * obj.mass * GRAVITY / max(obj.friction, 0.1), MIN_GRIP, MAX_GRIP) * rng.uniform(0.8, 1.3))


class PairedSimulator:
    def __init__(self, projector: TactileProjector, library, params: SimParams = SimParams(), glove_seed: int = 0, robot_seed: int = 0):
        self.projector, self.library, self.params = projector, library, params
        self.timings: dict[str, float] = {}  # seconds spent per stage, summed over runs (for the benchmark)
        self.human = HumanHand(projector, params, glove_seed)
        self.robot = RobotHand(projector, params, robot_seed)
        self.grasps = HumanGrasp(projector.hand)
        self.retargeter = DexPilotRetargeter(projector.robot)
        hand = projector.hand
        region_finger = [FINGERS.index(n.split("_")[0]) if n.split("_")[0] in FINGERS else -1 for n in hand.region_names]
        self.human_finger = np.array(region_finger)[hand.vertex_region]
        self.human_palm = hand.vertex_region == hand.region_id("palm")
        link_finger = {link: next((k for k, f in enumerate(FINGERS) if link.startswith(f)), -1) for link in set(self.robot.surface_link)}
        self.robot_finger = np.array([link_finger[link] for link in self.robot.surface_link])
        self.robot_palm = self.robot.surface_link == "hand_base"
        self.q_limits = projector.robot.q_limits

    def run(self, spec: EpisodeSpec) -> dict:
        """Frames (dict of (T, ...) arrays in the paired schema), the task string and the episode's metadata."""
        with single_threaded():
            return self._run(spec)

    def _lap(self, stage: str) -> None:
        now = time.perf_counter()
        self.timings[stage] = self.timings.get(stage, 0.0) + now - self._clock
        self._clock = now

    def _run(self, spec: EpisodeSpec) -> dict:
        self._clock = time.perf_counter()
        rng = np.random.default_rng(spec.seed)
        obj = self.library.get(spec.object)
        synergy = SYNERGIES[spec.grasp]
        timeline = Timeline.sample(rng, spec.fps)
        grip = grip_target(obj, rng)
        betas = np.asarray(spec.betas)
        wrist = ORIENTATIONS[spec.orientation] @ rotation(rng.normal(size=3) / np.sqrt(3), rng.normal(0, 0.15))
        gravity = wrist.T @ np.array([0.0, 0.0, -1.0])  # in the hand frame
        motion = _motion(rng, timeline, gravity, obj)
        jitter, roll = rng.normal(0, 0.003, 3), rng.uniform(0, 2 * np.pi)

        # human: where the object sits, how far each finger closes, then every frame at once
        n_active = len(synergy.active)
        theta_anchor = self.grasps.pose(self.grasps.closure(spec.grasp, np.full(n_active, 0.85)), spec.grasp)
        kp_anchor = self._human_keypoints(betas, theta_anchor)
        rot = object_rotation(_long_axis(kp_anchor, synergy.anchor, rng), roll)
        open_pose = self.grasps.pose(self.grasps.closure(spec.grasp, np.zeros(n_active)), spec.grasp)
        open_h = self.human.vertices(betas, open_pose)[0]
        human_base = self._place(obj, synergy.anchor, anchor(kp_anchor, synergy.anchor) + jitter, rot, open_h, self.human_palm)
        self._lap("human placement")
        closure_final = self._human_closure(obj, spec.grasp, betas, human_base, grip)
        self._lap("human finger closure")
        closure = self.grasps.closure(spec.grasp, closure_final[None] * timeline.closure[:, None])
        theta = self.grasps.pose(closure, spec.grasp)
        with torch.no_grad():
            out = self.projector.hand.forward(torch.tensor(betas, dtype=torch.float32)[None], torch.tensor(theta, dtype=torch.float32))
        human_skin = self.human.skin_of(out.vertices.numpy())
        keypoints = out.keypoints.numpy().astype(np.float64)
        human_poses = np.stack([motion(human_base, t) for t in range(timeline.n_frames)])
        glove_raw = self.human.device.read(self.human.pressure(human_skin, obj, human_poses, obj.stiffness)[1], rng)
        mocap = keypoints + rng.normal(0, MOCAP_BIAS, (1, 21, 3)) + rng.normal(0, MOCAP_NOISE, keypoints.shape)
        mocap -= mocap[:, :1]  # the mocap glove reports keypoints relative to the wrist
        self._lap("human frames (pose, contact, glove)")

        # robot: retarget every frame, place its copy of the object, force-limited closure of the holding fingers
        self.retargeter.reset()
        q_target = np.stack([self.retargeter.retarget(k) for k in mocap])
        self._lap("DexPilot retargeting")
        holding = np.flatnonzero(timeline.phase == PHASES.index("hold"))
        q_hold = q_target[holding[len(holding) // 2]]
        active = self._active_dofs(synergy)
        q_open = np.where(active, self.q_limits[:, 0], q_hold)
        open_r = self.robot.skin(q_open).points[0]
        # fingertips meet where they pass half-way along their closing paths, so the object sits between them
        q_anchor = q_hold if synergy.anchor in ("palm", "hook") else (q_open + q_hold) / 2
        robot_base = self._place(obj, synergy.anchor, anchor(self.projector.robot.keypoints(q_anchor), synergy.anchor) + jitter, rot,
                                 open_r, self.robot_palm)
        self._lap("robot placement")
        q_force = self._robot_closure(obj, synergy, q_hold, robot_base, grip)
        self._lap("robot force-limited closure")
        w = timeline.closure[:, None] * active[None]
        q_command = np.clip((1 - w) * q_target + w * q_force, *self.q_limits.T)
        robot_poses = np.stack([motion(robot_base, t) for t in range(timeline.n_frames)])
        q_measured = np.concatenate([q_command[:1], q_command[:-1]])  # fingers follow one frame behind
        taxel_raw = self.robot.device.read(self.robot.pressure(self.robot.skin(q_measured), obj, robot_poses, obj.stiffness)[1], rng)

        self._lap("robot frames (FK, contact, taxels)")
        frames = self._frames(obj, glove_raw, mocap, wrist, timeline, taxel_raw, q_measured, q_command)
        self._lap("UV projection + packing")
        meta = {**asdict(spec), "betas": list(spec.betas), "category": obj.category, "grip_target_n": round(grip, 3),
                "n_frames": timeline.n_frames}
        return {"frames": frames, "task": f"{spec.grasp} grasp of {obj.name}", "meta": meta}

    # --- human ------------------------------------------------------------------------------------------
    def _human_keypoints(self, betas, theta) -> np.ndarray:
        with torch.no_grad():
            out = self.projector.hand.forward(torch.tensor(betas, dtype=torch.float32)[None], torch.tensor(theta, dtype=torch.float32)[None])
        return out.keypoints[0].numpy().astype(np.float64)

    def _human_closure(self, obj, grasp, betas, obj_pose, grip) -> np.ndarray:
        """Closure of the active fingers (len(active),) that touches the object and carries ``grip`` newtons."""
        active = SYNERGIES[grasp].active
        finger = _remap(self.human_finger, [FINGERS.index(f) for f in active])
        stiffness = self.human.stiffness(obj.stiffness)
        rest_areas = self.human.skin_of.areas_of(self.human.vertices(betas, np.zeros(48)))  # areas barely change with pose

        def evaluate(levels):
            vertices = self.human.vertices(betas, self.grasps.pose(self.grasps.closure(grasp, levels), grasp))
            pressure = stiffness * np.maximum(-signed_distance(obj, np.repeat(obj_pose[None], len(levels), 0), vertices)[0], 0.0)
            areas = np.repeat(rest_areas, len(levels), 0)
            return finger_loads(pressure, areas, finger, len(active)), float(load(pressure[:1], areas[:1], self.human_palm)[0])

        return close_fingers(evaluate, len(active), grip)[0]

    # --- robot ------------------------------------------------------------------------------------------
    def _active_dofs(self, synergy) -> np.ndarray:
        mask = np.zeros(6)
        mask[[INSPIRE_DOF_OF_FINGER[f] for f in synergy.active]] = 1.0
        return mask

    def _robot_closure(self, obj, synergy, q_hold, obj_pose, grip) -> np.ndarray:
        """Joint command (6,) whose holding fingers close from open until their load carries ``grip``."""
        lo, hi = self.q_limits.T
        dofs = [INSPIRE_DOF_OF_FINGER[f] for f in synergy.active]
        finger = _remap(self.robot_finger, [FINGERS.index(f) for f in synergy.active])
        stiffness = self.robot.stiffness(obj.stiffness)

        def command(levels):
            q = np.repeat(q_hold[None], len(levels), 0)
            q[:, dofs] = lo[dofs] + levels * (hi[dofs] - lo[dofs])
            return q

        def evaluate(levels):
            points = self.robot.model.sample_surface(ROBOT_SKIN_SAMPLES, command(levels))
            pressure = stiffness * np.maximum(-signed_distance(obj, np.repeat(obj_pose[None], len(levels), 0), points)[0], 0.0)
            areas = np.full(pressure.shape, self.robot.skin_of.area)
            return finger_loads(pressure, areas, finger, len(dofs)), float(load(pressure[:1], areas[:1], self.robot_palm)[0])

        return command(close_fingers(evaluate, len(dofs), grip)[0][None])[0]

    # --- shared -----------------------------------------------------------------------------------------
    @staticmethod
    def _place(obj, kind, centre, rot, open_points, palm_mask):
        """The object's grasp pose: resting on the palm for palm grasps, at the anchor otherwise; either way
        lifted palm-wards out of the open hand if it would sink into it (it could not be there)."""
        if kind == "palm":
            return settle_on_palm(obj, open_points[palm_mask], centre, rot)
        depth = -signed_distance(obj, pose(rot, centre)[None], open_points[None])[0].min()
        return settle_on_palm(obj, open_points, centre, rot) if depth > PALM_PRESS else pose(rot, centre)

    def _frames(self, obj, glove_raw, mocap, wrist, timeline, taxel_raw, q_measured, q_command) -> dict:
        """The paired schema."""
        n = timeline.n_frames
        position = np.array([0.0, 0.0, 0.9]) + np.outer(timeline.lift, [0.0, 0.0, 0.04])
        quat = np.tile(Rotation.from_matrix(wrist).as_quat(), (n, 1))
        f32 = lambda a: np.asarray(a, dtype=np.float32)  # noqa: E731
        return {
            "observation.glove.raw": f32(glove_raw),
            "observation.glove.keypoints": f32(mocap.reshape(n, 63)),
            "observation.glove.pose": f32((mocap[:, 1:] - mocap[:, :1]).reshape(n, 60)),
            "observation.glove.wrist_pose": f32(np.concatenate([position, quat], 1)),
            "observation.inspire.raw": f32(taxel_raw),
            "observation.inspire.joints": f32(q_measured),
            "observation.uv.human": f32(self.projector.compact("glove", glove_raw)),
            "observation.uv.robot": f32(self.projector.compact("inspire", taxel_raw)),
            "observation.object_id": np.full((n, 1), self.library.object_id(obj.name), dtype=np.int64),
            "observation.category_id": np.full((n, 1), self.library.categories.index(obj.category), dtype=np.int64),
            "action": f32(q_command),
        }


def _remap(finger_of_point: np.ndarray, finger_ids: list[int]) -> np.ndarray:
    """Per point: its position among ``finger_ids`` (the fingers being solved), -1 for any other point."""
    table = np.full(len(FINGERS) + 1, -1)
    table[finger_ids] = np.arange(len(finger_ids))
    return table[finger_of_point]


def _long_axis(kp, kind, rng) -> np.ndarray:
    """Direction of the object's symmetry axis: across the palm for palm/hook grasps, otherwise across the
    line along which the fingers squeeze it."""
    if kind in ("palm", "hook"):
        return np.array([1.0, 0.0, 0.0])
    squeeze = kp[4] - (kp[8] if kind != "tripod" else (kp[8] + kp[12]) / 2)
    other = np.cross(squeeze, rng.normal(size=3))
    return other / np.linalg.norm(other)


def _motion(rng, timeline, gravity, obj):
    """The object's motion relative to its grasp pose: approach/release travel, sag under load, wobble."""
    approach_dir = np.array([0.0, 0.0, 1.0])
    sag = min(obj.mass * GRAVITY / SAG_STIFFNESS, MAX_SAG)
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    angle, shift = rng.uniform(np.deg2rad(3), np.deg2rad(8)), rng.normal(0, 0.0015, 3)

    def at(base: np.ndarray, t: int) -> np.ndarray:
        out = base.copy()
        out[:3, 3] += timeline.approach[t] * APPROACH_DISTANCE * approach_dir + timeline.lift[t] * sag * gravity
        out[:3, 3] += timeline.perturb[t] * shift
        out[:3, :3] = rotation(axis, timeline.perturb[t] * angle) @ base[:3, :3]
        return out

    return at
