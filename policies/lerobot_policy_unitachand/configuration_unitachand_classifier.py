"""``unitachand_classifier``: tactile object classifier (ObjectClassification, 10 categories).

LeRobot's interface is a float action, so the class is one: the dataset's ``action`` is the one-hot vector
of the category (``n_classes`` wide), training is cross-entropy against its argmax, and ``select_action``
returns the class probabilities (argmax = predicted category; an env or script takes the argmax). Actions
are not normalised (``ACTION: IDENTITY``), so what is stored is what is learnt and returned. Hidden widths
are not in the paper's table; two layers of 256 like CompliantControl's policy.
"""

from dataclasses import dataclass, field

from lerobot.configs import NormalizationMode, PreTrainedConfig

from .tactile_config import TactilePolicyConfig


@PreTrainedConfig.register_subclass("unitachand_classifier")
@dataclass
class TactileClassifierConfig(TactilePolicyConfig):
    chunk_size: int = 1
    n_action_steps: int = 1
    n_classes: int = 10
    hidden_dims: list[int] = field(default_factory=lambda: [256, 256])
    use_state: bool = False
    normalization_mapping: dict[str, NormalizationMode] = field(default_factory=lambda: {
        "VISUAL": NormalizationMode.MEAN_STD, "STATE": NormalizationMode.MEAN_STD, "ACTION": NormalizationMode.IDENTITY})

    def validate_features(self) -> None:
        super().validate_features()
        if self.chunk_size != 1 or self.action_dim != self.n_classes:
            raise ValueError(f"action: unitachand_classifier expects a one-hot action of n_classes = {self.n_classes} "
                             f"values and chunk_size 1, got shape {tuple(self.output_features['action'].shape)} and "
                             f"chunk_size {self.chunk_size}")
