"""Representation learning of UniTacHand (paper §3.2, appendices A.2–A.3, B): encoders E_H/E_R, the shared
head, decoders and domain classifier, the composite loss, paired augmentation, training and artefacts.

Everything works on in-memory tensors (:class:`PairedTensors`) and plain structure descriptors
(:class:`AlignStructure`), so it does not depend on how the dataset is stored. The training entry point is
``lerobot_unitachand.alignment.train.train`` (not re-exported here, so that the name ``train`` keeps meaning
the module).
"""

import importlib

# public name -> submodule; imported on first use, so that ``alignment.config`` (the CLI's option list) does
# not pull in torch
_EXPORTS = {
    "artifact": ["Encoder", "load_encoder", "push_encoder_to_hub", "save_encoder"],
    "augment": ["PairAugmenter"],
    "config": ["AlignConfig", "AugConfig", "LossConfig", "ModelConfig"],
    "data": ["AlignStructure", "PairedTensors"],
    "losses": ["alignment_losses", "info_nce"],
    "model": ["AlignOutputs", "Encoded", "UniTacHandAligner"],
    "retrieval": ["retrieval_metrics"],
    "train": ["NonFiniteLossError", "TrainResult"],
}
_MODULE_OF = {name: module for module, names in _EXPORTS.items() for name in names}
__all__ = sorted(_MODULE_OF)


def __getattr__(name: str):
    if name not in _MODULE_OF:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(importlib.import_module(f"{__name__}.{_MODULE_OF[name]}"), name)
