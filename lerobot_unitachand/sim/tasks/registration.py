"""The task environments for ``lerobot-eval``: gym ids and LeRobot ``EnvConfig`` types, registered on import.

``lerobot_unitachand.register()`` imports this module; LeRobot imports that from the plugin
``lerobot_policy_unitachand`` in ``register_third_party_plugins()``. Then::

    lerobot-eval --env.type=unitachand_softhard --env.domain=robot --env.objects=unseen ...

makes ``gym.make("lerobot_policy_unitachand/SoftHardPickPlace-v0", domain="robot", objects="unseen", ...)``
(the gym namespace is the plugin's import name: gym ids may not contain dots). Each config's ``features``
follow from its domain (the tactile keys of the glove or of the Inspire) and ``features_map`` sends every
observation key to the policy key our datasets use (see :mod:`spec`). Importing this module imports no
simulator code: the environments load when ``gym.make`` first builds one.
"""

from dataclasses import dataclass, field

import gymnasium as gym
from lerobot.configs import PolicyFeature
from lerobot.envs.configs import EnvConfig

from lerobot_unitachand.sim.tasks import settings as S
from lerobot_unitachand.sim.tasks.spec import (PACKAGE, TASKS, check_domain, check_image_size, check_objects,
                                               policy_features, task_spec)

for _spec in TASKS.values():
    gym.register(id=_spec.gym_id, entry_point=_spec.entry_point, max_episode_steps=_spec.episode_steps)


@dataclass
class UniTacHandEnvConfig(EnvConfig):
    """Shared fields of the five task configs (not a registered type itself)."""

    domain: str = "robot"  # human: canonical hand + glove; robot: Inspire + RealMan arm
    image_size: int = S.IMAGE_SIZE  # px: the one-shot camera and every rendered video frame
    fps: int = S.FPS
    features: dict[str, PolicyFeature] = field(default_factory=dict)  # filled from the domain
    features_map: dict[str, str] = field(default_factory=dict)

    def __post_init__(self):
        spec = task_spec(self.type)
        check_domain(self.domain)
        check_image_size(self.image_size)
        expected = spec.gym_id.split("/", 1)[1]
        if self.task is None:
            self.task = expected
        if self.task != expected:
            raise ValueError(f"task: the {self.type} environment is {expected!r}, got {self.task!r}")
        if self.fps != S.FPS:
            raise ValueError(f"fps: the task environments run at {S.FPS} Hz, got {self.fps}")
        self.features, self.features_map = policy_features(spec, self.domain, self.image_size)

    @property
    def package_name(self) -> str:
        return PACKAGE

    @property
    def gym_kwargs(self) -> dict:
        return {"domain": self.domain, "image_size": self.image_size}


@EnvConfig.register_subclass("unitachand_softhard")
@dataclass
class SoftHardPickPlaceConfig(UniTacHandEnvConfig):
    objects: str = "seen"  # seen: the demonstrations' objects (softhard_seen); unseen: softhard_unseen

    def __post_init__(self):
        check_objects(self.objects)
        super().__post_init__()

    @property
    def gym_kwargs(self) -> dict:
        return {**super().gym_kwargs, "objects": self.objects}


@EnvConfig.register_subclass("unitachand_locating")
@dataclass
class ObjectLocatingConfig(UniTacHandEnvConfig):
    pass


@EnvConfig.register_subclass("unitachand_compliant")
@dataclass
class CompliantControlConfig(UniTacHandEnvConfig):
    pass


@EnvConfig.register_subclass("unitachand_classification")
@dataclass
class ObjectClassificationConfig(UniTacHandEnvConfig):
    pass


@EnvConfig.register_subclass("unitachand_oneshot")
@dataclass
class OneShotManipulationConfig(UniTacHandEnvConfig):
    pass
