"""LeRobot processor step ``unitachand_uv_projection``: raw tactile -> UV map or compact UV vector.

Parameterised by key names so the same step serves policy pipelines (``observation.*`` tensors, batched) and
robot-side pipelines. The projection is rebuilt from ``projection`` (a :class:`ProjectionConfig` as a dict)
when a saved pipeline is loaded; its operators are cached on disk, so that is cheap.
"""

from dataclasses import dataclass, field

import numpy as np
import torch
from lerobot.configs import FeatureType, PipelineFeatureType, PolicyFeature
from lerobot.processor import ObservationProcessorStep, ProcessorStepRegistry

from lerobot_unitachand.tactile.canonical import ProjectionConfig, get_projector
from lerobot_unitachand.tactile.projection import DOMAINS

OUTPUTS = ("compact", "map")


@ProcessorStepRegistry.register("unitachand_uv_projection")
@dataclass
class UVProjectionStep(ObservationProcessorStep):
    domain: str = "glove"  # "glove" (137 raw) or "inspire" (1062 raw)
    input_key: str = "observation.glove.raw"
    output_key: str = "observation.glove.uv"
    output: str = "compact"  # "compact" -> (D,) STATE feature; "map" -> (1, R, R) VISUAL feature
    resolution: int = 64  # map resolution when output == "map"
    projection: dict = field(default_factory=dict)  # ProjectionConfig.to_dict(); {} = shipped defaults

    def __post_init__(self):
        if self.domain not in DOMAINS:
            raise ValueError(f"unitachand_uv_projection.domain: expected one of {DOMAINS}, got {self.domain!r}")
        if self.output not in OUTPUTS:
            raise ValueError(f"unitachand_uv_projection.output: expected one of {OUTPUTS}, got {self.output!r}")
        if self.resolution < 1:
            raise ValueError(f"unitachand_uv_projection.resolution: expected >= 1, got {self.resolution}")
        self._projector = get_projector(ProjectionConfig.from_dict(self.projection))

    @property
    def n_inputs(self) -> int:
        return self._projector.glove_layout.n_sensors if self.domain == "glove" else self._projector.inspire_layout.n_taxels

    def observation(self, observation):
        if self.input_key not in observation:
            return observation
        value = observation[self.input_key]
        tensor = torch.as_tensor(value)
        raw = tensor.detach().cpu().numpy().astype(np.float64)
        if self.output == "compact":
            out = self._projector.compact(self.domain, raw)
        else:
            out = self._projector.map(self.domain, raw, self.resolution)[..., None, :, :]
        observation = dict(observation)
        observation[self.output_key] = torch.as_tensor(out, dtype=torch.float32, device=tensor.device)
        return observation

    def get_config(self) -> dict:
        return {"domain": self.domain, "input_key": self.input_key, "output_key": self.output_key, "output": self.output,
                "resolution": self.resolution, "projection": self.projection}

    def transform_features(self, features):
        obs = features.get(PipelineFeatureType.OBSERVATION, {})
        if self.input_key in obs:
            if self.output == "compact":
                obs[self.output_key] = PolicyFeature(FeatureType.STATE, (self._projector.compact_dim,))
            else:
                obs[self.output_key] = PolicyFeature(FeatureType.VISUAL, (1, self.resolution, self.resolution))
        return features
