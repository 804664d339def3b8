"""LeRobot processor step ``unitachand_tactile_encoder``: raw tactile + pose of either domain -> aligned z.

Human frames go through E_H and robot frames through E_R of a trained encoder artifact
(:func:`lerobot_unitachand.alignment.artifact.load_encoder`), then the shared head: z (32) at
``observation.tactile``, so a policy trained on human latents runs on robot latents (paper §3.2).

The step is frozen: its weights are saved with the policy's preprocessor (safetensors, bit-exact) and the
architecture is rebuilt from ``encoder_spec`` (kept in the step's JSON config), so a saved pipeline loads
without the encoder folder. With ``trainable=True`` the step only normalises and packs the encoders' inputs
(:data:`PACKED`) and the policy runs a :class:`TactileLatent` of its own whose weights it fine-tunes.
"""

import json
from dataclasses import dataclass, field
from pathlib import Path

import draccus
import torch
from lerobot.processor import ProcessorStepRegistry
from safetensors.torch import load_file
from torch import nn

from lerobot_unitachand.alignment.artifact import WEIGHTS_NAME, first_difference, read_encoder_config
from lerobot_unitachand.alignment.config import AlignConfig
from lerobot_unitachand.alignment.data import AlignStructure
from lerobot_unitachand.alignment.model import UniTacHandAligner
from lerobot_unitachand.processor.tactile_domains import DOMAINS, ProjectedTactileStep

# trainable mode: observation.tactile = [domain | glove01 | human pose | taxels01 | robot pose], zeros where absent
PACKED = ("domain", "glove", "human_pose", "robot", "robot_pose")


def encoder_spec(directory: str | Path) -> dict:
    """What rebuilds an encoder's architecture and checks its data: config, structure, projection fingerprint."""
    stored = read_encoder_config(directory)
    projection = stored["layouts_meta"].get("projection", {})
    if "fingerprint" not in projection:
        raise ValueError(f"encoder at {directory}: layouts_meta has no projection fingerprint; it was not trained from "
                         "a UniTacHand paired dataset (paired_tensors) and cannot be checked against the data")
    return {"config": stored["config"], "structure": stored["structure"], "fingerprint": projection["fingerprint"]}


def check_encoder_projection(directory: str | Path, dataset_projection: dict, where: str) -> None:
    """Refuse an encoder trained on data projected differently from ``dataset_projection`` (the dataset's
    ``meta/unitachand.json`` "projection"); the message names the first differing field."""
    stored = read_encoder_config(directory)["layouts_meta"].get("projection", {})
    if stored.get("fingerprint") == dataset_projection.get("fingerprint"):
        return
    strip = lambda meta: {k: v for k, v in meta.items() if k not in ("projection_config", "fingerprint")}  # noqa: E731
    diff = first_difference(strip(stored), strip(json.loads(json.dumps(dataset_projection))), "projection")
    raise ValueError(f"{where}: the encoder at {directory} was trained on projection {stored.get('fingerprint')!r}, the "
                     f"dataset has {dataset_projection.get('fingerprint')!r} "
                     f"({diff or 'no projection metadata in the encoder'}); train the encoder on paired data with "
                     "the dataset's layouts, or re-project the dataset")


class TactileLatent(nn.Module):
    """E_H / E_R and the shared head of a trained aligner: (domain, tactile in [0, 1], pose) -> z."""

    def __init__(self, spec: dict):
        super().__init__()
        cfg = draccus.decode(AlignConfig, spec["config"])
        if cfg.model.tactile_stream != "partitioned":
            raise ValueError(f"encoder_spec: tactile_stream {cfg.model.tactile_stream!r} is not supported by the policy "
                             "steps (they feed the raw-vector 'partitioned' encoders)")
        self.aligner = UniTacHandAligner(cfg.model, AlignStructure.from_dict(spec["structure"]))
        self.aligner.eval()
        for unused in (self.aligner.decoders, self.aligner.classifier):  # alignment-only parts: never fine-tuned
            unused.requires_grad_(False)
        s = self.aligner.structure
        self.dims = {"domain": 1, "glove": s.glove_dim, "human_pose": s.human_pose_dim, "robot": s.robot_dim,
                     "robot_pose": s.robot_pose_dim}

    @property
    def latent_dim(self) -> int:
        return self.aligner.cfg.latent_dim

    @property
    def packed_dim(self) -> int:
        return sum(self.dims.values())

    def load_weights(self, directory: str | Path) -> None:
        self.aligner.load_state_dict(load_file(str(Path(directory) / WEIGHTS_NAME)), strict=True)

    def encode(self, domain: str, tactile01: torch.Tensor, pose: torch.Tensor) -> torch.Tensor:
        forward = self.aligner.forward_human if domain == "glove" else self.aligner.forward_robot
        return forward(tactile01, pose.to(tactile01)).z

    def pack(self, domain: str, tactile01: torch.Tensor, pose: torch.Tensor) -> torch.Tensor:
        code = next(c for c, d in DOMAINS.items() if d == domain)
        parts = {name: torch.zeros(len(tactile01), n, device=tactile01.device) for name, n in self.dims.items()}
        parts["domain"] += code
        parts["glove" if domain == "glove" else "robot"] = tactile01
        parts["human_pose" if domain == "glove" else "robot_pose"] = pose.to(tactile01)
        return torch.cat([parts[name] for name in PACKED], dim=1)

    def forward_packed(self, packed: torch.Tensor) -> torch.Tensor:
        """z of every row of a :meth:`pack`-ed batch, each through its own domain's encoder (differentiable)."""
        parts = dict(zip(PACKED, packed.split([self.dims[n] for n in PACKED], dim=1)))
        inputs = {"glove": (parts["glove"], parts["human_pose"]), "inspire": (parts["robot"], parts["robot_pose"])}
        domain = parts["domain"].reshape(-1).round().long()
        z = packed.new_zeros(len(packed), self.latent_dim)
        for code, name in DOMAINS.items():
            rows = domain == code
            if bool(rows.any()):
                tactile, pose = inputs[name]
                z[rows] = self.encode(name, tactile[rows], pose[rows])
        return z


@ProcessorStepRegistry.register("unitachand_tactile_encoder")
@dataclass
class TactileEncoderStep(ProjectedTactileStep):
    encoder_path: str | None = None  # an encoder folder: architecture and weights of a fresh step
    encoder_spec: dict = field(default_factory=dict)  # set from the folder; given = a saved step being restored
    trainable: bool = False  # True: pack normalised inputs for the policy's own (fine-tuned) TactileLatent

    uses_pose = True

    def __post_init__(self):
        super().__post_init__()
        fresh = not self.encoder_spec
        if fresh:
            if not self.encoder_path:
                raise ValueError("unitachand_tactile_encoder: encoder_path is required (an encoder folder from "
                                 "`unitachand align train`), got None")
            self.encoder_spec = encoder_spec(self.encoder_path)
        if self.expected_fingerprint is not None and self.encoder_spec["fingerprint"] != self.expected_fingerprint:
            raise ValueError(f"unitachand_tactile_encoder: the encoder ({self.encoder_path or 'saved spec'}) was trained "
                             f"on projection {self.encoder_spec['fingerprint']!r}, the training data has "
                             f"{self.expected_fingerprint!r}")
        self.latent = TactileLatent(self.encoder_spec).requires_grad_(False)
        if fresh and not self.trainable:
            self.latent.load_weights(self.encoder_path)

    @property
    def out_dim(self) -> int:
        return self.latent.packed_dim if self.trainable else self.latent.latent_dim

    def encode(self, domain, tactile, pose):
        x = self.normalized(domain, tactile)
        if self.trainable:
            return self.latent.pack(domain, x, pose)
        with torch.no_grad():
            return self.latent.to(x.device).encode(domain, x, pose)

    def state_dict(self) -> dict[str, torch.Tensor]:
        if self.trainable:  # the policy owns the weights
            return {}
        return {k: v.detach().cpu().contiguous().clone() for k, v in self.latent.state_dict().items()}

    def load_state_dict(self, state: dict[str, torch.Tensor]) -> None:
        if state:
            self.latent.load_state_dict(state, strict=True)
