"""Hyperparameters of the alignment stage (paper §3.2, appendix A.2–A.3), as draccus dataclasses.

Every value has a default equal to the paper's recipe, so ``draccus.parse(AlignConfig, args=[...])`` works
from the command line and ``AlignConfig()`` is the paper. The sensor structure (regions, patches, finger
groups) is *not* here: it comes with the data (:class:`~lerobot_unitachand.alignment.data.AlignStructure`).
"""

from dataclasses import dataclass, field, fields
from typing import Literal

TactileStream = Literal["partitioned", "uv_cnn"]
ReconTarget = Literal["uv", "raw"]
Decoders = Literal["dual", "human", "robot", "none"]


def _conv_specs() -> dict[str, list[list[int]]]:
    # A.2: patch shape "RxC" -> conv layers [C_out, kernel, stride].
    standard = [[1, 3, 2], [2, 2, 1]]
    return {"3x3": [[1, 2, 1]], "12x8": standard, "10x8": standard, "8x14": [[1, 4, 2], [2, 2, 1]]}


@dataclass
class ModelConfig:
    """Architecture (A.2). Lists are layer output widths; every MLP is Linear layers with ReLU between them
    and a linear last layer (LeakyReLU for the domain classifier)."""

    # "partitioned": A.2's region MLPs (glove) / patch CNNs (Inspire) on the raw vectors.
    # "uv_cnn": §3.2's variant, a small CNN over a dense UV image of each domain (uv_image_size²).
    tactile_stream: TactileStream = "partitioned"
    # Reconstruct the compact UV vectors ("uv", the paper) or the raw glove/Inspire vectors ("raw", App. B).
    recon_target: ReconTarget = "uv"
    # Which decoders exist: both (paper), one domain only (App. B), or none ("w/o UV decoder", Fig. heatmaps).
    decoders: Decoders = "dual"
    # Contrastive-VAE baseline (Fig. ablation): encoders emit (mu, log sigma^2) of the fused feature.
    variational: bool = False

    finger_branch_dims: list[int] = field(default_factory=lambda: [8, 4])
    palm_branch_dims: list[int] = field(default_factory=lambda: [16, 8, 8])
    robot_conv_specs: dict[str, list[list[int]]] = field(default_factory=_conv_specs)
    pool_size: int = 4  # adaptive average pooling of every CNN branch (patch and UV-image) to pool × pool
    tactile_mix_hidden: list[int] = field(default_factory=lambda: [128])
    tactile_dim: int = 64

    # uv_cnn stream (the paper gives no sizes): stride-2 3x3 convs of these widths over an S×S UV image
    uv_image_size: int = 64
    uv_cnn_channels: list[int] = field(default_factory=lambda: [8, 16, 32])

    human_pose_hidden: list[int] = field(default_factory=lambda: [64, 32, 64])
    robot_pose_hidden: list[int] = field(default_factory=lambda: [32, 64])
    pose_dim: int = 32

    fusion_hidden: list[int] = field(default_factory=lambda: [128])
    fused_dim: int = 64
    head_hidden: list[int] = field(default_factory=lambda: [128, 128])
    latent_dim: int = 32
    decoder_hidden: list[int] = field(default_factory=lambda: [128, 256])
    classifier_hidden: list[int] = field(default_factory=lambda: [128, 64, 32, 16])  # LeakyReLU(0.2) between
    grl_scale: float = 1.0

    def __post_init__(self):
        _check_choice(self, "tactile_stream", TactileStream)
        _check_choice(self, "recon_target", ReconTarget)
        _check_choice(self, "decoders", Decoders)


@dataclass
class LossConfig:
    """Loss weights (A.3). ``kl_weight`` only matters for ``ModelConfig.variational``."""

    temperature: float = 0.1
    rec_weight: float = 1.0
    adv_weight: float = 0.5
    kl_weight: float = 1e-3


@dataclass
class AugConfig:
    """Augmentation (§3.2, A.3). Probabilities are per sample; set the interpolation ones to 0 for
    "w/o Linear Aug" and all of them to 0 for "w/o Aug" (App. B)."""

    p_interp_full: float = 0.4  # whole-frame paired interpolation
    p_interp_fingers: float = 0.4  # interpolation of a random non-empty subset of fingers only
    finger_prob: float = 0.5  # chance that each further finger joins the subset
    p_noise: float = 1.0
    noise_std: float = 0.03
    p_dropout: float = 1.0
    dropout_rate: float = 0.005

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name != "noise_std" and not 0.0 <= value <= 1.0:
                raise ValueError(f"AugConfig.{f.name} must be a probability in [0, 1], got {value}")
        if self.p_interp_full + self.p_interp_fingers > 1.0:
            raise ValueError(
                f"AugConfig.p_interp_full + p_interp_fingers must be <= 1, got {self.p_interp_full} + {self.p_interp_fingers}"
            )


@dataclass
class AlignConfig:
    """The whole alignment run. ``val_every``/``checkpoint_every`` count epochs; the last epoch always
    validates and checkpoints."""

    model: ModelConfig = field(default_factory=ModelConfig)
    loss: LossConfig = field(default_factory=LossConfig)
    aug: AugConfig = field(default_factory=AugConfig)
    lr: float = 5e-5
    weight_decay: float = 1e-5
    batch_size: int = 1024
    epochs: int = 200
    seed: int = 0
    val_every: int = 1
    checkpoint_every: int = 20
    retrieval_window: int = 2  # ±frames counted as a correct match in validation retrieval
    device: str = "cpu"
    # CPU threads while training (0: leave torch's setting). On a shared 2-core machine 1 is the safe choice:
    # with the cores busy, 2 OpenMP threads made a step ~10x slower than 1 thread.
    num_threads: int = 0

    def __post_init__(self):
        for name in ("batch_size", "epochs", "val_every", "checkpoint_every"):
            if getattr(self, name) < 1:
                raise ValueError(f"AlignConfig.{name} must be >= 1, got {getattr(self, name)}")


def _check_choice(cfg, name: str, literal) -> None:
    value = getattr(cfg, name)
    if value not in literal.__args__:
        raise ValueError(f"{type(cfg).__name__}.{name} must be one of {literal.__args__}, got {value!r}")
