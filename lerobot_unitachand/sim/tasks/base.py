"""The episode machinery every task environment shares (gymnasium ``Env``).

A task subclass draws its episode in ``_begin``, applies an action in ``_advance`` (True once the outcome
is decided), says where the hand is and what touches it (``_hand``), and judges ``_succeeded`` when the
episode ends; this base does the rest: domain and spaces, seeding, the time limit, observations, success
in ``info["is_success"]`` (only on the last step, so LeRobot's any-step success reads the verdict),
rendering, and the dataset frame of each step for the demonstration recorder.

Everything random in an episode comes from the generator ``reset(seed=...)`` seeds, so an episode is a
function of its seed; the simulated devices (glove, Inspire) are one fixed instance per environment.
"""

from abc import abstractmethod
from functools import lru_cache

import gymnasium as gym
import numpy as np

from lerobot_unitachand.sim.objects import load_object_library
from lerobot_unitachand.sim.sides import Contact
from lerobot_unitachand.sim.tasks import settings as S
from lerobot_unitachand.sim.tasks.hands import Frame, make_hand
from lerobot_unitachand.sim.tasks.render import Renderer, Shape, rectangle_points, segment_points
from lerobot_unitachand.sim.tasks.scene import quaternion, transform
from lerobot_unitachand.sim.tasks.spec import (TACTILE, action_space, check_domain, check_image_size,
                                               observation_space, task_spec)
from lerobot_unitachand.tactile.canonical import get_projector
from lerobot_unitachand.utils.threads import single_threaded

RENDER_MODES = ("rgb_array",)


@lru_cache(maxsize=1)
def object_library():
    return load_object_library()


def approach(current: np.ndarray, target: np.ndarray, max_step: float) -> np.ndarray:
    """One frame's move from ``current`` towards ``target``, at most ``max_step`` long (Euclidean)."""
    delta = np.asarray(target, dtype=np.float64) - current
    distance = np.linalg.norm(delta)
    return current + (delta if distance <= max_step else delta * max_step / distance)


def smoothstep(x: float) -> float:
    x = min(max(x, 0.0), 1.0)
    return x * x * (3 - 2 * x)


class TaskEnv(gym.Env):
    """Base of the five task environments; ``env_type`` names the subclass's :class:`spec.TaskSpec`."""

    metadata = {"render_modes": list(RENDER_MODES), "render_fps": S.FPS}
    env_type: str

    def __init__(self, domain: str = "robot", render_mode: str | None = "rgb_array", image_size: int = S.IMAGE_SIZE):
        self.task_spec = task_spec(self.env_type)
        self.domain = check_domain(domain)
        if render_mode not in (None, *RENDER_MODES):
            raise ValueError(f"render_mode: expected one of {[None, *RENDER_MODES]}, got {render_mode!r}")
        self.render_mode = render_mode
        self.image_size = check_image_size(image_size)
        self.projector = get_projector()
        self.library = object_library()
        self.hand = make_hand(self.domain, self.projector)
        self.observation_space = observation_space(self.task_spec, self.domain, self.image_size)
        self.action_space = action_space(self.task_spec)
        self.task = self.task_description = self.task_spec.description
        self.renderer = Renderer(self.image_size)
        self._steps, self._ended = 0, True
        self._frame: Frame | None = None  # the last reading, and the hand's world pose then
        self._world = np.eye(4)

    # -- the subclass's part ------------------------------------------------------------------------------
    @abstractmethod
    def _begin(self, rng: np.random.Generator) -> None:
        """Draw a new episode."""

    @abstractmethod
    def _advance(self, action: np.ndarray) -> bool:
        """Apply one (checked) action; True once the outcome is decided."""

    @abstractmethod
    def _succeeded(self) -> bool:
        """The verdict, asked once the episode has ended."""

    @abstractmethod
    def _hand(self) -> tuple[np.ndarray, np.ndarray, list[Contact]]:
        """The hand now: its world pose (4×4), its own pose (θ or q) and what presses on it."""

    @abstractmethod
    def _state(self) -> np.ndarray:
        """The task's proprioception (``agent_pos``)."""

    @abstractmethod
    def expert_action(self) -> np.ndarray:
        """The scripted expert's next action: it may read the ground truth (it is the teacher)."""

    @abstractmethod
    def labels(self) -> dict:
        """The episode's ground truth for a dataset: ``object`` (name or None), ``object_id``, ``category_id``
        (-1: none) and any task-specific entries (JSON values)."""

    def _shapes(self) -> list[Shape]:
        """What to draw besides the table and the hand (default: nothing)."""
        return []

    # -- gymnasium ----------------------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        with single_threaded():
            self.hand.new_episode(self.np_random)
            self._begin(self.np_random)
            self._steps, self._ended = 0, False
            return self._observe(), {"is_success": False}

    def step(self, action):
        if self._ended:
            raise RuntimeError(f"{self.task_spec.name}: step() after the episode ended; call reset() first")
        action = self._check_action(action)
        with single_threaded():
            decided = self._advance(action)
            self._steps += 1
            self._ended = decided or self._steps >= self.task_spec.episode_steps
            observation = self._observe()
        success = self._ended and self._succeeded()
        return observation, float(success), self._ended, False, {"is_success": bool(success)}

    def render(self) -> np.ndarray:
        return self.renderer.render(self._table() + self._shapes() + self._hand_shapes())

    # -- shared helpers -----------------------------------------------------------------------------------
    def _check_action(self, action) -> np.ndarray:
        a = np.asarray(action, dtype=np.float64)
        shape = self.action_space.shape
        if a.shape != shape or not np.isfinite(a).all():
            raise ValueError(f"action: expected {shape[0]} finite values ({', '.join(self.task_spec.action_names)}), "
                             f"got {np.asarray(action).tolist()!r}")
        return np.clip(a, self.action_space.low, self.action_space.high)

    def _observe(self) -> dict:
        world, pose, contacts = self._hand()
        self._frame = self.hand.observe(pose, contacts, self.np_random)
        self._world = world
        obs = {**self._frame.obs, "domain": np.array([self.hand.code], dtype=np.int64),
               "agent_pos": np.asarray(self._state(), dtype=np.float32)}
        if self.task_spec.camera:
            obs["pixels"] = {self.task_spec.camera: self.render()}
        return obs

    def dataset_frame(self, observation: dict, action: np.ndarray) -> dict:
        """The dataset entries (our schema's keys) of ``observation`` followed by ``action``: call it before
        stepping with that action."""
        frame = {f"observation.{k}": observation[k] for k in TACTILE[self.domain]}
        frame.update(self._frame.record)
        if self.domain == "human":  # the mocap glove's wrist pose: the EEF's
            wrist = np.concatenate([self._world[:3, 3], quaternion(self._world[:3, :3])])
            frame["observation.glove.wrist_pose"] = wrist.astype(np.float32)
        labels = self.labels()
        frame["observation.object_id"] = np.array([labels["object_id"]], dtype=np.int64)
        frame["observation.category_id"] = np.array([labels["category_id"]], dtype=np.int64)
        frame["observation.state"] = observation["agent_pos"]
        frame["action"] = np.asarray(action, dtype=np.float32)
        if self.task_spec.camera:
            frame[f"observation.images.{self.task_spec.camera}"] = observation["pixels"][self.task_spec.camera]
        return frame

    def _object_labels(self, obj) -> dict:
        """``labels()`` entries of one object (None: nothing)."""
        if obj is None:
            return {"object": None, "object_id": -1, "category_id": -1}
        return {"object": obj.name, "category": obj.category, "object_id": self.library.object_id(obj.name),
                "category_id": self.library.categories.index(obj.category)}

    def _table(self) -> list[Shape]:
        (x0, y0), (x1, y1) = S.SCENE.table
        table = rectangle_points(((x0 + x1) / 2, (y0 + y1) / 2), ((x1 - x0) / 2, (y1 - y0) / 2))
        return [Shape(table, S.SCENE.table_color, on_table=True)]

    def _hand_shapes(self) -> list[Shape]:
        """The hand as a blob (its keypoints' hull, 2 cm thick) and the forearm behind the wrist: skin for
        the person, grey for the robot."""
        if self._frame is None:
            return []
        color = S.SCENE.skin_color if self.domain == "human" else S.SCENE.robot_color
        world = self._world
        kp = self._frame.keypoints
        blob = transform(world, np.concatenate([kp, kp + [0.0, 0.0, 0.02]]))
        wrist, back = world[:3, 3], world[:3, 3] - S.SCENE.forearm_length * world[:3, 1]
        return [Shape(blob, color), Shape(segment_points(wrist, back, S.SCENE.forearm_width), color)]
