"""What each task exchanges with a policy: observation keys, state and action names, spaces, LeRobot features.

Kept free of simulator imports: the LeRobot ``EnvConfig`` types read it when the plugin loads, the
environments build their spaces from it. Observation keys are chosen so that LeRobot's
``preprocess_observation`` maps them onto our dataset keys (``agent_pos`` -> ``observation.state``,
``pixels`` {camera: image} -> ``observation.images.<camera>``, any other key k -> ``observation.k``):

============  ======================================  ==============================================
domain        key (shape, dtype)                      dataset key
============  ======================================  ==============================================
human         ``glove.raw`` (137,) float32 counts      ``observation.glove.raw``
human         ``glove.pose`` (60,) float32 m           ``observation.glove.pose``
robot         ``inspire.raw`` (1062,) float32 counts   ``observation.inspire.raw``
robot         ``inspire.joints`` (6,) float32 rad      ``observation.inspire.joints``
both          ``domain`` (1,) int64: 0 human, 1 robot  ``observation.domain``
both          ``agent_pos`` (state,) float32           ``observation.state``
one-shot      ``pixels`` {front: (H, W, 3) uint8}       ``observation.images.front``
============  ======================================  ==============================================
"""

from dataclasses import dataclass

import numpy as np
from gymnasium import spaces

from lerobot_unitachand.drivers.glove_stream import N_PRESSURES
from lerobot_unitachand.drivers.inspire_protocol import N_DOF, N_TAXELS
from lerobot_unitachand.sim.tasks import settings as S

PACKAGE = "lerobot_policy_unitachand"  # the gym namespace: the plugin LeRobot imports (no dots allowed)
DOMAINS = ("human", "robot")
TACTILE = {"human": {"glove.raw": (N_PRESSURES, 0.0, 4095.0), "glove.pose": (60, -np.inf, np.inf)},  # (size, low, high)
           "robot": {"inspire.raw": (N_TAXELS, 0.0, 4095.0), "inspire.joints": (N_DOF, -np.pi, np.pi)}}
EEF = ("eef.x.pos", "eef.y.pos", "eef.z.pos")
ARM = tuple(f"arm.j{i}.pos" for i in range(1, 7))


@dataclass(frozen=True)
class TaskSpec:
    name: str  # the gym id's task part (``<name>-v0``)
    env_type: str  # the LeRobot ``--env.type``
    module: str  # the module in this package defining the environment class ``<name>Env``
    episode_steps: int
    state_names: tuple[str, ...]
    action_names: tuple[str, ...]
    action_low: tuple[float, ...]
    action_high: tuple[float, ...]
    description: str
    camera: str | None = None
    # demonstrations of frame-by-frame tasks (chunk 1) share a LeRobot episode per value of this label
    session_key: str | None = None

    @property
    def gym_id(self) -> str:
        return f"{PACKAGE}/{self.name}-v0"

    @property
    def entry_point(self) -> str:
        return f"lerobot_unitachand.sim.tasks.{self.module}:{self.name}Env"


CLASSES_SET = "classification"


def _class_names() -> tuple[str, ...]:
    """The classification set's classes in library order (from the shipped library's YAML, without parsing
    its shapes)."""
    import yaml

    from lerobot_unitachand.paths import cfg_file
    from lerobot_unitachand.sim.objects import DEFAULT_LIBRARY

    return tuple(yaml.safe_load(cfg_file(DEFAULT_LIBRARY).read_text())["sets"][CLASSES_SET])


CLASSES = _class_names()

TASKS = {
    spec.env_type: spec for spec in (
        TaskSpec("SoftHardPickPlace", "unitachand_softhard", "softhard", S.SOFTHARD.episode_steps, EEF, EEF,
                 *S.SOFTHARD.workspace, "pick up the object and place it in the left basket if it is soft, in "
                 "the right basket if it is hard"),
        TaskSpec("ObjectLocating", "unitachand_locating", "locating", S.LOCATING.episode_steps, EEF[:2], EEF[:2],
                 *S.LOCATING.workspace, "feel where the object touches the hand and move over it to grasp it"),
        TaskSpec("CompliantControl", "unitachand_compliant", "compliant", S.COMPLIANT.episode_steps, EEF[:2],
                 ("eef.dx", "eef.dy"), (-S.COMPLIANT.max_step,) * 2, (S.COMPLIANT.max_step,) * 2,
                 "follow the person dragging the hand", session_key="direction_deg"),
        TaskSpec("ObjectClassification", "unitachand_classification", "classification",
                 S.CLASSIFICATION.episode_steps, EEF, tuple(f"class.{c}" for c in CLASSES), (0.0,) * len(CLASSES),
                 (1.0,) * len(CLASSES), "tell which object the hand holds", session_key="class"),
        TaskSpec("OneShotManipulation", "unitachand_oneshot", "oneshot", S.ONESHOT.episode_steps, ARM, ARM,
                 (-np.pi,) * 6, (np.pi,) * 6, "pick up the bottle; place a full bottle on its own spot and an empty "
                 "one in the basket", camera=S.ONESHOT.camera),
    )
}


def task_spec(env_type: str) -> TaskSpec:
    if env_type not in TASKS:
        raise ValueError(f"task: expected one of {sorted(TASKS)}, got {env_type!r}")
    return TASKS[env_type]


def check_domain(domain) -> str:
    if domain not in DOMAINS:
        raise ValueError(f"domain: expected one of {list(DOMAINS)} (human: canonical hand + glove; robot: Inspire + "
                         f"RealMan arm), got {domain!r}")
    return domain


def check_objects(objects) -> str:
    if objects not in S.SOFTHARD.object_sets:
        raise ValueError(f"objects: expected one of {list(S.SOFTHARD.object_sets)} (the library sets softhard_seen / "
                         f"softhard_unseen), got {objects!r}")
    return objects


def check_image_size(image_size) -> int:
    lo, hi = S.IMAGE_SIZE_RANGE
    if isinstance(image_size, bool) or not isinstance(image_size, (int, np.integer)) or not lo <= image_size <= hi:
        raise ValueError(f"image_size: expected an int number of pixels in [{lo}, {hi}], got {image_size!r}")
    return int(image_size)


def observation_space(spec: TaskSpec, domain: str, image_size: int) -> spaces.Dict:
    entries = {key: spaces.Box(low, high, (n,), np.float32)
               for key, (n, low, high) in TACTILE[check_domain(domain)].items()}
    entries["domain"] = spaces.Box(0, 1, (1,), np.int64)
    entries["agent_pos"] = spaces.Box(-np.inf, np.inf, (len(spec.state_names),), np.float32)
    if spec.camera:
        entries["pixels"] = spaces.Dict({spec.camera: spaces.Box(0, 255, (image_size, image_size, 3), np.uint8)})
    return spaces.Dict(entries)


def action_space(spec: TaskSpec) -> spaces.Box:
    return spaces.Box(np.array(spec.action_low, np.float32), np.array(spec.action_high, np.float32), dtype=np.float32)


def policy_features(spec: TaskSpec, domain: str, image_size: int) -> tuple[dict, dict]:
    """(features, features_map) of a LeRobot ``EnvConfig``: every observation key and the action, and the
    policy key each becomes."""
    from lerobot.configs import FeatureType, PolicyFeature
    from lerobot.utils.constants import ACTION, OBS_IMAGES, OBS_STATE

    features = {ACTION: PolicyFeature(FeatureType.ACTION, (len(spec.action_names),))}
    mapping = {ACTION: ACTION, "agent_pos": OBS_STATE}
    for key, (n, _, _) in TACTILE[check_domain(domain)].items():
        features[key] = PolicyFeature(FeatureType.STATE, (n,))
        mapping[key] = f"observation.{key}"
    features["domain"], mapping["domain"] = PolicyFeature(FeatureType.STATE, (1,)), "observation.domain"
    features["agent_pos"] = PolicyFeature(FeatureType.STATE, (len(spec.state_names),))
    if spec.camera:
        key = f"pixels/{spec.camera}"
        features[key] = PolicyFeature(FeatureType.VISUAL, (image_size, image_size, 3))
        mapping[key] = f"{OBS_IMAGES}.{spec.camera}"
    return features, mapping
