"""``unitachand_act``: ACT with the tactile representation as its own encoder token(s) (one-shot task).

Defaults follow the paper's one-shot manipulation policy (appendix C, "Implementation details"): RGB +
tactile + 6 arm joints -> 6 arm joints, chunk 16, lr 1e-5, ResNet-18 image encoder, and "hidden dim 64" read
as the width of the whole policy network: ``dim_model`` 64 (4 heads of 16, feed-forward 256 = 4x) and a
tactile MLP of hidden width 64. LeRobot's ACT sizes (512 / 8 / 3200) are a flag away. Batch 120 is a
training setting (``--batch_size``, in ``policies/configs/oneshot_*.json``).
"""

from dataclasses import dataclass, field

from lerobot.configs import PreTrainedConfig

from .tactile_config import TactilePolicyConfig

MIN_IMAGE_SIDE = 32  # ResNet-18 strides by 32: smaller images give no feature cell to attend to


@PreTrainedConfig.register_subclass("unitachand_act")
@dataclass
class UniTacHandACTConfig(TactilePolicyConfig):
    # Vision: ResNet-18 shared by all cameras; weights only from a local file (torchvision state dict,
    # .pth or .safetensors), random init otherwise.
    pretrained_backbone_weights: str | None = None
    replace_final_stride_with_dilation: bool = False
    # Tactile: MLP(tactile) -> n_tactile_tokens encoder tokens
    n_tactile_tokens: int = 1
    tactile_hidden_dims: list[int] = field(default_factory=lambda: [64])
    # Transformer (ACTEncoder / ACTDecoder read these names)
    pre_norm: bool = False
    dim_model: int = 64
    n_heads: int = 4
    dim_feedforward: int = 256
    feedforward_activation: str = "relu"
    n_encoder_layers: int = 4
    n_decoder_layers: int = 1
    # CVAE
    use_vae: bool = True
    latent_dim: int = 32
    n_vae_encoder_layers: int = 4
    kl_weight: float = 10.0
    dropout: float = 0.1
    # Inference: exponential temporal ensembling over overlapping chunks (needs n_action_steps = 1)
    temporal_ensemble_coeff: float | None = None

    optimizer_lr: float = 1e-5
    optimizer_weight_decay: float = 1e-4
    optimizer_lr_backbone: float = 1e-5

    requires_tactile = False  # R-Visual-Only is tactile_representation=none
    uses_images = True

    def __post_init__(self):
        super().__post_init__()
        if self.temporal_ensemble_coeff is not None and self.n_action_steps != 1:
            raise ValueError(f"n_action_steps: temporal ensembling queries the policy every step, so it must be 1, got "
                             f"{self.n_action_steps}")
        if self.dim_model % self.n_heads:
            raise ValueError(f"dim_model: must be divisible by n_heads = {self.n_heads}, got {self.dim_model}")
        if self.n_tactile_tokens < 1:
            raise ValueError(f"n_tactile_tokens: expected >= 1, got {self.n_tactile_tokens}")

    def validate_features(self) -> None:
        super().validate_features()
        for key, ft in self.image_features.items():
            c, h, w = ft.shape
            if c != 3 or min(h, w) < MIN_IMAGE_SIDE:
                raise ValueError(f"{key}: the ResNet-18 backbone takes RGB images of shape (3, H, W) with H, W >= "
                                 f"{MIN_IMAGE_SIDE}, got {tuple(ft.shape)} (channels first)")
        if not self.image_features and self.tactile_representation == "none":
            raise ValueError("input_features: unitachand_act needs a camera (observation.images.*) or tactile input, "
                             "got neither (tactile_representation='none' and no camera in the data)")
