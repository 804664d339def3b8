"""The tactile representations the paper compares, each one value of ``tactile_representation``.

=============  ==================================================================  =====================
value          human frames / robot frames -> ``observation.tactile``               dim
=============  ==================================================================  =====================
``none``       no tactile input (R-Visual-Only)                                     -
``raw``        normalised raw of the one domain trained on (R-Visual-Tactile)      137 / 1062
``patchmatch`` normalised glove / PatchMatch(normalised taxels)                     137
``uv``         compact UV vector of either domain (UV-Direct): two                  D (416)
               ``unitachand_uv_projection`` steps + ``unitachand_domain_select``
``unitachand`` aligned latent z = P(E_H(glove, pose)) / P(E_R(taxels, joints))      32
=============  ==================================================================  =====================

:func:`tactile_steps` builds the preprocessor steps of a representation from a policy config (any object
with the attributes of :class:`TactileOptions`); they run before the normalizer, on raw device readings.
"""

from dataclasses import dataclass
from typing import Protocol

from lerobot.processor import ProcessorStep, ProcessorStepRegistry

from lerobot_unitachand.processor.patchmatch import PatchMatchStep
from lerobot_unitachand.processor.tactile_domains import POSE_KEYS, RAW_KEYS, DomainTactileStep, ProjectedTactileStep
from lerobot_unitachand.processor.tactile_encoder import TactileEncoderStep, TactileLatent, encoder_spec
from lerobot_unitachand.processor.uv_projection import UVProjectionStep
from lerobot_unitachand.tactile.canonical import ProjectionConfig, get_projector

REPRESENTATIONS = ("none", "raw", "patchmatch", "uv", "unitachand")
UV_KEYS = {"glove": "observation.uv.human", "inspire": "observation.uv.robot"}


class TactileOptions(Protocol):
    tactile_representation: str
    raw_domain: str  # "glove" or "inspire": the domain of ``raw``
    encoder_path: str | None
    encoder_spec: dict | None
    encoder_trainable: bool
    projection: dict  # ProjectionConfig.to_dict() of the training data
    projection_fingerprint: str | None


@ProcessorStepRegistry.register("unitachand_raw_tactile")
@dataclass
class RawTactileStep(ProjectedTactileStep):
    """Normalised raw readings of one domain; frames of the other domain are an error (no transfer)."""

    domain: str = "inspire"

    def __post_init__(self):
        if self.domain not in RAW_KEYS:
            raise ValueError(f"unitachand_raw_tactile.domain: expected one of {list(RAW_KEYS)}, got {self.domain!r}")
        super().__post_init__()

    @property
    def domains(self) -> tuple[str, ...]:
        return (self.domain,)

    @property
    def out_dim(self) -> int:
        return self.projector.glove_layout.n_sensors if self.domain == "glove" else self.projector.inspire_layout.n_taxels

    def encode(self, domain, tactile, pose):
        return self.normalized(domain, tactile)


@ProcessorStepRegistry.register("unitachand_domain_select")
@dataclass
class DomainSelectStep(DomainTactileStep):
    """Each frame takes the vector already computed for its own domain (e.g. by two UV projection steps)."""

    dim: int = 0

    @property
    def out_dim(self) -> int:
        return self.dim

    def encode(self, domain, tactile, pose):
        return tactile.float()


def tactile_steps(cfg: TactileOptions) -> list[ProcessorStep]:
    """The preprocessor steps that write ``observation.tactile`` for ``cfg.tactile_representation``."""
    rep = cfg.tactile_representation
    common = {"projection": cfg.projection, "expected_fingerprint": cfg.projection_fingerprint}
    if rep == "none":
        return []
    if rep == "raw":
        return [RawTactileStep(domain=cfg.raw_domain, **common)]
    if rep == "patchmatch":
        return [PatchMatchStep(**common)]
    if rep == "uv":
        projections = [UVProjectionStep(domain=d, input_key=RAW_KEYS[d], output_key=UV_KEYS[d], output="compact",
                                        projection=cfg.projection) for d in RAW_KEYS]
        select = DomainSelectStep(glove_key=UV_KEYS["glove"], inspire_key=UV_KEYS["inspire"],
                                  dim=_projector(cfg).compact_dim)
        return [*projections, select]
    if rep == "unitachand":
        # a fresh step reads its architecture and weights from the folder; a saved pipeline restores both
        return [TactileEncoderStep(encoder_path=cfg.encoder_path, trainable=cfg.encoder_trainable, **common)]
    raise ValueError(f"tactile_representation: expected one of {list(REPRESENTATIONS)}, got {rep!r}")


def tactile_dim(cfg: TactileOptions) -> int | None:
    """Size of ``observation.tactile`` (None for ``none``); for a trainable encoder, the packed inputs."""
    rep = cfg.tactile_representation
    if rep == "unitachand":
        latent = TactileLatent(resolved_encoder_spec(cfg))
        return latent.packed_dim if cfg.encoder_trainable else latent.latent_dim
    projector = _projector(cfg)
    dims = {"none": None, "patchmatch": projector.glove_layout.n_sensors, "uv": projector.compact_dim,
            "raw": projector.glove_layout.n_sensors if cfg.raw_domain == "glove" else projector.inspire_layout.n_taxels}
    if rep not in dims:
        raise ValueError(f"tactile_representation: expected one of {list(REPRESENTATIONS)}, got {rep!r}")
    return dims[rep]


def required_keys(cfg: TactileOptions, domain: str) -> list[str]:
    """Observation keys the representation reads from frames of ``domain`` ("glove" / "inspire")."""
    rep = cfg.tactile_representation
    if rep == "none" or (rep == "raw" and domain != cfg.raw_domain):
        return []
    return [RAW_KEYS[domain], POSE_KEYS[domain]] if rep == "unitachand" else [RAW_KEYS[domain]]


def resolved_encoder_spec(cfg: TactileOptions) -> dict:
    if cfg.encoder_spec:
        return cfg.encoder_spec
    if not cfg.encoder_path:
        raise ValueError("encoder_path: tactile_representation='unitachand' needs an encoder folder (from `unitachand "
                         "align train`), got None")
    return encoder_spec(cfg.encoder_path)


def _projector(cfg: TactileOptions):
    return get_projector(ProjectionConfig.from_dict(cfg.projection))
