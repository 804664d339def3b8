"""Session fixtures of the policy tests: a tiny trained encoder and tiny task datasets (read-only)."""

import json
import shutil

import pytest
import torch

from policy_data import write_task_dataset

CAMERA = {"front": {"shape": (64, 64, 3), "dtype": "image"}}


@pytest.fixture(autouse=True)
def _one_thread():
    """Tiny models: one thread is as fast, and immune to OpenMP spin-waits when the cores are shared (with
    two threads a training step measured 3-25x slower on a busy 2-core machine). Subprocesses get
    OMP_NUM_THREADS=1 (lerobot_cli)."""
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)


@pytest.fixture(scope="session")
def encoder_dir(paired_dataset, tmp_path_factory):
    """An encoder artifact trained for one epoch on the session's paired dataset (Python API)."""
    from lerobot_unitachand.alignment.config import AlignConfig
    from lerobot_unitachand.alignment.paired_data import paired_tensors
    from lerobot_unitachand.alignment.train import train
    from lerobot_unitachand.tactile.canonical import get_projector

    cfg = AlignConfig(epochs=1, batch_size=256, seed=0, num_threads=1)
    return train(cfg, paired_tensors(paired_dataset, get_projector()), tmp_path_factory.mktemp("encoder")).encoder_dir


@pytest.fixture(scope="session")
def task_data(paired_dataset, tmp_path_factory):
    """name -> dataset root: human (3 episodes) and robot (2) with a 64x64 camera, and their mix with one
    robot episode repeated twice (the one-shot setting)."""
    from lerobot_unitachand.cli.main import main

    base = tmp_path_factory.mktemp("task_data")
    roots = {"human": write_task_dataset(base / "human", paired_dataset, "human", n=3, cameras=CAMERA),
             "robot": write_task_dataset(base / "robot", paired_dataset, "robot", n=2, cameras=CAMERA, seed=1)}
    assert main(["dataset", "mix", "--human", str(roots["human"]), "--robot", str(roots["robot"]), "--robot-episodes", "1",
                 "--robot-weight", "2", "--out", str(base / "mixed")]) == 0
    return {**roots, "mixed": base / "mixed"}


@pytest.fixture
def foreign_encoder(encoder_dir, tmp_path):
    """A copy of the encoder that claims another projection (e.g. trained on other layouts)."""
    folder = shutil.copytree(encoder_dir, tmp_path / "foreign_encoder")
    config = json.loads((folder / "config.json").read_text())
    config["layouts_meta"]["projection"].update(fingerprint="deadbeef", compact_dim=391)
    (folder / "config.json").write_text(json.dumps(config))
    return folder
