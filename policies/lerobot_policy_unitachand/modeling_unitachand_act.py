"""``unitachand_act``: LeRobot's ACT building blocks with the tactile representation as encoder tokens.

Encoder tokens: ``[latent, proprio?, tactile x n_tactile_tokens?, camera feature cells...]``, each 1-D token
with a learned position, camera cells with ACT's 2-D sinusoidal one; the CVAE encoder sees
``[cls, proprio?, action chunk]`` as in ACT. The model is assembled here rather than by subclassing ``ACT``
because its token list is built inside ``ACT.forward`` (lerobot-0.6.1.md §3, option B).
"""

import logging
from pathlib import Path

import einops
import torch
import torchvision
from lerobot.policies.act.modeling_act import (ACTDecoder, ACTEncoder, ACTSinusoidalPositionEmbedding2d,
                                               ACTTemporalEnsembler, create_sinusoidal_pos_embedding)
from lerobot.utils.constants import ACTION
from safetensors.torch import load_file
from torch import Tensor, nn
from torchvision.models._utils import IntermediateLayerGetter
from torchvision.ops.misc import FrozenBatchNorm2d

from lerobot_unitachand.alignment.layers import mlp

from .configuration_unitachand_act import UniTacHandACTConfig
from .tactile_policy import TactilePolicy, chunk_loss, loading_checkpoint

log = logging.getLogger(__name__)


def resnet18_backbone(config: UniTacHandACTConfig) -> IntermediateLayerGetter:
    """ResNet-18 up to layer4 with frozen batch norm; weights from ``pretrained_backbone_weights`` (a local
    file) on a fresh policy, from the checkpoint when one is loaded; nothing is ever downloaded."""
    dilation = [False, False, config.replace_final_stride_with_dilation]
    net = torchvision.models.resnet18(weights=None, norm_layer=FrozenBatchNorm2d, replace_stride_with_dilation=dilation)
    path = config.pretrained_backbone_weights
    if loading_checkpoint():
        pass  # model.safetensors overwrites every backbone weight
    elif path:
        if not Path(path).is_file():
            raise FileNotFoundError(f"pretrained_backbone_weights: {path} is not a file (a torchvision ResNet-18 state "
                                    "dict, .pth or .safetensors; weights are never downloaded)")
        net.load_state_dict(load_file(path) if path.endswith(".safetensors")
                            else torch.load(path, map_location="cpu", weights_only=True))
        log.info("ResNet-18 backbone: weights loaded from %s", path)
    else:
        log.info("ResNet-18 backbone: random initialisation (no pretrained_backbone_weights file given)")
    return IntermediateLayerGetter(net, return_layers={"layer4": "feature_map"})


class UniTacHandACT(nn.Module):
    def __init__(self, config: UniTacHandACTConfig, state_dim: int, tactile_dim: int, action_dim: int, use_images: bool):
        super().__init__()
        self.config = config
        d = config.dim_model
        if config.use_vae:
            self.vae_encoder = ACTEncoder(config, is_vae_encoder=True)
            self.vae_encoder_cls_embed = nn.Embedding(1, d)
            self.vae_encoder_state_input_proj = nn.Linear(state_dim, d) if state_dim else None
            self.vae_encoder_action_input_proj = nn.Linear(action_dim, d)
            self.vae_encoder_latent_output_proj = nn.Linear(d, config.latent_dim * 2)
            n_vae_tokens = 1 + bool(state_dim) + config.chunk_size
            self.register_buffer("vae_encoder_pos_enc", create_sinusoidal_pos_embedding(n_vae_tokens, d).unsqueeze(0))
        if use_images:
            self.backbone = resnet18_backbone(config)
            self.encoder_img_feat_input_proj = nn.Conv2d(512, d, kernel_size=1)
            self.encoder_cam_feat_pos_embed = ACTSinusoidalPositionEmbedding2d(d // 2)
        self.encoder = ACTEncoder(config)
        self.decoder = ACTDecoder(config)
        self.encoder_latent_input_proj = nn.Linear(config.latent_dim, d)
        self.encoder_state_input_proj = nn.Linear(state_dim, d) if state_dim else None
        self.encoder_tactile_input_proj = (mlp(tactile_dim, [*config.tactile_hidden_dims, config.n_tactile_tokens * d])
                                           if tactile_dim else None)
        n_1d_tokens = 1 + bool(state_dim) + (config.n_tactile_tokens if tactile_dim else 0)
        self.encoder_1d_feature_pos_embed = nn.Embedding(n_1d_tokens, d)
        self.decoder_pos_embed = nn.Embedding(config.chunk_size, d)
        self.action_head = nn.Linear(d, action_dim)
        for p in [*self.encoder.parameters(), *self.decoder.parameters()]:
            if p.dim() > 1:
                nn.init.xavier_uniform_(p)

    def forward(self, images: list[Tensor], state: Tensor | None, tactile: Tensor | None,
                actions: Tensor | None = None, action_is_pad: Tensor | None = None):
        """-> (B, chunk, A) actions and the CVAE posterior (mu, log sigma^2), (None, None) at inference."""
        ref = next(x for x in (*images, tactile, state) if x is not None)
        batch, device, d = ref.shape[0], ref.device, self.config.dim_model
        mu = log_sigma_x2 = None
        if self.config.use_vae and self.training and actions is not None:
            tokens = [self.vae_encoder_cls_embed.weight.unsqueeze(0).expand(batch, -1, -1)]
            if self.vae_encoder_state_input_proj is not None:
                tokens.append(self.vae_encoder_state_input_proj(state).unsqueeze(1))
            tokens.append(self.vae_encoder_action_input_proj(actions))
            if action_is_pad is None:
                action_is_pad = torch.zeros(actions.shape[:2], dtype=torch.bool, device=device)
            pad = torch.cat([torch.zeros(batch, len(tokens) - 1, dtype=torch.bool, device=device), action_is_pad], 1)
            cls = self.vae_encoder(torch.cat(tokens, 1).permute(1, 0, 2),
                                   pos_embed=self.vae_encoder_pos_enc.permute(1, 0, 2), key_padding_mask=pad)[0]
            mu, log_sigma_x2 = self.vae_encoder_latent_output_proj(cls).chunk(2, dim=1)
            latent = mu + (log_sigma_x2 / 2).exp() * torch.randn_like(mu)
        else:
            latent = torch.zeros(batch, self.config.latent_dim, device=device)

        tokens = [self.encoder_latent_input_proj(latent)]
        if self.encoder_state_input_proj is not None:
            tokens.append(self.encoder_state_input_proj(state))
        if self.encoder_tactile_input_proj is not None:
            tokens.extend(self.encoder_tactile_input_proj(tactile).view(batch, -1, d).unbind(1))
        seq, pos = [torch.stack(tokens)], [self.encoder_1d_feature_pos_embed.weight.unsqueeze(1)]
        for img in images:
            feat = self.backbone(img)["feature_map"]
            pos.append(einops.rearrange(self.encoder_cam_feat_pos_embed(feat).to(feat.dtype), "b c h w -> (h w) b c"))
            seq.append(einops.rearrange(self.encoder_img_feat_input_proj(feat), "b c h w -> (h w) b c"))
        seq, pos = torch.cat(seq), torch.cat(pos)

        memory = self.encoder(seq, pos_embed=pos)
        queries = torch.zeros(self.config.chunk_size, batch, d, dtype=pos.dtype, device=device)
        out = self.decoder(queries, memory, encoder_pos_embed=pos,
                           decoder_pos_embed=self.decoder_pos_embed.weight.unsqueeze(1))
        return self.action_head(out.transpose(0, 1)), (mu, log_sigma_x2)


class UniTacHandACTPolicy(TactilePolicy):
    config_class = UniTacHandACTConfig
    name = "unitachand_act"

    def __init__(self, config: UniTacHandACTConfig, **kwargs):
        super().__init__(config, **kwargs)
        self.model = UniTacHandACT(config, config.state_dim, self.tactile_features, config.action_dim,
                                   bool(config.image_features))
        self.temporal_ensembler = (ACTTemporalEnsembler(config.temporal_ensemble_coeff, config.chunk_size)
                                   if config.temporal_ensemble_coeff is not None else None)

    def reset(self):
        super().reset()
        if getattr(self, "temporal_ensembler", None) is not None:
            self.temporal_ensembler.reset()

    def _run(self, batch: dict[str, Tensor], with_actions: bool):
        images = [batch[k] for k in self.config.image_features]
        actions = (batch[ACTION], batch.get("action_is_pad")) if with_actions else ()
        return self.model(images, self.proprio(batch), self.tactile(batch), *actions)

    def predict(self, batch: dict[str, Tensor]) -> Tensor:
        return self._run(batch, with_actions=False)[0]

    @torch.no_grad()
    def select_action(self, batch: dict[str, Tensor], **kwargs) -> Tensor:
        if self.temporal_ensembler is None:
            return super().select_action(batch)
        return self.temporal_ensembler.update(self.predict_action_chunk(batch))

    def forward(self, batch: dict[str, Tensor]) -> tuple[Tensor, dict]:
        actions, (mu, log_sigma_x2) = self._run(batch, with_actions=True)
        l1 = chunk_loss(actions, batch[ACTION], batch.get("action_is_pad"))
        info = {"l1_loss": l1.item()}
        if mu is None:
            return l1, info
        kld = (-0.5 * (1 + log_sigma_x2 - mu.pow(2) - log_sigma_x2.exp())).sum(-1).mean()
        info["kld_loss"] = kld.item()
        return l1 + self.config.kl_weight * kld, info

    def get_optim_params(self) -> list[dict]:
        backbone = [p for n, p in self.named_parameters() if n.startswith("model.backbone") and p.requires_grad]
        rest = [p for n, p in self.named_parameters() if not n.startswith("model.backbone") and p.requires_grad]
        return [{"params": rest}, {"params": backbone, "lr": self.config.optimizer_lr_backbone}]
