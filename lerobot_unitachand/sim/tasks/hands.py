"""The hand of a task environment in either domain: the person wearing the glove, or the Inspire.

A task moves a hand through poses (flat, open, closing on a grasp) under contacts; this module turns them into the
observation entries of its domain through :mod:`lerobot_unitachand.sim.sides`:

- human: ``glove.raw`` (137 counts) and ``glove.pose`` (60: mocap keypoints minus the wrist, with the
  mocap glove's per-episode bias and per-frame noise); a new subject (hand shape β) every episode;
- robot: ``inspire.raw`` (1062 counts) and ``inspire.joints`` (6, rad).

A pose is the hand's own configuration: θ (48,) for the person, q (6,) for the Inspire. Both hands grasp
with the same synergies; as in the paired data (teleoperation), the Inspire's pre-grasp pose is the DexPilot
retargeting of the canonical hand's (shape β*) and its holding fingers close force-limited.
"""

from abc import ABC, abstractmethod
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from lerobot_unitachand.sim.contact import load, signed_distance
from lerobot_unitachand.sim.episode import MOCAP_BIAS, MOCAP_NOISE
from lerobot_unitachand.sim.grasps import SYNERGIES
from lerobot_unitachand.sim.hands import ROBOT_SKIN_SAMPLES
from lerobot_unitachand.sim.paired import SUBJECT_BETA_SD
from lerobot_unitachand.sim.placement import anchor
from lerobot_unitachand.sim.sides import Contact, HumanSide, RobotSide
from lerobot_unitachand.sim.tasks.spec import DOMAINS, check_domain
from lerobot_unitachand.tactile.canonical import TactileProjector


@dataclass(frozen=True)
class Frame:
    """One reading: the observation entries, the extra dataset entries (the human's mocap keypoints) and
    the true keypoints (21, 3; hand frame) the renderer draws."""

    obs: dict
    record: dict
    keypoints: np.ndarray


@dataclass(frozen=True)
class Hold:
    """A solved grasp: the object's pose in the hand frame (None: nothing in the hand) and the hand's open
    and holding parameters in its own terms (person: the active fingers' closure levels; Inspire: joint
    commands, the holding one force-limited)."""

    grasp: str
    obj_pose: np.ndarray | None
    open: np.ndarray
    closed: np.ndarray


class TaskHand(ABC):
    """One domain's hand (one simulated glove or Inspire instance). ``new_episode(rng)`` draws what changes
    between episodes (the subject)."""

    domain: str
    side: HumanSide | RobotSide

    def __init__(self, projector: TactileProjector):
        self.projector = projector

    @property
    def code(self) -> int:
        """``observation.domain``: 0 human, 1 robot."""
        return DOMAINS.index(self.domain)

    def new_episode(self, rng: np.random.Generator) -> None:
        """Draw per-episode properties (default: none)."""

    @abstractmethod
    def flat(self) -> np.ndarray:
        """The open, flat hand."""

    @abstractmethod
    def open(self, grasp: str) -> np.ndarray:
        """The pre-grasp pose of a grasp type: its holding fingers open."""

    @abstractmethod
    def hold(self, obj, grasp: str, offset: np.ndarray, rot: np.ndarray, grip: float) -> Hold:
        """Grasp ``obj`` (None: close on nothing) at the synergy's anchor + ``offset`` (hand frame, m),
        oriented ``rot``, squeezing ``grip`` newtons."""

    @abstractmethod
    def at(self, hold: Hold, level: float) -> np.ndarray:
        """The pose with the grasp closed to ``level`` (0 open .. 1 holding)."""

    @abstractmethod
    def keypoints(self, pose: np.ndarray) -> np.ndarray:
        """True keypoints (21, 3), hand frame."""

    @abstractmethod
    def surface(self, pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Skin points (P, 3) and the area (P,) each stands for."""

    @abstractmethod
    def observe(self, pose: np.ndarray, contacts: list[Contact], rng) -> Frame:
        """One frame at ``pose`` under ``contacts``."""

    def load(self, pose: np.ndarray, shape, shape_poses: np.ndarray, stiffness: float) -> np.ndarray:
        """Normal load (K,) in N of ``shape`` at each of ``shape_poses`` (K,4,4, hand frame) on the skin at ``pose``."""
        points, areas = self.surface(pose)
        k = len(shape_poses)
        depth = -signed_distance(shape, shape_poses, np.repeat(points[None], k, 0))[0]
        return load(self.side.hand.stiffness(stiffness) * np.maximum(depth, 0.0), np.repeat(areas[None], k, 0))


class HumanTaskHand(TaskHand):
    domain = "human"

    def __init__(self, projector: TactileProjector):
        super().__init__(projector)
        self.side = HumanSide(projector)
        self.betas = projector.betas
        self.mocap_bias = np.zeros((1, 21, 3))
        self._posed: tuple[bytes, np.ndarray] | None = None  # the last pose's keypoints: most frames repeat one

    def new_episode(self, rng) -> None:
        self.betas = np.clip(rng.normal(0.0, SUBJECT_BETA_SD, 10), -2.0, 2.0)
        self.mocap_bias = rng.normal(0.0, MOCAP_BIAS, (1, 21, 3))
        self._posed = None

    def flat(self) -> np.ndarray:
        return np.zeros(48)

    def open(self, grasp: str) -> np.ndarray:
        return self.side.thetas(grasp, np.zeros(len(SYNERGIES[grasp].active)), np.zeros(1))[0]

    def hold(self, obj, grasp, offset, rot, grip) -> Hold:
        n_active = len(SYNERGIES[grasp].active)
        if obj is None:  # nothing stops the fingers: they close fully
            return Hold(grasp, None, np.zeros(n_active), np.ones(n_active))
        centre = anchor(self.side.anchor_keypoints(grasp, self.betas), SYNERGIES[grasp].anchor) + offset
        obj_pose = self.side.place(obj, grasp, self.betas, centre, rot)
        return Hold(grasp, obj_pose, np.zeros(n_active), self.side.close(obj, grasp, self.betas, obj_pose, grip))

    def at(self, hold: Hold, level: float) -> np.ndarray:
        return self.side.thetas(hold.grasp, hold.closed, np.array([level]))[0]

    def keypoints(self, pose) -> np.ndarray:
        key = np.asarray(pose, dtype=np.float64).tobytes()
        if self._posed is None or self._posed[0] != key:
            self._posed = key, self.side.keypoints(self.betas, pose)[0]
        return self._posed[1]

    def surface(self, pose):
        vertices = self.side.hand.vertices(self.betas, pose)
        return vertices[0], self.side.hand.skin_of.areas_of(vertices)[0]

    def observe(self, pose, contacts, rng):
        if contacts:
            raw, kp = self.side.read(self.betas, pose[None], contacts, rng)
        else:
            raw = self.side.hand.device.read(np.zeros((1, self.projector.glove_layout.n_sensors)), rng)
            kp = self.keypoints(pose)[None]
        mocap = kp + self.mocap_bias + rng.normal(0.0, MOCAP_NOISE, kp.shape)
        mocap = (mocap - mocap[:, :1])[0]  # the mocap glove reports keypoints relative to the wrist
        obs = {"glove.raw": raw[0].astype(np.float32), "glove.pose": mocap[1:].reshape(60).astype(np.float32)}
        return Frame(obs, {"observation.glove.keypoints": mocap.reshape(63).astype(np.float32)}, kp[0])


@lru_cache(maxsize=1)
def _retargeter(projector: TactileProjector):
    from lerobot_unitachand.kinematics.dexpilot import DexPilotRetargeter

    return DexPilotRetargeter(projector.robot)


class RobotTaskHand(TaskHand):
    domain = "robot"

    def __init__(self, projector: TactileProjector):
        super().__init__(projector)
        self.side = RobotSide(projector)
        self._human = HumanSide(projector)
        self._pregrasp: dict[str, np.ndarray] = {}

    def pregrasp(self, grasp: str) -> np.ndarray:
        """The DexPilot retargeting of the canonical hand at the synergy's anchor closure (cached; from a
        fresh warm start, so the same in every process)."""
        if grasp not in self._pregrasp:
            retargeter = _retargeter(self.projector)
            retargeter.reset()
            self._pregrasp[grasp] = retargeter.retarget(self._human.anchor_keypoints(grasp, self.projector.betas))
        return self._pregrasp[grasp]

    def flat(self) -> np.ndarray:
        return np.zeros(6)

    def open(self, grasp: str) -> np.ndarray:
        return self.side.open_command(grasp, self.pregrasp(grasp))

    def hold(self, obj, grasp, offset, rot, grip) -> Hold:
        q_pre, q_open = self.pregrasp(grasp), self.open(grasp)
        if obj is None:
            q_closed = np.where(self.side.active_dofs(grasp).astype(bool), self.side.q_limits[:, 1], q_pre)
            return Hold(grasp, None, q_open, q_closed)
        obj_pose = self.side.place(obj, grasp, q_pre, offset, rot)
        return Hold(grasp, obj_pose, q_open, self.side.close(obj, grasp, q_pre, obj_pose, grip))

    def at(self, hold: Hold, level: float) -> np.ndarray:
        return self.side.commands(hold.grasp, hold.open, hold.closed, np.array([level]))[0]

    def keypoints(self, pose) -> np.ndarray:
        return self.projector.robot.keypoints(pose)

    def surface(self, pose):
        points = self.side.hand.model.sample_surface(ROBOT_SKIN_SAMPLES, pose)
        return points, np.full(len(points), self.side.hand.skin_of.area)

    def observe(self, pose, contacts, rng):
        if contacts:
            raw = self.side.read(pose[None], contacts, rng)[0]
        else:
            raw = np.zeros(self.projector.inspire_layout.n_taxels)
        obs = {"inspire.raw": raw.astype(np.float32), "inspire.joints": np.asarray(pose, dtype=np.float32)}
        return Frame(obs, {}, self.keypoints(pose))


def make_hand(domain: str, projector: TactileProjector) -> TaskHand:
    return (HumanTaskHand if check_domain(domain) == "human" else RobotTaskHand)(projector)
