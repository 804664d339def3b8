"""LeRobot processor step ``unitachand_state_split``: tactile and pose out of a stock ``observation.state``.

``lerobot-record`` stores robot scalars only, appended to ``observation.state`` under names our plugins choose
(``tactile.<patch>_r<row>_c<col>.pos``, ``hand.<dof>.pos``, ``glove.p<iii>.pos``, ``mocap.kp<ii>_<x|y|z>.pos``,
``wrist.<...>.pos``; see :func:`lerobot_unitachand.datasets.convert.default_name_map`). This step copies those
entries to their own keys (``observation.inspire.raw`` ...; keypoints also give ``observation.glove.pose``)
so the representation steps read one layout whatever recorded the data. ``observation.state`` is left whole:
the normalizer keeps one set of stats for it in training, fine-tuning and evaluation alike, and a policy
takes its proprioception as the remaining entries (:func:`state_split_plan`'s second result).
"""

from dataclasses import dataclass, field

import torch
from lerobot.configs import FeatureType, PipelineFeatureType, PolicyFeature
from lerobot.processor import ObservationProcessorStep, ProcessorStepRegistry
from lerobot.utils.constants import OBS_STATE

from lerobot_unitachand.datasets.convert import default_name_map
from lerobot_unitachand.datasets.schema import pose_from_keypoints
from lerobot_unitachand.tactile.canonical import TactileProjector

KEYPOINTS, POSE = "observation.glove.keypoints", "observation.glove.pose"


def state_split_plan(state_names: list[str], projector: TactileProjector) -> tuple[dict[str, list[int]], list[int]]:
    """(key -> indices into ``observation.state`` for every key whose names are all there, the other indices).

    A key whose names are only partly present is an error: the recording and this layout disagree.
    """
    position = {n: i for i, n in enumerate(state_names)}
    plan = {}
    for kind in ("human", "robot"):
        for key, names in default_name_map(kind, projector).items():
            found = [n for n in names if n in position]
            if found and len(found) < len(names):
                missing = [n for n in names if n not in position]
                raise ValueError(f"observation.state: {len(found)} of the {len(names)} names of {key!r} are present but "
                                 f"{len(missing)} are missing (first: {missing[:3]}); the recording does not match "
                                 "the layouts in use")
            if found:
                plan[key] = [position[n] for n in names]
    used = {i for idx in plan.values() for i in idx}
    return plan, [i for i in range(len(state_names)) if i not in used]


@ProcessorStepRegistry.register("unitachand_state_split")
@dataclass
class StateSplitStep(ObservationProcessorStep):
    indices: dict[str, list[int]] = field(default_factory=dict)  # from state_split_plan
    state_key: str = OBS_STATE

    def observation(self, observation):
        if self.state_key not in observation:
            return observation
        state = torch.as_tensor(observation[self.state_key])
        observation = dict(observation)
        for key, idx in self.indices.items():
            observation[key] = state[..., idx]
        if KEYPOINTS in self.indices:
            kp = observation[KEYPOINTS]
            observation[POSE] = torch.as_tensor(pose_from_keypoints(kp.detach().cpu().numpy()), device=kp.device)
        return observation

    def get_config(self) -> dict:
        return {"indices": self.indices, "state_key": self.state_key}

    def transform_features(self, features):
        obs = features.get(PipelineFeatureType.OBSERVATION, {})
        if self.state_key in obs:
            for key, idx in self.indices.items():
                obs[key] = PolicyFeature(type=FeatureType.STATE, shape=(len(idx),))
            if KEYPOINTS in self.indices:
                obs[POSE] = PolicyFeature(type=FeatureType.STATE, shape=(60,))
        return features
