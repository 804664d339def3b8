"""One training run as a folder, the same for ``unitachand align train`` and every ablation run::

    <output_dir>/log.jsonl            the trainer's JSON-lines log
    <output_dir>/checkpoints/...      resumable checkpoints (see ``checkpoint``)
    <output_dir>/encoder/             the final encoder (config.json + model.safetensors + layouts/UV
                                      metadata), written only when training completes
    <output_dir>/loss_curves.png

``encoder/`` existing means the run finished, which is what lets an ablation sweep skip finished runs.
"""

import os
import shutil
from pathlib import Path

from lerobot_unitachand.alignment.checkpoint import LAST, MODEL_DIR
from lerobot_unitachand.alignment.config import AlignConfig
from lerobot_unitachand.alignment.data import PairedTensors
from lerobot_unitachand.alignment.figures import loss_curves, read_log
from lerobot_unitachand.alignment.train import LOG_NAME, TrainResult, train

ENCODER_DIR = "encoder"
CURVES_NAME = "loss_curves.png"


def is_main_process() -> bool:
    """False in the other processes of an ``accelerate launch``/``torchrun`` run: only one writes and prints."""
    return int(os.environ.get("RANK", "0")) == 0


def run_training(cfg: AlignConfig, data: PairedTensors, output_dir: str | Path, resume: bool = False) -> TrainResult:
    """``train`` then export the final encoder and the loss curves (by the main process only)."""
    output_dir = Path(output_dir)
    result = train(cfg, data, output_dir, resume=resume)
    if is_main_process():
        tmp = output_dir / f".{ENCODER_DIR}.tmp"
        shutil.rmtree(tmp, ignore_errors=True)
        shutil.copytree(output_dir / "checkpoints" / LAST / MODEL_DIR, tmp)
        shutil.rmtree(output_dir / ENCODER_DIR, ignore_errors=True)
        tmp.rename(output_dir / ENCODER_DIR)
        loss_curves(read_log(output_dir / LOG_NAME), output_dir / CURVES_NAME)
    return result


def resolve_encoder(path: str | Path) -> Path:
    """An encoder folder, given it or a run folder (its ``encoder/``, else its latest checkpoint)."""
    path = Path(path)
    for candidate in (path, path / ENCODER_DIR, path / "checkpoints" / LAST / MODEL_DIR):
        if (candidate / "config.json").is_file():
            return candidate
    raise FileNotFoundError(f"{path} is neither an encoder folder nor a training run with one "
                            f"(looked for config.json in it, {ENCODER_DIR}/ and checkpoints/{LAST}/{MODEL_DIR}/)")


def find_log(encoder_dir: Path) -> Path | None:
    """The training log of the run an encoder folder belongs to (``encoder/`` or a checkpoint's model)."""
    for parent in list(encoder_dir.resolve().parents)[:3]:
        if (parent / LOG_NAME).is_file():
            return parent / LOG_NAME
    return None
