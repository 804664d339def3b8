"""Interrupted generation and interrupted writes: nothing claims to be complete, and a rerun finishes."""

import logging
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from ds_synthetic import N_CRASH_EPISODES, records
from lerobot_unitachand.datasets import EpisodeStage, load_paired_arrays, write_dataset

CHILD = Path(__file__).with_name("ds_synthetic.py")


def test_stage_round_trip(tmp_path):
    stage = EpisodeStage(tmp_path / "stage")
    assert stage.indices() == [] and len(stage) == 0
    episodes = records("human", 2)
    stage.put(5, episodes[0])
    stage.put(1, episodes[1])
    assert stage.indices() == [1, 5] and stage.has(5) and not stage.has(0)
    loaded = stage.load(5)
    assert (loaded.task, loaded.meta) == (episodes[0].task, episodes[0].meta)
    for key, value in episodes[0].frames.items():
        np.testing.assert_array_equal(loaded.frames[key], value)
        assert loaded.frames[key].dtype == value.dtype
    stage.put(5, episodes[1])  # replacing is allowed
    assert stage.load(5).task == episodes[1].task
    assert [r.task for r in stage] == [episodes[1].task] * 2
    (stage.dir / ".episode_000007.tmp-1").mkdir()  # an interrupted put: not an episode
    assert stage.indices() == [1, 5]
    stage.clear()
    assert not stage.dir.exists()


def test_stage_errors(tmp_path):
    stage = EpisodeStage(tmp_path)
    with pytest.raises(KeyError, match="episode 3 is not staged"):
        stage.load(3)
    with pytest.raises(ValueError, match=r"index: expected an int >= 0, got -1"):
        stage.put(-1, records("paired", 1)[0])


def _kill_when_ready(mode, tmp_path, sig):
    """Run the child in ``mode`` until it has handled two episodes, then send ``sig``; return the paths."""
    paths = {name: tmp_path / name for name in ("stage", "ds", "ready")}
    child = subprocess.Popen([sys.executable, str(CHILD), mode, *(str(paths[n]) for n in ("stage", "ds", "ready"))],
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                             preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))  # a background shell ignores SIGINT
    return child, paths, sig


def _wait(children):
    for child, paths, sig in children:
        while not paths["ready"].exists():
            assert child.poll() is None, child.stderr.read().decode()[-3000:]
            time.sleep(0.05)
        os.kill(child.pid, sig)
    for child, _, _ in children:
        child.wait(timeout=60)
        child.stderr.close()


def test_killed_processes_leave_no_dataset_and_a_rerun_completes(tmp_path, projector, caplog):
    children = [_kill_when_ready("write", tmp_path / "sigkill", signal.SIGKILL),
                _kill_when_ready("write", tmp_path / "sigint", signal.SIGINT),
                _kill_when_ready("stage", tmp_path / "stage", signal.SIGKILL)]
    _wait(children)
    (_, killed, _), (interrupted_child, interrupted, _), (_, staged, _) = children

    assert not killed["ds"].exists() and Path(f"{killed['ds']}.tmp").exists()  # SIGKILL: only the partial write
    assert interrupted_child.returncode != 0
    assert not interrupted["ds"].exists() and not Path(f"{interrupted['ds']}.tmp").exists()  # SIGINT cleans up

    with caplog.at_level(logging.WARNING, logger="lerobot_unitachand.datasets.writer"):
        write_dataset(records("paired", N_CRASH_EPISODES), killed["ds"], "local/crash", "paired", 40, projector,
                      progress=False)
    assert "left by an interrupted write" in caplog.text
    assert load_paired_arrays(killed["ds"])["episode"].max() == N_CRASH_EPISODES - 1

    # resumed generation: the staged episodes are kept, the rest produced, then written from the stage
    stage = EpisodeStage(staged["stage"])
    assert stage.indices() == [0, 1]
    produced = []
    for i, record in enumerate(records("paired", N_CRASH_EPISODES)):
        if not stage.has(i):
            produced.append(i)
            stage.put(i, record)
    assert produced == [2, 3]
    write_dataset(stage, staged["ds"], "local/crash", "paired", 40, projector, progress=False)
    a, b = load_paired_arrays(killed["ds"]), load_paired_arrays(staged["ds"])
    for key in ("glove", "robot", "uv_robot", "episode", "is_val"):
        np.testing.assert_array_equal(a[key], b[key])
