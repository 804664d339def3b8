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
from scipy.spatial.transform import Rotation

from lerobot_unitachand.hand.rotations import rotation
from lerobot_unitachand.kinematics.dexpilot import DexPilotRetargeter
from lerobot_unitachand.sim.grasps import SYNERGIES
from lerobot_unitachand.sim.params import GRAVITY, SimParams
from lerobot_unitachand.sim.placement import anchor, object_rotation
from lerobot_unitachand.sim.sides import Contact, HumanSide, RobotSide, grip_target
from lerobot_unitachand.sim.timeline import PHASES, Timeline
from lerobot_unitachand.tactile.canonical import TactileProjector
from lerobot_unitachand.utils.threads import single_threaded

ORIENTATIONS = {  # wrist rotation in the world for each way of holding the hand
    "palm_up": rotation(np.array([1.0, 0.0, 0.0]), np.pi),
    "palm_side": rotation(np.array([0.0, 1.0, 0.0]), -np.pi / 2),
    "palm_down": np.eye(3),
}
APPROACH_DISTANCE = 0.05  # m the object travels in the approach and release phases
SAG_STIFFNESS = 4000.0  # N/m: how far a held object settles along gravity (m g / k, capped)
MAX_SAG = 0.003
MOCAP_NOISE, MOCAP_BIAS = 0.002, 0.0015  # m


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


class PairedSimulator:
    def __init__(self, projector: TactileProjector, library, params: SimParams = SimParams(), glove_seed: int = 0, robot_seed: int = 0):
        self.projector, self.library, self.params = projector, library, params
        self.timings: dict[str, float] = {}  # seconds spent per stage, summed over runs (for the benchmark)
        self.human = HumanSide(projector, params, glove_seed)
        self.robot = RobotSide(projector, params, robot_seed)
        self.retargeter = DexPilotRetargeter(projector.robot)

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
        timeline = Timeline.sample(rng, spec.fps)
        grip = grip_target(obj, rng)
        betas = np.asarray(spec.betas)
        wrist = ORIENTATIONS[spec.orientation] @ rotation(rng.normal(size=3) / np.sqrt(3), rng.normal(0, 0.15))
        motion = object_motion(rng, timeline, wrist.T @ np.array([0.0, 0.0, -1.0]), obj)
        jitter, roll = rng.normal(0, 0.003, 3), rng.uniform(0, 2 * np.pi)

        # human: where the object sits, how far each finger closes, then every frame at once
        kind = SYNERGIES[spec.grasp].anchor
        kp_anchor = self.human.anchor_keypoints(spec.grasp, betas)
        rot = object_rotation(long_axis(kp_anchor, kind, rng), roll)
        human_base = self.human.place(obj, spec.grasp, betas, anchor(kp_anchor, kind) + jitter, rot)
        self._lap("human placement")
        closure = self.human.close(obj, spec.grasp, betas, human_base, grip)
        self._lap("human finger closure")
        human_poses = np.stack([motion(human_base, t) for t in range(timeline.n_frames)])
        glove_raw, keypoints = self.human.read(betas, self.human.thetas(spec.grasp, closure, timeline.closure),
                                               [Contact(obj, human_poses, obj.stiffness)], rng)
        mocap = keypoints + rng.normal(0, MOCAP_BIAS, (1, 21, 3)) + rng.normal(0, MOCAP_NOISE, keypoints.shape)
        mocap -= mocap[:, :1]  # the mocap glove reports keypoints relative to the wrist
        self._lap("human frames (pose, contact, glove)")

        # robot: retarget every frame, place its copy of the object, force-limited closure of the holding fingers
        self.retargeter.reset()
        q_target = np.stack([self.retargeter.retarget(k) for k in mocap])
        self._lap("DexPilot retargeting")
        holding = np.flatnonzero(timeline.phase == PHASES.index("hold"))
        q_hold = q_target[holding[len(holding) // 2]]
        robot_base = self.robot.place(obj, spec.grasp, q_hold, jitter, rot)
        self._lap("robot placement")
        q_force = self.robot.close(obj, spec.grasp, q_hold, robot_base, grip)
        self._lap("robot force-limited closure")
        q_command = self.robot.commands(spec.grasp, q_target, q_force, timeline.closure)
        q_measured = np.concatenate([q_command[:1], q_command[:-1]])  # fingers follow one frame behind
        robot_poses = np.stack([motion(robot_base, t) for t in range(timeline.n_frames)])
        taxel_raw = self.robot.read(q_measured, [Contact(obj, robot_poses, obj.stiffness)], rng)
        self._lap("robot frames (FK, contact, taxels)")
        frames = self._frames(obj, glove_raw, mocap, wrist, timeline, taxel_raw, q_measured, q_command)
        self._lap("UV projection + packing")
        meta = {**asdict(spec), "betas": list(spec.betas), "category": obj.category, "grip_target_n": round(grip, 3),
                "n_frames": timeline.n_frames}
        return {"frames": frames, "task": f"{spec.grasp} grasp of {obj.name}", "meta": meta}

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


def long_axis(kp, kind, rng) -> np.ndarray:
    """Direction of the object's symmetry axis: across the palm for palm/hook grasps, otherwise across the
    line along which the fingers squeeze it."""
    if kind in ("palm", "hook"):
        return np.array([1.0, 0.0, 0.0])
    squeeze = kp[4] - (kp[8] if kind != "tripod" else (kp[8] + kp[12]) / 2)
    other = np.cross(squeeze, rng.normal(size=3))
    return other / np.linalg.norm(other)


def object_motion(rng, timeline, gravity, obj):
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
