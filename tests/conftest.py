"""Fixtures shared across test packages: a small simulated paired dataset, made once per session."""

import pytest

SMALL_PAIRED_TRAJECTORIES = 36


@pytest.fixture(scope="session")
def paired_dataset(tmp_path_factory):
    """A paired LeRobot dataset from ``unitachand sim paired`` (36 demonstrations, seed 7), built once.

    Tests must not modify it; copy it first if they need to."""
    from lerobot_unitachand.cli.main import main

    out = tmp_path_factory.mktemp("paired") / "paired36"
    assert main(["sim", "paired", "--trajectories", str(SMALL_PAIRED_TRAJECTORIES), "--seed", "7", "--out", str(out)]) == 0
    return out


@pytest.fixture
def one_torch_thread():
    """Run a test on one torch thread (tiny models: as fast, and immune to OpenMP spin-waits), then restore."""
    import torch

    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)
