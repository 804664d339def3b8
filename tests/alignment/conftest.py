"""Fixtures of the alignment tests; the synthetic data lives in ``align_synthetic``."""

import pytest

from align_synthetic import make_structure
from lerobot_unitachand.alignment import AlignStructure


@pytest.fixture(autouse=True)
def _one_thread(one_torch_thread):
    """Tiny models: one thread is as fast, and immune to OpenMP spin-waits on a busy machine."""


@pytest.fixture
def structure() -> AlignStructure:
    return make_structure()
