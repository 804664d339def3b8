"""Representation learning of UniTacHand (paper §3.2, appendices A.2–A.3, B): encoders E_H/E_R, the shared
head, decoders and domain classifier, the composite loss, paired augmentation, training and artefacts.

Everything works on in-memory tensors (:class:`PairedTensors`) and plain structure descriptors
(:class:`AlignStructure`), so it does not depend on how the dataset is stored. The training entry point is
``lerobot_unitachand.alignment.train.train`` (not re-exported here, so that the name ``train`` keeps meaning
the module).
"""

from lerobot_unitachand.alignment.artifact import Encoder, load_encoder, push_encoder_to_hub, save_encoder
from lerobot_unitachand.alignment.augment import PairAugmenter
from lerobot_unitachand.alignment.config import AlignConfig, AugConfig, LossConfig, ModelConfig
from lerobot_unitachand.alignment.data import AlignStructure, PairedTensors
from lerobot_unitachand.alignment.losses import alignment_losses, info_nce
from lerobot_unitachand.alignment.model import AlignOutputs, Encoded, UniTacHandAligner
from lerobot_unitachand.alignment.retrieval import retrieval_metrics
from lerobot_unitachand.alignment.train import NonFiniteLossError, TrainResult

__all__ = [
    "AlignConfig", "AlignOutputs", "AlignStructure", "AugConfig", "Encoded", "Encoder", "LossConfig", "ModelConfig",
    "NonFiniteLossError", "PairAugmenter", "PairedTensors", "TrainResult", "UniTacHandAligner", "alignment_losses",
    "info_nce", "load_encoder", "push_encoder_to_hub", "retrieval_metrics", "save_encoder",
]
