"""Synthetic episodes of the right shapes for the dataset tests, and a child process for the crash tests.

``python ds_synthetic.py stage|write <stage_dir> <root> <ready_file>`` stages (or writes) episodes and, after
two of them, touches ``ready_file`` and blocks, so that the parent can kill it mid-way deterministically.
"""

import sys
import time
from pathlib import Path

import numpy as np

from lerobot_unitachand.datasets import EpisodeRecord, EpisodeStage, write_dataset
from lerobot_unitachand.tactile.canonical import get_projector

STATE_NAMES = ["arm.j0.pos", "arm.j1.pos", "arm.j2.pos"]
ACTION_NAMES = ["arm.j0.pos", "arm.j1.pos", "hand.index.pos", "hand.thumb_bend.pos"]
N_CRASH_EPISODES = 4


def frames(kind: str, length: int, seed: int, object_id: int = 0, cameras: dict | None = None) -> dict:
    """Arrays (T, ...) of every non-derived key of ``kind`` (derived ones are left to the writer)."""
    rng = np.random.default_rng(seed)
    out = {"observation.object_id": np.full((length, 1), object_id), "observation.category_id": np.full((length, 1), object_id % 2)}
    if kind in ("paired", "human"):
        out["observation.glove.raw"] = rng.integers(0, 4096, (length, 137)).astype(np.float32)
        out["observation.glove.keypoints"] = rng.normal(0, 0.05, (length, 63)).astype(np.float32)
        out["observation.glove.wrist_pose"] = rng.normal(size=(length, 7)).astype(np.float32)
    if kind == "paired":
        out["observation.trajectory"] = np.repeat(np.arange(2), [length // 2, length - length // 2])[:, None] + 10 * seed
    if kind in ("paired", "robot"):
        out["observation.inspire.raw"] = rng.integers(0, 4096, (length, 1062)).astype(np.float32)
        out["observation.inspire.joints"] = rng.uniform(0, 1.5, (length, 6)).astype(np.float32)
    action_dim = 6 if kind == "paired" else len(ACTION_NAMES)
    out["action"] = rng.normal(size=(length, action_dim)).astype(np.float32)
    if kind != "paired":
        out["observation.state"] = rng.normal(size=(length, len(STATE_NAMES))).astype(np.float32)
    for name, cam in (cameras or {}).items():
        h, w, _ = cam["shape"]
        ramp = np.linspace(0, 255, h * w).reshape(1, h, w, 1) + 20 * np.arange(length).reshape(-1, 1, 1, 1)
        out[f"observation.images.{name}"] = (ramp % 256).repeat(3, axis=3).astype(np.uint8)
    return out


def records(kind: str, n: int = 3, length: int = 5, cameras: dict | None = None) -> list[EpisodeRecord]:
    """``n`` episodes; the last one is the validation split."""
    return [EpisodeRecord(frames(kind, length + i, seed=i, object_id=i % 2, cameras=cameras), f"grasp object {i % 2}",
                          {"object": f"obj{i % 2}", "category": f"cat{i % 2}", "seed": i,
                           "split": "val" if i == n - 1 else "train"})
            for i in range(n)]


CAMERAS = {"human": {"scene": {"shape": (24, 32, 3), "dtype": "image"}},
           "robot": {"wrist": {"shape": (32, 32, 3), "dtype": "video"}, "tactile_img": {"shape": (8, 16, 3), "dtype": "image"}},
           "paired": None}


def write_kind(kind: str, root, projector, **kwargs) -> list[EpisodeRecord]:
    """Write ``records(kind)`` with the kind's test cameras at ``root``; return the episodes."""
    episodes = records(kind, cameras=CAMERAS[kind])
    names = {} if kind == "paired" else {"state_names": STATE_NAMES, "action_names": ACTION_NAMES}
    write_dataset(episodes, root, f"local/{kind}", kind, 40, projector, cameras=CAMERAS[kind], progress=False,
                  **names, **kwargs)
    return episodes


def _blocking(records_, ready: Path):
    for i, record in enumerate(records_):
        if i == 2:
            ready.touch()
            time.sleep(120)
        yield record


def main(mode: str, stage_dir: str, root: str, ready: str) -> None:
    episodes = _blocking(records("paired", N_CRASH_EPISODES), Path(ready))
    if mode == "stage":
        stage = EpisodeStage(stage_dir)
        for i, record in enumerate(episodes):
            stage.put(i, record)
    else:
        write_dataset(episodes, root, "local/crash", "paired", 40, get_projector(), progress=False)


if __name__ == "__main__":
    main(*sys.argv[1:])
