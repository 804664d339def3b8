"""Human + robot demonstrations as ONE dataset in the ``mixed`` schema, for co-training (paper §4, one-shot).

Stock ``lerobot-train`` trains on a single dataset (0.6.1 has no multi-dataset mode), so the mixture is
materialised: every frame carries both domains' tactile and pose keys, the absent domain's as zeros with a
validity mask of 0, and ``observation.domain`` tells the policy's preprocessor which encoder a frame takes.
The robot share is set by *repeating* robot episodes (``robot_weight`` copies each), since the sampler draws
frames uniformly; ``robot_episodes`` keeps only the first N training episodes of the robot data (N = 1 is the
paper's one-shot setting). Both, and the resulting frame shares, go to ``meta/unitachand.json["mix"]`` and
the dataset card.
"""

from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from lerobot.datasets import LeRobotDataset
from lerobot.datasets.io_utils import load_info

from lerobot_unitachand.datasets.convert import _hwc_uint8
from lerobot_unitachand.datasets.meta import portable_projection_config, read_meta
from lerobot_unitachand.datasets.reader import check_projection, read_columns
from lerobot_unitachand.datasets.record import EpisodeRecord
from lerobot_unitachand.datasets.schema import CAMERA_PREFIX, build_features
from lerobot_unitachand.datasets.writer import write_dataset
from lerobot_unitachand.tactile.canonical import get_projector

# domain -> (its keys in the mixed schema, validity mask key, observation.domain value)
DOMAIN_KEYS = {
    "human": (("observation.glove.raw", "observation.glove.pose", "observation.uv.human"),
              "observation.glove.valid", 0),
    "robot": (("observation.inspire.raw", "observation.inspire.joints", "observation.uv.robot"),
              "observation.inspire.valid", 1),
}
COMMON_KEYS = ("observation.object_id", "observation.category_id", "observation.state", "action")
_ENTRY_FIELDS = ("episode_index", "task", "length", "object_ids", "category_ids")  # recomputed by the writer


@dataclass
class _Source:
    root: Path
    domain: str  # "human" / "robot"
    meta: dict
    features: dict
    fps: int

    @property
    def cameras(self) -> dict:
        return {k[len(CAMERA_PREFIX):]: {"shape": tuple(f["shape"]), "dtype": f["dtype"]}
                for k, f in self.features.items() if k.startswith(CAMERA_PREFIX)}

    def names(self, key: str) -> list[str]:
        return list(self.features[key]["names"])


def mix_datasets(human: list[str | Path], robot: list[str | Path], out: str | Path, robot_weight: int = 1,
                 robot_episodes: int | None = None, repo_id: str | None = None, progress: bool = True) -> Path:
    """Write ``human`` and ``robot`` UniTacHand datasets as one ``mixed`` dataset at ``out``; return ``out``."""
    if not human or not robot:
        raise ValueError(f"mix: expected at least one human and one robot dataset, got {len(human)} human and "
                         f"{len(robot)} robot")
    if isinstance(robot_weight, bool) or not isinstance(robot_weight, int) or robot_weight < 1:
        raise ValueError(f"robot_weight: expected an int >= 1 (copies of each robot episode), got {robot_weight!r}")
    if robot_episodes is not None and robot_episodes < 1:
        raise ValueError(f"robot_episodes: expected >= 1 or None (all), got {robot_episodes}")
    sources = [_open(r, "human") for r in human] + [_open(r, "robot") for r in robot]
    projector = get_projector(portable_projection_config(sources[0].root))
    for s in sources:
        check_projection(s.meta, projector)
    _check_compatible(sources)
    chosen = _robot_selection([s for s in sources if s.domain == "robot"], robot_episodes)
    plan = [(s, e, 0) for s in sources if s.domain == "human" for e in s.meta["episodes"]]
    plan += [(s, e, copy) for s, e in chosen for copy in range(robot_weight)]
    first, out = sources[0], Path(out)
    robot_available = sum(len(s.meta["episodes"]) for s in sources if s.domain == "robot")
    provenance = [{"root": str(s.root.resolve()), "domain": s.domain, "repo_id": s.meta["repo_id"]} for s in sources]
    state_names, action_names = first.names("observation.state"), first.names("action")
    features = build_features("mixed", projector, state_names, action_names)
    widths = {k: features[k]["shape"][0] for keys, _, _ in DOMAIN_KEYS.values() for k in keys}
    return write_dataset(
        _Records(plan, widths), out, repo_id or f"local/{out.name}", "mixed", first.fps, projector,
        extra_meta={"mix": _mix_summary(plan, robot_weight, robot_episodes, robot_available), "sources": provenance},
        cameras=first.cameras or None, state_names=state_names, action_names=action_names, progress=progress)


def _open(root, domain: str) -> _Source:
    root = Path(root)
    meta = read_meta(root, kind=domain)
    info = load_info(root)
    return _Source(root, domain, meta, info.features, info.fps)


def _check_compatible(sources: list[_Source]) -> None:
    ref = sources[0]
    for s in sources[1:]:
        for what, a, b in (("fps", ref.fps, s.fps),
                           ("observation.state names", ref.names("observation.state"), s.names("observation.state")),
                           ("action names", ref.names("action"), s.names("action")),
                           ("cameras", ref.cameras, s.cameras)):
            if a != b:
                raise ValueError(f"mix: {s.root} ({s.domain}) has {what} {_short(b)}, but {ref.root} ({ref.domain}) has "
                                 f"{_short(a)}; mixed datasets need one fps, state/action space and camera set")


def _robot_selection(robots: list[_Source], n: int | None) -> list[tuple[_Source, dict]]:
    """The first ``n`` training-split robot episodes (all episodes when ``n`` is None)."""
    if n is None:
        return [(s, e) for s in robots for e in s.meta["episodes"]]
    train = [(s, e) for s in robots for e in s.meta["episodes"] if e["split"] == "train"]
    if len(train) < n:
        raise ValueError(f"robot_episodes: asked for {n} robot training episodes, the robot datasets have {len(train)}")
    return train[:n]


def _mix_summary(plan, robot_weight: int, robot_episodes: int | None, robot_available: int) -> dict:
    human = [e for s, e, _ in plan if s.domain == "human"]
    robot = [e for s, e, copy in plan if s.domain == "robot" and copy == 0]
    frames = {"human": sum(e["length"] for e in human), "robot": robot_weight * sum(e["length"] for e in robot)}
    share = frames["robot"] / max(1, frames["human"] + frames["robot"])
    return {
        "human_episodes": len(human), "human_frames": frames["human"],
        "robot_episodes": len(robot), "robot_episodes_available": robot_available, "robot_episodes_limit": robot_episodes,
        "robot_weight": robot_weight, "robot_frames": frames["robot"], "robot_frame_share": share,
        "weighting": "robot episodes repeated robot_weight times (lerobot-train samples frames uniformly)",
        "summary": f"{len(human)} human episodes ({frames['human']} frames) + {len(robot)} robot episode(s) of "
                   f"{robot_available} x robot weight {robot_weight} ({frames['robot']} frames): robot share "
                   f"{share:.1%} of the frames",
    }


class _Records:
    """The planned episodes as EpisodeRecords in the mixed schema; one source's columns in memory at a time."""

    def __init__(self, plan, widths: dict[str, int]):
        self.plan, self.widths = plan, widths  # widths: the zero padding of each domain key
        self._root, self._columns, self._dataset = None, {}, None

    def __len__(self) -> int:
        return len(self.plan)

    def __iter__(self) -> Iterator[EpisodeRecord]:
        for source, entry, copy in self.plan:
            self._load(source)
            rows = np.flatnonzero(self._columns["episode_index"] == entry["episode_index"])  # = dataset positions
            frames = {k: self._columns[k][rows].reshape(len(rows), -1)
                      for k in (*DOMAIN_KEYS[source.domain][0], *COMMON_KEYS)}
            for domain, (keys, valid, code) in DOMAIN_KEYS.items():
                present = domain == source.domain
                frames[valid] = np.full((len(rows), 1), float(present), dtype=np.float32)
                if present:
                    frames["observation.domain"] = np.full((len(rows), 1), code, dtype=np.int64)
                else:
                    frames.update({k: np.zeros((len(rows), self.widths[k]), dtype=np.float32) for k in keys})
            for name in source.cameras:
                key = CAMERA_PREFIX + name
                frames[key] = np.stack([_hwc_uint8(self._dataset[int(i)][key]) for i in rows])
            meta = {k: v for k, v in entry.items() if k not in _ENTRY_FIELDS}
            yield EpisodeRecord(frames, entry["task"], {**meta, "domain": source.domain, "source_root": str(source.root),
                                                        "source_episode": entry["episode_index"], "copy": copy})

    def _load(self, source: _Source) -> None:
        if self._root == source.root:
            return
        self._root = source.root
        self._columns = read_columns(source.root, [*DOMAIN_KEYS[source.domain][0], *COMMON_KEYS, "episode_index"])
        self._dataset = (LeRobotDataset(source.meta["repo_id"], root=source.root, return_uint8=True)
                         if source.cameras else None)


def _short(value) -> str:
    text = repr(value)
    return text if len(text) <= 100 else text[:97] + "..."
