"""Training checkpoints, laid out like LeRobot's::

    checkpoints/<step:06d>/pretrained_model/   an encoder folder (artifact.save_encoder), loadable on its own
    checkpoints/<step:06d>/training_state/     optimizer_state.safetensors, optimizer_param_groups.json,
                                               rng_state.safetensors, training_step.json
    checkpoints/last -> <step:06d>

A checkpoint is written to a temporary folder and renamed into place, so an interruption while saving never
leaves a half-written ``last``.
"""

import json
import os
import shutil
from pathlib import Path

import torch
from safetensors.torch import load_file, save_file

from lerobot_unitachand.alignment.artifact import save_encoder
from lerobot_unitachand.alignment.config import AlignConfig
from lerobot_unitachand.alignment.model import UniTacHandAligner

LAST = "last"
MODEL_DIR = "pretrained_model"
STATE_DIR = "training_state"


def save_checkpoint(root: Path, step: int, model: UniTacHandAligner, cfg: AlignConfig, layouts_meta: dict,
                    optimizer: torch.optim.Optimizer, rng: dict[str, torch.Tensor], info: dict) -> Path:
    """``info`` (JSON) is stored next to the step, e.g. what resuming must check."""
    root.mkdir(parents=True, exist_ok=True)
    final, tmp = root / f"{step:06d}", root / f".tmp-{step:06d}"
    shutil.rmtree(tmp, ignore_errors=True)
    save_encoder(model, cfg, tmp / MODEL_DIR, layouts_meta)
    state = tmp / STATE_DIR
    state.mkdir()
    tensors, param_groups = _flatten_optimizer(optimizer.state_dict())
    save_file(tensors, str(state / "optimizer_state.safetensors"))
    (state / "optimizer_param_groups.json").write_text(json.dumps(param_groups, indent=2))
    save_file({k: v.cpu() for k, v in rng.items()}, str(state / "rng_state.safetensors"))
    (state / "training_step.json").write_text(json.dumps({"step": step, **info}, indent=2))
    if final.exists():
        shutil.rmtree(final)
    tmp.rename(final)
    link = root / f".{LAST}.tmp"
    link.unlink(missing_ok=True)
    link.symlink_to(final.name)
    os.replace(link, root / LAST)
    return final


def load_training_state(checkpoint: Path, optimizer: torch.optim.Optimizer) -> tuple[dict, dict[str, torch.Tensor]]:
    """Restore ``optimizer`` in place; return (training_step.json, RNG states)."""
    state = checkpoint / STATE_DIR
    flat = load_file(str(state / "optimizer_state.safetensors"))
    param_groups = json.loads((state / "optimizer_param_groups.json").read_text())
    optimizer.load_state_dict(_unflatten_optimizer(flat, param_groups))
    return json.loads((state / "training_step.json").read_text()), load_file(str(state / "rng_state.safetensors"))


def _flatten_optimizer(sd: dict) -> tuple[dict[str, torch.Tensor], dict]:
    tensors, scalars = {}, {}
    for pid, entries in sd["state"].items():
        for key, value in entries.items():
            if isinstance(value, torch.Tensor):
                tensors[f"{pid}.{key}"] = value.detach().contiguous().cpu()
            else:
                scalars[f"{pid}.{key}"] = value
    return tensors, {"param_groups": sd["param_groups"], "scalars": scalars}


def _unflatten_optimizer(tensors: dict[str, torch.Tensor], meta: dict) -> dict:
    state: dict[int, dict] = {}
    for name, value in [*tensors.items(), *meta["scalars"].items()]:
        pid, key = name.split(".", 1)
        state.setdefault(int(pid), {})[key] = value
    return {"state": state, "param_groups": meta["param_groups"]}
