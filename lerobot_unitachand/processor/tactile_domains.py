"""Per-frame domain routing shared by the tactile representation steps.

A batch may mix human (glove) and robot (Inspire) frames — co-training on a mixed dataset — so each frame is
mapped by its own domain's function: ``observation.domain`` (0 human, 1 robot) says which. Without that key
(a single-domain dataset, a stock ``lerobot-record`` dataset, an environment) the domain is the one whose
keys are present. Every step writes one (B, D) tensor at ``output_key`` (``observation.tactile``).

Inputs may be unbatched (N,): ``AddBatchDimensionProcessorStep`` leaves custom keys alone (pitfall 10).
"""

from dataclasses import dataclass, field, fields

import torch
from lerobot.configs import FeatureType, PipelineFeatureType, PolicyFeature
from lerobot.processor import ObservationProcessorStep

from lerobot_unitachand.tactile.canonical import ProjectionConfig, TactileProjector, get_projector

HUMAN, ROBOT = 0, 1
DOMAINS = {HUMAN: "glove", ROBOT: "inspire"}  # observation.domain value -> tactile domain
TACTILE_KEY = "observation.tactile"
DOMAIN_KEY = "observation.domain"
RAW_KEYS = {"glove": "observation.glove.raw", "inspire": "observation.inspire.raw"}
POSE_KEYS = {"glove": "observation.glove.pose", "inspire": "observation.inspire.joints"}


@dataclass
class DomainTactileStep(ObservationProcessorStep):
    """Base: route frames by domain to :meth:`encode`; subclasses set ``domains``, ``out_dim`` and ``encode``."""

    glove_key: str = RAW_KEYS["glove"]
    glove_pose_key: str = POSE_KEYS["glove"]
    inspire_key: str = RAW_KEYS["inspire"]
    inspire_pose_key: str = POSE_KEYS["inspire"]
    domain_key: str = DOMAIN_KEY
    output_key: str = TACTILE_KEY

    uses_pose = False  # class attribute, not config: whether ``encode`` takes the pose

    @property
    def domains(self) -> tuple[str, ...]:
        return tuple(DOMAINS.values())

    @property
    def out_dim(self) -> int:
        raise NotImplementedError

    def encode(self, domain: str, tactile: torch.Tensor, pose: torch.Tensor | None) -> torch.Tensor:
        """(n, N) readings of ``domain`` (and (n, P) pose if ``uses_pose``) -> (n, out_dim)."""
        raise NotImplementedError

    def _keys(self, domain: str) -> tuple[str, str]:
        return (self.glove_key, self.glove_pose_key) if domain == "glove" else (self.inspire_key, self.inspire_pose_key)

    @property
    def _name(self) -> str:
        return getattr(self, "_registry_name", type(self).__name__)

    def observation(self, observation):
        present = {d: self._read(observation, *self._keys(d)) for d in DOMAINS.values()
                   if self._keys(d)[0] in observation}
        if not present:
            return observation
        first = next(iter(present.values()))[0]
        domain = self._domain(observation, present, first.shape[0]).to(first.device)
        out = torch.zeros(first.shape[0], self.out_dim, dtype=torch.float32, device=first.device)
        for code, name in DOMAINS.items():
            mask = domain == code
            if not bool(mask.any()):
                continue
            if name not in self.domains:
                raise ValueError(f"{self._name}: {int(mask.sum())} frames of the {name} domain (observation.domain = "
                                 f"{code}), but this step only handles {list(self.domains)}")
            if name not in present:
                raise ValueError(f"{self._name}: {int(mask.sum())} frames of the {name} domain, but "
                                 f"{self._keys(name)[0]!r} is missing from the observation")
            tactile, pose = present[name]
            rows = slice(None) if bool(mask.all()) else mask
            out[rows] = self.encode(name, tactile[rows], None if pose is None else pose[rows]).to(out)
        observation = dict(observation)
        observation[self.output_key] = out
        return observation

    def _read(self, observation, key: str, pose_key: str):
        tactile = _batched(observation[key])
        if not self.uses_pose:
            return tactile, None
        if pose_key not in observation:
            raise ValueError(f"{self._name}: {key!r} needs its pose {pose_key!r}, which is missing from the observation")
        pose = _batched(observation[pose_key])
        if pose.shape[0] != tactile.shape[0]:
            raise ValueError(f"{self._name}: {pose_key!r} has {pose.shape[0]} frames, {key!r} has {tactile.shape[0]}")
        return tactile, pose

    def _domain(self, observation, present: dict, batch: int) -> torch.Tensor:
        value = observation.get(self.domain_key)
        if value is None:
            if len(present) > 1:
                raise ValueError(f"{self._name}: both domains' tactile keys are present but {self.domain_key!r} is "
                                 "missing; it must say which frames are human (0) and which robot (1)")
            code = next(c for c, d in DOMAINS.items() if d in present)
            return torch.full((batch,), code, dtype=torch.long)
        domain = torch.as_tensor(value).reshape(-1).round().long().cpu()
        if domain.numel() == 1:
            domain = domain.expand(batch)
        if domain.numel() != batch or not bool(torch.isin(domain, torch.tensor(list(DOMAINS))).all()):
            raise ValueError(f"{self._name}: {self.domain_key}: expected {batch} values in {list(DOMAINS)}, got "
                             f"{torch.unique(domain).tolist()} ({domain.numel()} values)")
        return domain

    def get_config(self) -> dict:
        return {f.name: getattr(self, f.name) for f in fields(self)}

    def transform_features(self, features):
        obs = features.get(PipelineFeatureType.OBSERVATION, {})
        if any(self._keys(d)[0] in obs for d in self.domains):
            obs[self.output_key] = PolicyFeature(type=FeatureType.STATE, shape=(self.out_dim,))
        return features


@dataclass
class ProjectedTactileStep(DomainTactileStep):
    """A routing step that needs the projector (normalisation, layouts); refuses another projection."""

    projection: dict = field(default_factory=dict)  # ProjectionConfig.to_dict(); {} = shipped defaults
    expected_fingerprint: str | None = None  # the training data's projection fingerprint

    def __post_init__(self):
        self.projector: TactileProjector = get_projector(ProjectionConfig.from_dict(self.projection))
        ours = self.projector.metadata()["fingerprint"]
        if self.expected_fingerprint is not None and ours != self.expected_fingerprint:
            where = self.projection or "the shipped defaults"
            raise ValueError(f"{self._name}: projection fingerprint {ours!r} of {where} differs from the training "
                             f"data's {self.expected_fingerprint!r}; the layouts or UV settings changed since the "
                             "policy was trained")

    def normalized(self, domain: str, tactile: torch.Tensor) -> torch.Tensor:
        """Raw device readings -> [0, 1] with the projector's calibration (what the encoders were trained on)."""
        return torch.as_tensor(self.projector.normalize(domain, tactile.detach().cpu().numpy()), device=tactile.device)


def _batched(value) -> torch.Tensor:
    tensor = torch.as_tensor(value)
    return tensor.unsqueeze(0) if tensor.dim() == 1 else tensor
