"""Shared fixtures: the projector and one small dataset of each kind, written once per session (read-only)."""

import pytest

from ds_synthetic import write_kind
from lerobot_unitachand.tactile.canonical import get_projector


@pytest.fixture(scope="session")
def projector():
    return get_projector()


@pytest.fixture(scope="session")
def written(tmp_path_factory, projector):
    """kind -> (root, the episodes written there)."""
    out = {}
    for kind in ("paired", "human", "robot"):
        root = tmp_path_factory.mktemp("written") / kind
        out[kind] = (root, write_kind(kind, root, projector, extra_meta={"generator": "ds_synthetic"}))
    return out
