"""Write UniTacHand datasets through LeRobot's own recording path (``create``/``add_frame``/``save_episode``).

The dataset is written into ``<root>.tmp`` and renamed to ``<root>`` only once LeRobot has finalized it and our
metadata, layout copies and card are in place: a folder named ``<root>`` is always a complete dataset.
"""

import json
import logging
import shutil
from collections.abc import Iterable
from contextlib import contextmanager, suppress
from pathlib import Path

import datasets as hf_datasets
import numpy as np
from lerobot.datasets import LeRobotDataset
from tqdm import tqdm

from lerobot_unitachand import __version__
from lerobot_unitachand.datasets.card import write_card
from lerobot_unitachand.datasets.record import EpisodeRecord  # noqa: F401 - the writer's input type, re-exported
from lerobot_unitachand.datasets.meta import FORMAT, FORMAT_VERSION, copy_layouts, write_meta
from lerobot_unitachand.datasets.schema import DTYPES, build_features, derive_missing, load_schema, validate_episode
from lerobot_unitachand.tactile.canonical import TactileProjector

log = logging.getLogger(__name__)
SPLITS = ("train", "val")
RESERVED_META = ("format", "format_version", "kind", "fps", "repo_id", "package_version", "projection", "episodes",
                 "split", "objects")


def partial_path(root: str | Path) -> Path:
    """Where a dataset is written before it is complete."""
    root = Path(root)
    return root.with_name(root.name + ".tmp")


def write_dataset(episodes: Iterable[EpisodeRecord], root: str | Path, repo_id: str, kind: str, fps: int,
                  projector: TactileProjector, extra_meta: dict | None = None, cameras: dict | None = None,
                  state_names: list[str] | None = None, action_names: list[str] | None = None,
                  progress: bool = True, robot_type: str | None = None) -> Path:
    """Write ``episodes`` as a ``kind`` dataset at ``root`` (which must not exist); return ``root``.

    ``extra_meta`` goes into ``meta/unitachand.json`` next to our fields; ``robot_type`` defaults to the
    schema's. An interrupted write leaves only ``<root>.tmp``, removed by the next call.
    """
    root = Path(root)
    if isinstance(fps, bool) or not isinstance(fps, int) or fps <= 0:
        raise ValueError(f"fps: expected a positive int, got {fps!r}")
    if root.exists():
        raise FileExistsError(f"root: {root} already exists; pick a new dataset folder or delete this one")
    clash = sorted(set(extra_meta or {}) & set(RESERVED_META))
    if clash:
        raise ValueError(f"extra_meta: keys {clash} are reserved by meta/unitachand.json; rename them")
    features = build_features(kind, projector, state_names, action_names, cameras)
    tmp = partial_path(root)
    if tmp.exists():
        log.warning("removing %s, left by an interrupted write", tmp)
        shutil.rmtree(tmp)
    ds = None
    try:
        ds = LeRobotDataset.create(repo_id, fps, features, root=tmp, robot_type=robot_type or load_schema(kind).robot_type,
                                   use_videos=any(f["dtype"] == "video" for f in features.values()))
        with _hf_progress_off():
            entries = _record(ds, episodes, kind, features, projector, progress)
        _check_stats(tmp, features)
        write_meta(tmp, {"format": FORMAT, "format_version": FORMAT_VERSION, "kind": kind, "fps": fps,
                         "repo_id": repo_id, "package_version": __version__, "projection": projector.metadata(),
                         "episodes": entries, "split": {s: [e["episode_index"] for e in entries if e["split"] == s]
                                                        for s in SPLITS},
                         "objects": _objects(entries), **(extra_meta or {})})
        copy_layouts(tmp, projector)
        write_card(tmp, repo_id)
    except BaseException:
        if ds is not None:  # else LeRobot's writer finalizes on garbage collection, recreating files in tmp
            with suppress(Exception):
                ds.finalize()
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    tmp.rename(root)
    return root


@contextmanager
def _hf_progress_off():
    """save_episode runs a ``datasets`` map per episode whose progress bar would drown ours."""
    enabled = hf_datasets.is_progress_bar_enabled()
    hf_datasets.disable_progress_bars()
    try:
        yield
    finally:
        if enabled:
            hf_datasets.enable_progress_bars()


def _record(ds: LeRobotDataset, episodes, kind, features, projector, progress) -> list[dict]:
    """Feed every episode through add_frame/save_episode, then finalize; return the per-episode metadata."""
    entries = []
    total = len(episodes) if hasattr(episodes, "__len__") else None
    bar = tqdm(episodes, total=total, desc=f"writing {kind} dataset", unit="episode", disable=not progress)
    for index, record in enumerate(bar):
        where = f"episode {index}"
        frames, length = validate_episode(features, derive_missing(kind, record.frames, projector, where), where)
        entries.append(_entry(index, record, length, frames, where))
        for t in range(length):
            ds.add_frame({**{k: v[t] for k, v in frames.items()}, "task": record.task})
        ds.save_episode()
        bar.set_postfix(frames=ds.meta.total_frames)
    ds.finalize()
    if not entries:
        raise ValueError("episodes: expected at least one EpisodeRecord, got none")
    return entries


def _entry(index: int, record: EpisodeRecord, length: int, frames: dict, where: str) -> dict:
    if not isinstance(record.task, str) or not record.task:
        raise ValueError(f"{where}: task: expected a non-empty string, got {record.task!r}")
    try:
        meta = json.loads(json.dumps(record.meta))
    except (TypeError, ValueError) as e:
        raise ValueError(f"{where}: meta must be JSON-serialisable ({e})") from None
    split = meta.get("split", "train")
    if split not in SPLITS:
        raise ValueError(f"{where}: meta['split']: expected one of {list(SPLITS)}, got {split!r}")
    ids = {k: sorted(int(i) for i in np.unique(frames[f"observation.{k}"])) for k in ("object_id", "category_id")}
    return {**meta, "episode_index": index, "task": record.task, "length": length, "split": split,
            "object_ids": ids["object_id"], "category_ids": ids["category_id"]}


def _objects(entries: list[dict]) -> dict[str, dict]:
    """Object id -> name, category and episodes; names come from episodes that touch a single object."""
    objects: dict[str, dict] = {}
    for e in entries:
        single = len(e["object_ids"]) == 1 and len(e["category_ids"]) == 1
        for oid in e["object_ids"]:
            obj = objects.setdefault(str(oid), {"name": None, "category": None, "category_id": None, "episodes": []})
            obj["episodes"].append(e["episode_index"])
            if not single:
                continue
            for field_, value in (("name", e.get("object")), ("category", e.get("category")),
                                  ("category_id", e["category_ids"][0])):
                if value is not None and obj[field_] not in (None, value):
                    raise ValueError(f"episode {e['episode_index']}: object {oid} has {field_} {value!r}, but an "
                                     f"earlier episode gave {obj[field_]!r}")
                obj[field_] = obj[field_] if value is None else value
    return objects


def _check_stats(root: Path, features: dict) -> None:
    """LeRobot computes stats per episode and aggregates them at save time; make sure every vector got them."""
    stats = json.loads((root / "meta" / "stats.json").read_text())
    missing = [k for k, f in features.items() if f["dtype"] in DTYPES and k not in stats]
    if missing:
        raise RuntimeError(f"LeRobot wrote no stats for {missing} in {root / 'meta' / 'stats.json'}")
