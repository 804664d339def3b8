"""Fixtures of the alignment CLI tests: one small model trained and evaluated through the CLI, reused."""

import json

import pytest

from align_cli import TINY, cli


@pytest.fixture(autouse=True)
def _one_thread(one_torch_thread):
    """Tiny models: one thread is as fast, and immune to OpenMP spin-waits on a busy machine."""


@pytest.fixture(scope="session")
def trained_run(paired_dataset, tmp_path_factory):
    run = tmp_path_factory.mktemp("align_cli") / "run"
    code, _ = cli("align", "train", "--dataset", paired_dataset, "--output_dir", run, *TINY)
    assert code == 0
    return run


@pytest.fixture(scope="session")
def evaluation(trained_run, paired_dataset, tmp_path_factory):
    """(output folder, the --json report printed on stdout)."""
    out = tmp_path_factory.mktemp("align_eval")
    code, stdout = cli("align", "eval", trained_run, "--dataset", paired_dataset, "--out", out, "--json",
                       "--tsne_frames", 300, "--num_threads", 1)
    assert code == 0
    return out, json.loads(stdout)
