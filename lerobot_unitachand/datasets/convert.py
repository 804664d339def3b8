"""Convert a dataset recorded by stock ``lerobot-record`` into a UniTacHand dataset.

``lerobot-record`` can only store robot scalars, which it appends to ``observation.state`` in feature order
(lerobot-0.6.1.md §5). Our robot and teleop plugins name those scalars so that they can be split out again:

- Inspire taxels ``tactile.<patch>_r<row>_c<col>.pos`` (tactile-vector order), hand joints ``hand.<dof>.pos``
  (radians); glove pressures ``glove.p<iii>.pos`` (glove layout order), keypoints ``mocap.kp<ii>_<x|y|z>.pos``
  (hand frame, m), wrist pose ``wrist.<x|y|z|qx|qy|qz|qw>.pos`` (world frame, m + unit quaternion).

All end in ``.pos`` because ``lerobot-rollout`` drops robot scalars that end otherwise (pitfall 4). The
converter takes the named entries out of ``observation.state`` into our keys, keeps the rest as
``observation.state``, derives the pose and compact UV features, and writes through ``write_dataset``.
"""

from pathlib import Path

import numpy as np
import torch
from lerobot.datasets import LeRobotDataset
from lerobot.datasets.io_utils import load_info, load_tasks
from lerobot.utils.constants import DEFAULT_FEATURES

from lerobot_unitachand.datasets.reader import read_columns
from lerobot_unitachand.datasets.schema import (CAMERA_DTYPES, CAMERA_PREFIX, inspire_taxel_names, keypoint_names,
                                                 load_schema)
from lerobot_unitachand.datasets.writer import EpisodeRecord, write_dataset
from lerobot_unitachand.tactile.canonical import TactileProjector, get_projector

STATE, ACTION = "observation.state", "action"
# the keys read out of observation.state (the others are derived, given per episode, or copied)
_STATE_NAMES = {
    "observation.glove.raw": lambda p: [f"glove.p{i:03d}.pos" for i in range(p.glove_layout.n_sensors)],
    "observation.glove.keypoints": lambda p: [f"mocap.{n}.pos" for n in keypoint_names()],
    "observation.glove.wrist_pose": lambda p: [f"wrist.{n}.pos"
                                               for n in load_schema("human").features["observation.glove.wrist_pose"].names],
    "observation.inspire.raw": lambda p: [f"tactile.{n}.pos" for n in inspire_taxel_names(p)],
    "observation.inspire.joints": lambda p: [f"hand.{d}.pos" for d in p.robot.dof_names],
}


def default_name_map(kind: str, projector: TactileProjector | None = None) -> dict[str, list[str]]:
    """Our key -> the ``observation.state`` names our plugins record it under, for the keys of ``kind``."""
    projector = projector or get_projector()
    keys = load_schema(kind).features
    return {key: names(projector) for key, names in _STATE_NAMES.items() if key in keys}


def _split_plan(kind: str, state_names: list[str], name_map: dict[str, list[str]]) -> tuple[dict, list[int]]:
    """Column indices of each mapped key in ``observation.state``, and of the state entries that remain."""
    schema = load_schema(kind)
    readable = [k for k in _STATE_NAMES if k in schema.features]
    unknown = [k for k in name_map if k not in readable]
    needed = [k for k in readable if k not in name_map]
    if unknown or needed:
        raise ValueError(f"name_map: kind {kind!r} reads {readable} from observation.state; "
                         f"unknown keys {unknown}, missing keys {needed}")
    position = {n: i for i, n in enumerate(state_names)}
    plan = {}
    for key, names in name_map.items():
        absent = [n for n in names if n not in position]
        if absent:
            raise ValueError(f"name_map[{key!r}]: {len(absent)} of its {len(names)} names are not in the source "
                             f"observation.state names (first: {absent[:3]}); the state has {len(state_names)} names "
                             f"(first: {state_names[:3]})")
        plan[key] = [position[n] for n in names]
    used = [i for idx in plan.values() for i in idx]
    if len(used) != len(set(used)):
        raise ValueError("name_map: some observation.state names are mapped to more than one key")
    rest = [i for i in range(len(state_names)) if i not in set(used)]
    has_state = STATE in schema.features
    if has_state != bool(rest):
        left = [state_names[i] for i in rest]
        raise ValueError(f"observation.state: kind {kind!r} {'needs' if has_state else 'has no'} task state, but "
                         f"{len(left)} source state names are left after the split (first: {left[:3]})")
    return plan, rest


def convert_recorded(src_root: str | Path, dst_root: str | Path, kind: str, name_map: dict[str, list[str]] | None = None,
                     projector: TactileProjector | None = None, repo_id: str | None = None,
                     episode_meta: list[dict] | None = None, progress: bool = True) -> Path:
    """Write the ``lerobot-record`` dataset at ``src_root`` as a ``kind`` UniTacHand dataset at ``dst_root``.

    ``name_map`` defaults to :func:`default_name_map`. ``episode_meta`` (one dict per source episode) gives
    ``object_id``/``category_id`` (default -1, unknown) and the provenance meta (object, split ...).
    Cameras are decoded and re-encoded (videos lose a generation of quality; images stay exact).
    """
    src_root, projector = Path(src_root), projector or get_projector()
    if not (src_root / "meta" / "info.json").exists():
        raise FileNotFoundError(f"src_root: {src_root} is not a LeRobot dataset (no meta/info.json)")
    info = load_info(src_root)
    if STATE not in info.features or ACTION not in info.features:
        raise ValueError(f"src_root: {src_root} needs 'observation.state' and 'action' features (a lerobot-record "
                         f"dataset), got {sorted(info.features)}")
    cameras = {k[len(CAMERA_PREFIX):]: {"shape": tuple(f["shape"]), "dtype": f["dtype"]}
               for k, f in info.features.items() if k.startswith(CAMERA_PREFIX) and f["dtype"] in CAMERA_DTYPES}
    other = [k for k in info.features if k not in (STATE, ACTION, *DEFAULT_FEATURES, *(CAMERA_PREFIX + c for c in cameras))]
    if other:
        raise ValueError(f"src_root: features {other} are neither observation.state, action nor cameras; a "
                         "lerobot-record dataset has no others (convert them with your own write_dataset call)")
    state_names = list(info.features[STATE]["names"])
    plan, rest = _split_plan(kind, state_names, name_map if name_map is not None else default_name_map(kind, projector))
    episode_meta = episode_meta if episode_meta is not None else [{}] * info.total_episodes
    if len(episode_meta) != info.total_episodes:
        raise ValueError(f"episode_meta: expected {info.total_episodes} dicts (one per source episode), got {len(episode_meta)}")
    takes_action_names = load_schema(kind).features[ACTION].names == "action_names"
    records = _Records(src_root, plan, rest, cameras, episode_meta, kind)
    return write_dataset(
        records, dst_root, repo_id or f"local/{Path(dst_root).name}", kind, info.fps, projector,
        extra_meta={"converted_from": {"root": str(src_root.resolve()), "robot_type": info.robot_type}},
        cameras=cameras, state_names=[state_names[i] for i in rest] if rest else None,
        action_names=list(info.features[ACTION]["names"]) if takes_action_names else None,
        progress=progress, robot_type=info.robot_type)


def _hwc_uint8(image) -> np.ndarray:
    """A decoded camera frame (C, H, W) as (H, W, C) uint8; ``return_uint8`` covers videos, not images."""
    image = image.permute(1, 2, 0)
    return (image if image.dtype == torch.uint8 else (image * 255).round().clamp(0, 255).to(torch.uint8)).numpy()


class _Records:
    """The source episodes as EpisodeRecords, built one at a time (cameras decoded per episode)."""

    def __init__(self, root: Path, plan: dict, rest: list[int], cameras: dict, episode_meta: list[dict], kind: str):
        self.plan, self.rest, self.cameras, self.episode_meta = plan, rest, cameras, episode_meta
        self.keys = load_schema(kind).features
        self.columns = read_columns(root, [STATE, ACTION, "episode_index", "task_index"])
        self.tasks = {int(i): t for t, i in load_tasks(root)["task_index"].items()}
        self.source = LeRobotDataset("local/source", root=root, return_uint8=True) if cameras else None

    def __len__(self) -> int:
        return len(self.episode_meta)

    def __iter__(self):
        for episode, meta in enumerate(self.episode_meta):
            rows = np.flatnonzero(self.columns["episode_index"] == episode)
            state = self.columns[STATE][rows]
            frames = {key: state[:, idx] for key, idx in self.plan.items()}
            if self.rest:
                frames[STATE] = state[:, self.rest]
            frames[ACTION] = self.columns[ACTION][rows]
            meta = dict(meta)
            for key in ("object_id", "category_id"):
                frames[f"observation.{key}"] = np.full((len(rows), 1), int(meta.pop(key, -1)), dtype=np.int64)
            if "observation.trajectory" in self.keys:  # a recorded episode is one demonstration
                frames["observation.trajectory"] = np.full((len(rows), 1), episode, dtype=np.int64)
            for name in self.cameras:
                key = CAMERA_PREFIX + name
                frames[key] = np.stack([_hwc_uint8(self.source[int(i)][key]) for i in rows])
            tasks = {self.tasks[int(i)] for i in self.columns["task_index"][rows]}
            if len(tasks) != 1:
                raise ValueError(f"source episode {episode}: expected one task, got {sorted(tasks)}")
            yield EpisodeRecord(frames, tasks.pop(), {**meta, "source_episode": episode})

