"""Fixtures of the alignment tests; the synthetic data lives in ``align_synthetic``."""

import pytest
import torch

from align_synthetic import make_structure
from lerobot_unitachand.alignment import AlignStructure


@pytest.fixture(autouse=True)
def _one_thread():
    """These models are tiny: one thread is as fast, and immune to OpenMP spin-waits on a busy machine."""
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)


@pytest.fixture
def structure() -> AlignStructure:
    return make_structure()
