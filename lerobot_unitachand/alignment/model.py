"""The UniTacHand alignment network (paper §3.2, appendix A.2).

Per domain an encoder E = fusion(tactile stream, pose MLP) gives the fused feature E(d) ∈ R^64; a projection
head P shared by both domains maps it to z ∈ R^32 (the contrastive embedding); decoders D_H, D_R reconstruct
each domain's own tactile target from z; a domain classifier C_D sees E(d) through a gradient reversal layer.

Interpretations of A.2 (the paper's text is ambiguous here):

* Finger branch "2-layer MLP (hidden dims [8, 8] and [8, 4])": two Linear layers, region -> 8 -> 4 (the
  pairs read as the layers' (in, out) shapes); the palm's "deeper [16, 8, 8]": three, region -> 16 -> 8 -> 8.
  So the five fingers and ``bend`` give 4 features each, the palm 8; 32 in all enter the [128] -> 64 mix.
* Lists are layer output widths; ReLU between layers, the last layer linear (see ``layers.mlp``).
* Decoders end linear, not sigmoid: the masked-MSE targets are mostly exact zeros, which a sigmoid only
  approaches with vanishing gradient; clamp to [0, 1] when displaying.
* C_D "[128, 64, 32, 16, 1]" = hidden widths 128, 64, 32, 16 and a logit, on the 64-d fused feature E(d):
  the loss is written BCE(C_D(E(d)), ·) and §3.2 puts the GRL on "the fused representation"; z follows E(d)
  through the shared head, so aligning E(d) aligns z too.
* He (Kaiming-normal) init, zero biases. PyTorch's default init shrinks the signal ~√3 per layer; over the
  ~10 narrow layers from sensor to z, different frames' embeddings then differ by ~1e-4 and InfoNCE stalls at
  log B (measured on synthetic pairs).
* Contrastive-VAE baseline (``variational``): the fusion MLP emits (mu, log sigma^2) of E(d); training samples
  E(d) = mu + sigma·eps, evaluation uses mu; everything downstream is unchanged.
"""

from functools import partial
from typing import NamedTuple

import torch
from torch import nn

from lerobot_unitachand.alignment.config import ModelConfig
from lerobot_unitachand.alignment.data import AlignStructure
from lerobot_unitachand.alignment.layers import grad_reverse, mlp
from lerobot_unitachand.alignment.streams import PatchCNNStream, RegionMLPStream, UVMapCNNStream


class Encoded(NamedTuple):
    feature: torch.Tensor  # E(d), (B, fused_dim)
    z: torch.Tensor  # P(E(d)), (B, latent_dim)
    mu: torch.Tensor | None  # variational only
    logvar: torch.Tensor | None


class AlignOutputs(NamedTuple):
    human: Encoded
    robot: Encoded
    recon: dict[str, torch.Tensor]  # "human"/"robot" -> reconstruction of that domain's target, per decoder
    domain_logits: dict[str, torch.Tensor]  # "human"/"robot" -> (B,) logits of "is robot"


class DomainEncoder(nn.Module):
    """Two-stream encoder of one domain: tactile stream and pose MLP, concatenated and fused."""

    def __init__(self, tactile: nn.Module, pose_in: int, cfg: ModelConfig, pose_hidden: list[int]):
        super().__init__()
        self.tactile = tactile
        self.pose = mlp(pose_in, [*pose_hidden, cfg.pose_dim])
        self.variational = cfg.variational
        out = cfg.fused_dim * (2 if cfg.variational else 1)
        self.fusion = mlp(tactile.out_dim + cfg.pose_dim, [*cfg.fusion_hidden, out])

    def forward(self, tactile: torch.Tensor, pose: torch.Tensor):
        fused = self.fusion(torch.cat([self.tactile(tactile), self.pose(pose)], dim=1))
        if not self.variational:
            return fused, None, None
        mu, logvar = fused.chunk(2, dim=1)
        feature = mu + torch.exp(0.5 * logvar) * torch.randn_like(mu) if self.training else mu
        return feature, mu, logvar


class UniTacHandAligner(nn.Module):
    """E_H, E_R, P, D_H, D_R and C_D. ``forward_human``/``forward_robot`` take the domain's tactile input
    (the raw vector for ``tactile_stream="partitioned"``, the (B, S, S) UV image for ``"uv_cnn"``) and pose."""

    def __init__(self, cfg: ModelConfig, structure: AlignStructure):
        super().__init__()
        structure.validate()
        self.cfg, self.structure = cfg, structure
        if cfg.tactile_stream == "partitioned":
            mix = (cfg.tactile_mix_hidden, cfg.tactile_dim)
            tac_h = RegionMLPStream(structure.glove_regions, cfg.finger_branch_dims, cfg.palm_branch_dims, *mix)
            tac_r = PatchCNNStream(structure.robot_patches, cfg.robot_conv_specs, cfg.pool_size, *mix)
        else:
            tac_h, tac_r = (UVMapCNNStream(cfg.uv_cnn_channels, cfg.pool_size, cfg.tactile_mix_hidden, cfg.tactile_dim)
                            for _ in range(2))
        self.encoder_human = DomainEncoder(tac_h, structure.human_pose_dim, cfg, cfg.human_pose_hidden)
        self.encoder_robot = DomainEncoder(tac_r, structure.robot_pose_dim, cfg, cfg.robot_pose_hidden)
        self.head = mlp(cfg.fused_dim, [*cfg.head_hidden, cfg.latent_dim])
        out_dims = self.target_dims()
        self.decoders = nn.ModuleDict({
            domain: mlp(cfg.latent_dim, [*cfg.decoder_hidden, out_dims[domain]]) for domain in self.decoded_domains()
        })
        self.classifier = mlp(cfg.fused_dim, [*cfg.classifier_hidden, 1], act=partial(nn.LeakyReLU, 0.2))
        for module in self.modules():
            if isinstance(module, (nn.Linear, nn.Conv2d)):
                nn.init.kaiming_normal_(module.weight, nonlinearity="relu")
                nn.init.zeros_(module.bias)

    # -- which tensors feed and supervise the network ------------------------------------------------------
    def input_keys(self) -> dict[str, tuple[str, str]]:
        """Domain -> (tactile field, pose field) of :class:`~lerobot_unitachand.alignment.data.PairedTensors`."""
        if self.cfg.tactile_stream == "uv_cnn":
            return {"human": ("uvmap_human", "human_pose"), "robot": ("uvmap_robot", "robot_pose")}
        return {"human": ("glove", "human_pose"), "robot": ("robot", "robot_pose")}

    def target_keys(self) -> dict[str, str]:
        """Domain -> field each decoder reconstructs."""
        if self.cfg.recon_target == "raw":
            return {"human": "glove", "robot": "robot"}
        return {"human": "uv_human", "robot": "uv_robot"}

    def target_dims(self) -> dict[str, int]:
        dims = self.structure.dims()
        return {domain: dims[key] for domain, key in self.target_keys().items()}

    def decoded_domains(self) -> list[str]:
        return {"dual": ["human", "robot"], "human": ["human"], "robot": ["robot"], "none": []}[self.cfg.decoders]

    # -- forward --------------------------------------------------------------------------------------------
    def forward_human(self, tactile: torch.Tensor, pose: torch.Tensor) -> Encoded:
        return self._encode(self.encoder_human, tactile, pose)

    def forward_robot(self, tactile: torch.Tensor, pose: torch.Tensor) -> Encoded:
        return self._encode(self.encoder_robot, tactile, pose)

    def _encode(self, encoder: DomainEncoder, tactile: torch.Tensor, pose: torch.Tensor) -> Encoded:
        feature, mu, logvar = encoder(tactile, pose)
        return Encoded(feature, self.head(feature), mu, logvar)

    def decode(self, domain: str, z: torch.Tensor) -> torch.Tensor:
        """D_H (``"human"``) or D_R (``"robot"``) on any z — also across domains, e.g. D_R(E_H(d_H))."""
        return self.decoders[domain](z)

    def forward(self, inputs: dict[str, torch.Tensor]) -> AlignOutputs:
        keys = self.input_keys()
        enc = {
            "human": self.forward_human(inputs[keys["human"][0]], inputs[keys["human"][1]]),
            "robot": self.forward_robot(inputs[keys["robot"][0]], inputs[keys["robot"][1]]),
        }
        recon = {domain: self.decode(domain, enc[domain].z) for domain in self.decoded_domains()}
        logits = {
            domain: self.classifier(grad_reverse(e.feature, self.cfg.grl_scale)).squeeze(1) for domain, e in enc.items()
        }
        return AlignOutputs(enc["human"], enc["robot"], recon, logits)
