"""The two sides of the simulator, each usable alone: a person wearing the glove, the Inspire hand.

Each side places an object for a grasp type (from its own keypoints: see :mod:`placement`), closes the
holding fingers until they touch and carry the grip force (:mod:`closure`), and turns a sequence of hand
poses and object poses into raw readings. The paired generator runs both sides on one demonstration; the
task environments run the side of their domain. Extra contacts (e.g. a person pushing on the robot hand)
add their pressure to the object's.
"""

from dataclasses import dataclass

import numpy as np
import torch

from lerobot_unitachand.hand.base import FINGERS
from lerobot_unitachand.sim.closure import close_fingers, finger_loads
from lerobot_unitachand.sim.contact import load, signed_distance
from lerobot_unitachand.sim.grasps import SYNERGIES, HumanGrasp
from lerobot_unitachand.sim.hands import ROBOT_SKIN_SAMPLES, HumanHand, RobotHand
from lerobot_unitachand.sim.params import GRAVITY, SimParams
from lerobot_unitachand.sim.placement import PALM_PRESS, anchor, pose, settle_on_palm
from lerobot_unitachand.tactile.canonical import TactileProjector

INSPIRE_DOF_OF_FINGER = {"thumb": 4, "index": 3, "middle": 2, "ring": 1, "pinky": 0}
SAFETY_FACTOR, MIN_GRIP, MAX_GRIP = 2.5, 3.0, 25.0  # N: people hold even light objects with a few newtons
CLOSURE_AT_ANCHOR = 0.85  # the synergies' fingertips meet at this closure


@dataclass(frozen=True)
class Contact:
    """Something pressing on a hand: a shape (anything with ``.sdf``), its poses (T,4,4) in the hand frame, its stiffness."""

    shape: object
    poses: np.ndarray
    stiffness: float


def grip_target(obj, rng) -> float:
    """Normal load (N) a person applies to hold ``obj``: enough friction for its weight, with a margin."""
    return float(np.clip(SAFETY_FACTOR * obj.mass * GRAVITY / max(obj.friction, 0.1), MIN_GRIP, MAX_GRIP) * rng.uniform(0.8, 1.3))


def _remap(finger_of_point: np.ndarray, finger_ids: list[int]) -> np.ndarray:
    """Per point: its position among ``finger_ids`` (the fingers being solved), -1 for any other point."""
    table = np.full(len(FINGERS) + 1, -1)
    table[finger_ids] = np.arange(len(finger_ids))
    return table[finger_of_point]


def place(obj, kind: str, centre: np.ndarray, rot: np.ndarray, open_points: np.ndarray, palm_mask: np.ndarray) -> np.ndarray:
    """The object's grasp pose: resting on the palm for palm grasps, at the anchor otherwise; either way
    lifted palm-wards out of the open hand if it would sink into it (it could not be there)."""
    if kind == "palm":
        return settle_on_palm(obj, open_points[palm_mask], centre, rot)
    depth = -signed_distance(obj, pose(rot, centre)[None], open_points[None])[0].min()
    return settle_on_palm(obj, open_points, centre, rot) if depth > PALM_PRESS else pose(rot, centre)


def _total_pressure(hand, skin, contacts: list[Contact]) -> np.ndarray:
    """Per-sensor pressure (T, n_sensors) from every contact (pressures of separate contacts add)."""
    return sum(hand.pressure(skin, c.shape, c.poses, c.stiffness)[1] for c in contacts)


class HumanSide:
    """The person: canonical hand of shape β following a grasp synergy, read through the glove."""

    def __init__(self, projector: TactileProjector, params: SimParams = SimParams(), glove_seed: int = 0):
        self.projector = projector
        self.hand = HumanHand(projector, params, glove_seed)
        self.grasps = HumanGrasp(projector.hand)
        model = projector.hand
        region_finger = [FINGERS.index(n.split("_")[0]) if n.split("_")[0] in FINGERS else -1 for n in model.region_names]
        self.finger = np.array(region_finger)[model.vertex_region]
        self.palm = model.vertex_region == model.region_id("palm")

    def keypoints(self, betas, thetas) -> np.ndarray:
        """(T,21,3) keypoints for poses (T,48)."""
        with torch.no_grad():
            out = self.projector.hand.forward(torch.tensor(np.asarray(betas), dtype=torch.float32)[None],
                                              torch.tensor(np.atleast_2d(thetas), dtype=torch.float32))
        return out.keypoints.numpy().astype(np.float64)

    def anchor_keypoints(self, grasp: str, betas) -> np.ndarray:
        """Keypoints (21,3) of the synergy where its fingertips meet: where objects are placed."""
        n = len(SYNERGIES[grasp].active)
        return self.keypoints(betas, self.grasps.pose(self.grasps.closure(grasp, np.full(n, CLOSURE_AT_ANCHOR)), grasp))[0]

    def place(self, obj, grasp: str, betas, centre: np.ndarray, rot: np.ndarray) -> np.ndarray:
        n = len(SYNERGIES[grasp].active)
        open_vertices = self.hand.vertices(betas, self.grasps.pose(self.grasps.closure(grasp, np.zeros(n)), grasp))[0]
        return place(obj, SYNERGIES[grasp].anchor, centre, rot, open_vertices, self.palm)

    def close(self, obj, grasp: str, betas, obj_pose: np.ndarray, grip: float) -> np.ndarray:
        """Closure of the active fingers (len(active),) that touches the object and carries ``grip`` newtons."""
        active = SYNERGIES[grasp].active
        finger = _remap(self.finger, [FINGERS.index(f) for f in active])
        stiffness = self.hand.stiffness(obj.stiffness)
        rest_areas = self.hand.skin_of.areas_of(self.hand.vertices(betas, np.zeros(48)))  # areas barely change with pose

        def evaluate(levels):
            vertices = self.hand.vertices(betas, self.grasps.pose(self.grasps.closure(grasp, levels), grasp))
            pressure = stiffness * np.maximum(-signed_distance(obj, np.repeat(obj_pose[None], len(levels), 0), vertices)[0], 0.0)
            areas = np.repeat(rest_areas, len(levels), 0)
            return finger_loads(pressure, areas, finger, len(active)), float(load(pressure[:1], areas[:1], self.palm)[0])

        return close_fingers(evaluate, len(active), grip)[0]

    def thetas(self, grasp: str, closure_final: np.ndarray, profile: np.ndarray) -> np.ndarray:
        """Poses (T,48) along a closure profile (T,) in [0, 1] towards the solved closure."""
        return self.grasps.pose(self.grasps.closure(grasp, closure_final[None] * np.asarray(profile)[:, None]), grasp)

    def read(self, betas, thetas: np.ndarray, contacts: list[Contact], rng) -> tuple[np.ndarray, np.ndarray]:
        """(raw glove counts (T,137), true keypoints (T,21,3)) for poses (T,48) under the given contacts."""
        with torch.no_grad():
            out = self.projector.hand.forward(torch.tensor(np.asarray(betas), dtype=torch.float32)[None],
                                              torch.tensor(np.atleast_2d(thetas), dtype=torch.float32))
        skin = self.hand.skin_of(out.vertices.numpy())
        return self.hand.device.read(_total_pressure(self.hand, skin, contacts), rng), out.keypoints.numpy().astype(np.float64)


class RobotSide:
    """The Inspire hand: joint commands with force-limited closure of the holding fingers, read by its taxels."""

    def __init__(self, projector: TactileProjector, params: SimParams = SimParams(), device_seed: int = 0):
        self.projector = projector
        self.hand = RobotHand(projector, params, device_seed)
        link_finger = {link: next((k for k, f in enumerate(FINGERS) if link.startswith(f)), -1) for link in set(self.hand.surface_link)}
        self.finger = np.array([link_finger[link] for link in self.hand.surface_link])
        self.palm = self.hand.surface_link == "hand_base"
        self.q_limits = projector.robot.q_limits

    def active_dofs(self, grasp: str) -> np.ndarray:
        """(6,) 1.0 for the DoFs of the fingers that hold the object in this grasp type."""
        mask = np.zeros(6)
        mask[[INSPIRE_DOF_OF_FINGER[f] for f in SYNERGIES[grasp].active]] = 1.0
        return mask

    def open_command(self, grasp: str, q_hold: np.ndarray) -> np.ndarray:
        return np.where(self.active_dofs(grasp).astype(bool), self.q_limits[:, 0], q_hold)

    def place(self, obj, grasp: str, q_hold: np.ndarray, offset: np.ndarray, rot: np.ndarray) -> np.ndarray:
        """Place the robot's copy at the synergy anchor of its own keypoints; fingertips meet half-way along
        their closing paths, so precision grasps anchor between the open and the holding command."""
        q_open = self.open_command(grasp, q_hold)
        kind = SYNERGIES[grasp].anchor
        q_anchor = q_hold if kind in ("palm", "hook") else (q_open + q_hold) / 2
        centre = anchor(self.projector.robot.keypoints(q_anchor), kind) + offset
        return place(obj, kind, centre, rot, self.hand.skin(q_open).points[0], self.palm)

    def close(self, obj, grasp: str, q_hold: np.ndarray, obj_pose: np.ndarray, grip: float) -> np.ndarray:
        """Joint command (6,) whose holding fingers close from open until their load carries ``grip``."""
        lo, hi = self.q_limits.T
        active = SYNERGIES[grasp].active
        dofs = [INSPIRE_DOF_OF_FINGER[f] for f in active]
        finger = _remap(self.finger, [FINGERS.index(f) for f in active])
        stiffness = self.hand.stiffness(obj.stiffness)

        def command(levels):
            q = np.repeat(q_hold[None], len(levels), 0)
            q[:, dofs] = lo[dofs] + levels * (hi[dofs] - lo[dofs])
            return q

        def evaluate(levels):
            points = self.hand.model.sample_surface(ROBOT_SKIN_SAMPLES, command(levels))
            pressure = stiffness * np.maximum(-signed_distance(obj, np.repeat(obj_pose[None], len(levels), 0), points)[0], 0.0)
            areas = np.full(pressure.shape, self.hand.skin_of.area)
            return finger_loads(pressure, areas, finger, len(dofs)), float(load(pressure[:1], areas[:1], self.palm)[0])

        return command(close_fingers(evaluate, len(dofs), grip)[0][None])[0]

    def commands(self, grasp: str, q_target: np.ndarray, q_force: np.ndarray, profile: np.ndarray) -> np.ndarray:
        """Joint commands (T,6): the holding fingers blend from the target pose to their force-limited closure."""
        w = np.asarray(profile)[:, None] * self.active_dofs(grasp)[None]
        return np.clip((1 - w) * np.atleast_2d(q_target) + w * q_force, *self.q_limits.T)

    def read(self, q6: np.ndarray, contacts: list[Contact], rng) -> np.ndarray:
        """Raw taxel counts (T,1062) with the hand at joints (T,6) under the given contacts."""
        return self.hand.device.read(_total_pressure(self.hand, self.hand.skin(q6), contacts), rng)
