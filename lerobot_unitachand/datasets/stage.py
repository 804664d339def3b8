"""Crash-safe staging of generated episodes, so that a long generation resumes where it stopped.

Each episode is a folder ``episode_<index>/`` holding ``frames.npz`` (the arrays) and ``record.json`` (task and
meta). It is written under a temporary name and renamed into place, so an episode is either fully staged or
absent; leftovers of an interrupted ``put`` are ignored and replaced.
"""

import json
import os
import re
import shutil
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from lerobot_unitachand.datasets.record import EpisodeRecord

_NAME = re.compile(r"^episode_(\d{6})$")


class EpisodeStage:
    def __init__(self, directory: str | Path):
        self.dir = Path(directory)

    def _path(self, index: int) -> Path:
        if isinstance(index, bool) or not isinstance(index, (int, np.integer)) or index < 0:
            raise ValueError(f"index: expected an int >= 0, got {index!r}")
        return self.dir / f"episode_{int(index):06d}"

    def put(self, index: int, record: EpisodeRecord) -> None:
        """Stage ``record`` as episode ``index`` atomically (replacing a staged one)."""
        final = self._path(index)
        tmp = self.dir / f".{final.name}.tmp-{os.getpid()}"
        shutil.rmtree(tmp, ignore_errors=True)
        tmp.mkdir(parents=True)
        np.savez(tmp / "frames.npz", **{k: np.asarray(v) for k, v in record.frames.items()})
        (tmp / "record.json").write_text(json.dumps({"task": record.task, "meta": record.meta}))
        if final.exists():
            shutil.rmtree(final)
        tmp.rename(final)

    def has(self, index: int) -> bool:
        return self._path(index).is_dir()

    def load(self, index: int) -> EpisodeRecord:
        path = self._path(index)
        if not path.is_dir():
            raise KeyError(f"episode {index} is not staged in {self.dir}")
        with np.load(path / "frames.npz", allow_pickle=False) as npz:
            frames = {k: npz[k] for k in npz.files}
        record = json.loads((path / "record.json").read_text())
        return EpisodeRecord(frames, record["task"], record["meta"])

    def indices(self) -> list[int]:
        if not self.dir.is_dir():
            return []
        return sorted(int(m.group(1)) for p in self.dir.iterdir() if (m := _NAME.match(p.name)))

    def __iter__(self) -> Iterator[EpisodeRecord]:
        """The staged episodes in index order, loaded one at a time: ``write_dataset(stage, ...)``."""
        return (self.load(i) for i in self.indices())

    def __len__(self) -> int:
        return len(self.indices())

    def clear(self) -> None:
        shutil.rmtree(self.dir, ignore_errors=True)
