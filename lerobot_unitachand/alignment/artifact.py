"""Trained encoders as folders: ``config.json`` (run config, sensor structure, the caller's layout/UV
metadata verbatim) + ``model.safetensors``. An encoder is only meaningful with the layouts and UV projection
it was trained on, so :func:`load_encoder` can refuse a folder whose metadata differs from the caller's.
"""

import json
from pathlib import Path
from typing import NamedTuple

import draccus
import torch
from huggingface_hub import HfApi
from safetensors.torch import load_file, save_file

from lerobot_unitachand.alignment.config import AlignConfig
from lerobot_unitachand.alignment.data import AlignStructure
from lerobot_unitachand.alignment.model import UniTacHandAligner

CONFIG_NAME = "config.json"
WEIGHTS_NAME = "model.safetensors"
FORMAT = "unitachand-encoder/1"


class Encoder(NamedTuple):
    model: UniTacHandAligner  # in eval mode
    config: AlignConfig
    layouts_meta: dict


def save_encoder(model: UniTacHandAligner, cfg: AlignConfig, directory: str | Path, layouts_meta: dict) -> Path:
    if cfg.model != model.cfg:
        raise ValueError("save_encoder: cfg.model differs from the model's own config (pass the config it was built with)")
    try:
        meta = json.loads(json.dumps(layouts_meta))
    except TypeError as e:
        raise TypeError(f"save_encoder: layouts_meta must be JSON-serialisable ({e})") from None
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    config = {"format": FORMAT, "config": draccus.encode(cfg), "structure": model.structure.to_dict(), "layouts_meta": meta}
    (directory / CONFIG_NAME).write_text(json.dumps(config, indent=2))
    save_file({k: v.detach().contiguous().cpu() for k, v in model.state_dict().items()}, str(directory / WEIGHTS_NAME))
    return directory


def load_encoder(directory: str | Path, expected_layouts_meta: dict | None = None,
                 device: str | torch.device = "cpu") -> Encoder:
    directory = Path(directory)
    stored = read_encoder_config(directory)
    if expected_layouts_meta is not None:
        diff = first_difference(stored["layouts_meta"], json.loads(json.dumps(expected_layouts_meta)), "layouts_meta")
        if diff:
            raise ValueError(f"encoder at {directory} was trained with other layouts: {diff}")
    cfg = draccus.decode(AlignConfig, stored["config"])
    model = UniTacHandAligner(cfg.model, AlignStructure.from_dict(stored["structure"]))
    try:
        model.load_state_dict(load_file(str(directory / WEIGHTS_NAME)), strict=True)
    except RuntimeError as e:
        raise ValueError(f"{directory / WEIGHTS_NAME} does not match its {CONFIG_NAME}: {e}") from None
    return Encoder(model.to(device).eval(), cfg, stored["layouts_meta"])


def read_encoder_config(directory: str | Path) -> dict:
    path = Path(directory) / CONFIG_NAME
    if not path.is_file() or not (Path(directory) / WEIGHTS_NAME).is_file():
        raise FileNotFoundError(f"{directory} is not an encoder folder (needs {CONFIG_NAME} and {WEIGHTS_NAME})")
    stored = json.loads(path.read_text())
    if stored.get("format") != FORMAT:
        raise ValueError(f"{path}: format {stored.get('format')!r}, expected {FORMAT!r}")
    return stored


def push_encoder_to_hub(directory: str | Path, repo_id: str, private: bool = False, token: str | None = None,
                        commit_message: str = "Upload UniTacHand encoder"):
    """Upload an encoder folder as a model repo (created if needed); returns the commit info."""
    read_encoder_config(directory)
    api = HfApi(token=token)
    api.create_repo(repo_id, repo_type="model", private=private, exist_ok=True)
    return api.upload_folder(folder_path=str(directory), repo_id=repo_id, repo_type="model", commit_message=commit_message)


def first_difference(stored, expected, path: str) -> str | None:
    """The first place where two JSON values differ, as ``"path: stored X, expected Y"``; None if equal."""
    if isinstance(stored, dict) and isinstance(expected, dict):
        for key in sorted(set(stored) | set(expected), key=str):
            where = f"{path}[{key!r}]"
            if key not in stored:
                return f"{where}: missing from the encoder, expected {_short(expected[key])}"
            if key not in expected:
                return f"{where}: encoder has {_short(stored[key])}, not in the expected metadata"
            diff = first_difference(stored[key], expected[key], where)
            if diff:
                return diff
        return None
    if isinstance(stored, list) and isinstance(expected, list) and len(stored) == len(expected):
        for i, (s, e) in enumerate(zip(stored, expected)):
            diff = first_difference(s, e, f"{path}[{i}]")
            if diff:
                return diff
        return None
    return None if stored == expected else f"{path}: encoder has {_short(stored)}, expected {_short(expected)}"


def _short(value) -> str:
    text = repr(value)
    return text if len(text) <= 120 else text[:117] + "..."
