"""Pick at a fixed spot, carry, place: the machinery SoftHardPickPlace and OneShotManipulation share.

The object stands upright at the pick spot; the hand is held in the side-grasp orientation. When the EEF
comes within the grasp tolerance of the object's grasp pose (hand about upright), the power grasp closes by
a reflex and the object is held where the hand really met it (``PickPlace`` in :mod:`settings`). Carried
up and lowered again, the hand lets go; the episode is then decided by where the object's centre is. What
the hand feels comes from the object's geometry, stiffness and weight (the grip) only.

Subclasses say what can be picked, where it belongs and how the arm moves (EEF position or joints).
"""

from abc import abstractmethod

import numpy as np

from lerobot_unitachand.sim.placement import object_rotation
from lerobot_unitachand.sim.sides import Contact, grip_target
from lerobot_unitachand.sim.tasks import settings as S
from lerobot_unitachand.sim.tasks.base import TaskEnv, approach, smoothstep
from lerobot_unitachand.sim.tasks.render import Shape, disc_points, rectangle_points
from lerobot_unitachand.sim.tasks.scene import canonical_hold, hull, lowest_point, standing, transform

P = S.PICK_PLACE
ALIGNED = P.expert_aligned


class PickPlaceEnv(TaskEnv):
    rotation = S.SIDE_GRASP  # world <- hand, the nominal hand orientation

    # -- the subclass's part ------------------------------------------------------------------------------
    @abstractmethod
    def _candidates(self) -> list:
        """The objects an episode draws from (uniformly)."""

    @abstractmethod
    def _destination(self, obj):
        """The area ``obj`` belongs in (ground truth)."""

    @abstractmethod
    def _areas(self) -> list:
        """Every area on the table, for drawing."""

    @abstractmethod
    def _start(self, eef: np.ndarray) -> None:
        """Put the arm with the EEF at ``eef`` (nominal orientation)."""

    @abstractmethod
    def _move(self, action: np.ndarray) -> None:
        """One frame of the arm's motion towards ``action``."""

    @abstractmethod
    def _eef(self) -> np.ndarray:
        """The hand's world pose now (4×4)."""

    @abstractmethod
    def _command(self, eef: np.ndarray) -> np.ndarray:
        """The action that brings the EEF to position ``eef`` (the expert's translation)."""

    # -- episode ------------------------------------------------------------------------------------------
    def _begin(self, rng) -> None:
        candidates = self._candidates()
        self.obj = candidates[int(rng.integers(len(candidates)))]
        upright = object_rotation(np.array([1.0, 0.0, 0.0]), rng.uniform(0.0, 2 * np.pi))  # its axis along the thumb
        self.obj_world = standing(self.obj, self.rotation @ upright, P.pick_xy)
        self.held_at = canonical_hold(self.projector, self.obj, P.grasp)
        self.grasp_eef = self.obj_world[:3, 3] - self.rotation @ self.held_at
        self.grip = grip_target(self.obj, rng)
        self.jitter = rng.normal(0.0, P.object_jitter, 3)
        self.hold, self.closing, self.lifted, self.placed = None, 0, False, None
        self._start(self.grasp_eef + [0.0, 0.0, P.start_height] + rng.uniform(-P.start_jitter, P.start_jitter, 3))

    def _advance(self, action) -> bool:
        self._move(action)
        if self.hold is None:
            world = self._eef()
            if self._at_grasp(world):
                self._grasp(world)
            return False
        self.closing += 1
        held = self._object_world()
        low = lowest_point(self.obj, held)
        self.lifted = self.lifted or low >= P.lift_clearance
        if self.lifted and low <= P.release_clearance:
            self.placed = held
            return True
        return False

    def _grasp(self, world: np.ndarray) -> None:
        """The reflex: hold the object where the hand met it (off the canonical hold by the EEF's error)."""
        rot = world[:3, :3].T @ self.obj_world[:3, :3]
        where = world[:3, :3].T @ (self.obj_world[:3, 3] - world[:3, 3])
        self.hold = self.hand.hold(self.obj, P.grasp, where - self.held_at + self.jitter, rot, self.grip)

    def _at_grasp(self, world) -> bool:
        cos = (np.trace(world[:3, :3].T @ self.rotation) - 1) / 2
        return (np.linalg.norm(world[:3, 3] - self.grasp_eef) <= P.grasp_tolerance
                and cos >= np.cos(np.radians(P.orientation_tolerance_deg)))

    def _object_world(self) -> np.ndarray:
        if self.placed is not None:
            return self.placed
        return self.obj_world if self.hold is None else self._eef() @ self.hold.obj_pose

    def _succeeded(self) -> bool:
        return self.placed is not None and self._destination(self.obj).contains(self.placed[:3, 3])

    def _hand(self):
        if self.hold is None:
            return self._eef(), self.hand.open(P.grasp), []
        contact = Contact(self.obj, self.hold.obj_pose[None], self.obj.stiffness)
        return self._eef(), self.hand.at(self.hold, smoothstep(self.closing / P.close_steps)), [contact]

    def labels(self) -> dict:
        return {**self._object_labels(self.obj), "destination": self._destination(self.obj).name}

    # -- the scripted expert ------------------------------------------------------------------------------
    def expert_action(self) -> np.ndarray:
        eef = self._eef()[:3, 3]
        return self._command(approach(eef, self._expert_waypoint(eef), P.eef_speed / S.FPS))

    def _expert_waypoint(self, eef: np.ndarray) -> np.ndarray:
        """Over the object, down to the grasp, wait for the reflex, up, sideways (y) then forward or back (x)
        to over the destination, down."""
        g = self.grasp_eef
        if self.hold is None:
            if np.linalg.norm(eef[:2] - g[:2]) > ALIGNED:
                return np.array([g[0], g[1], max(eef[2], g[2] + P.grasp_tolerance)])
            return g
        if self.closing < P.close_steps:
            return eef
        goal = np.asarray(self._destination(self.obj).centre) - (self._object_world()[:2, 3] - eef[:2])
        carry = g[2] + P.carry_height
        if eef[2] < carry - ALIGNED and np.linalg.norm(eef[:2] - goal) > ALIGNED:
            return np.array([eef[0], eef[1], carry])
        if abs(eef[1] - goal[1]) > ALIGNED:
            return np.array([eef[0], goal[1], carry])
        if abs(eef[0] - goal[0]) > ALIGNED:
            return np.array([goal[0], goal[1], carry])
        return np.array([*goal, g[2]])  # the release fires on the way down

    # -- drawing ------------------------------------------------------------------------------------------
    def _shapes(self) -> list[Shape]:
        marker = Shape(disc_points(P.pick_xy, P.pick_marker_radius), np.array(S.SCENE.table_color) * 0.8, on_table=True)
        areas = [Shape(rectangle_points(a.centre, a.half_size), a.color, on_table=True) for a in self._areas()]
        return [marker, *areas, Shape(transform(self._object_world(), hull(self.obj)), self.obj.color)]
