"""Scripted-expert demonstrations of a task, written as a UniTacHand LeRobot dataset (kind human or robot).

Demonstration ``i`` of a run with seed ``s`` is the environment's episode with seed ``SeedSequence([s, i])``,
driven by the task's scripted expert; one whose episode fails (rare) is replaced by the next attempt's
seed, so a dataset holds only successful demonstrations and is a function of (task, domain, options, n, s).
Frames pair each observation with the expert's action on it (LeRobot's convention). Tasks whose policies
act frame by frame (chunk size 1: CompliantControl, ObjectClassification) store their short demonstrations
in one LeRobot episode per class or direction (``TaskSpec.session_key``), since LeRobot pays about half a
second per saved episode; the others store one demonstration per episode, so action chunks never cross
two demonstrations. Every demonstration's ground truth is in ``meta/unitachand.json``.
"""

import importlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from tqdm import tqdm

from lerobot_unitachand.datasets.record import EpisodeRecord
from lerobot_unitachand.sim.tasks import settings as S
from lerobot_unitachand.sim.tasks.spec import TaskSpec, check_domain, task_spec

MAX_ATTEMPTS = 5


@dataclass
class Demonstration:
    frames: dict[str, np.ndarray]
    meta: dict


def make_task_env(env_type: str, domain: str, **options):
    """The task's environment, built directly (no gym wrappers: the recorder reads the ground truth)."""
    module, name = task_spec(env_type).entry_point.split(":")
    return getattr(importlib.import_module(module), name)(domain=check_domain(domain), **options)


def demonstration_seed(seed: int, index: int, attempt: int = 0) -> int:
    words = [seed, index] if attempt == 0 else [seed, index, attempt]
    return int(np.random.SeedSequence(words).generate_state(1)[0])


def run_expert(env, seed: int) -> tuple[dict[str, np.ndarray], bool]:
    """One expert episode: its frames (dataset keys -> (T, ...) arrays) and whether it succeeded."""
    observation, _ = env.reset(seed=seed)
    frames = []
    while True:
        action = env.expert_action()
        frames.append(env.dataset_frame(observation, action))
        observation, _, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            return {k: np.stack([f[k] for f in frames]) for k in frames[0]}, bool(info["is_success"])


def record(env, n: int, seed: int, val_every: int = 0, progress: bool = True) -> list[Demonstration]:
    """``n`` successful expert demonstrations; with ``val_every`` k > 0, every k-th is in the "val" split."""
    demos = []
    bar = tqdm(range(n), desc=f"recording {env.task_spec.name} ({env.domain})", unit="demo", disable=not progress)
    for index in bar:
        for attempt in range(MAX_ATTEMPTS):
            episode_seed = demonstration_seed(seed, index, attempt)
            frames, success = run_expert(env, episode_seed)
            if success:
                break
        else:
            raise RuntimeError(f"{env.task_spec.name}: the expert failed {MAX_ATTEMPTS} attempts at demonstration "
                               f"{index} (seed {seed}); this is a bug in the task or its expert")
        split = "val" if val_every and index % val_every == val_every - 1 else "train"
        meta = {**env.labels(), "demonstration": index, "seed": episode_seed, "attempt": attempt, "split": split,
                "length": len(frames["action"])}
        demos.append(Demonstration(frames, meta))
    return demos


def episodes(spec: TaskSpec, demos: list[Demonstration]) -> list[EpisodeRecord]:
    """Demonstrations as LeRobot episodes: one each, or grouped by ``spec.session_key`` and split."""
    if spec.session_key is None:
        return [EpisodeRecord(d.frames, spec.description, d.meta) for d in demos]
    groups: dict[tuple, list[Demonstration]] = {}
    for d in demos:
        groups.setdefault((d.meta[spec.session_key], d.meta["split"]), []).append(d)
    out = []
    for (key, split), members in groups.items():
        frames = {k: np.concatenate([d.frames[k] for d in members]) for k in members[0].frames}
        starts = np.cumsum([0] + [d.meta["length"] for d in members[:-1]])
        shared = {k: members[0].meta[k] for k in ("object", "category") if k in members[0].meta}
        meta = {**shared, spec.session_key: key, "split": split,
                "demonstrations": [{**d.meta, "start": int(s)} for d, s in zip(members, starts)]}
        out.append(EpisodeRecord(frames, spec.description, meta))
    return out


def write_demos(env_type: str, domain: str, n: int, seed: int, out: str | Path, repo_id: str | None = None,
                val_every: int = 0, camera_dtype: str = "image", progress: bool = True, **options) -> Path:
    """Record ``n`` expert demonstrations of a task in a domain and write them as a dataset at ``out``."""
    from lerobot_unitachand.datasets.writer import write_dataset

    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ValueError(f"episodes: expected a positive number of demonstrations, got {n!r}")
    if isinstance(val_every, bool) or not isinstance(val_every, int) or val_every < 0:
        raise ValueError(f"val_every: expected an int >= 0 (0: no validation split), got {val_every!r}")
    out = Path(out)
    if out.exists():
        raise FileExistsError(f"out: {out} already exists; pick a new dataset folder or delete this one")
    spec = task_spec(env_type)
    env = make_task_env(env_type, domain, **options)
    demos = record(env, n, seed, val_every, progress)
    size = env.image_size
    cameras = {spec.camera: {"shape": (size, size, 3), "dtype": camera_dtype}} if spec.camera else None
    extra = {"demos": {"command": "unitachand demos", "task": env_type, "domain": domain, "episodes": n, "seed": seed,
                       "options": options, "val_every": val_every, "fps": S.FPS, "state_names": list(spec.state_names),
                       "action_names": list(spec.action_names), "episode_steps": spec.episode_steps}}
    return write_dataset(episodes(spec, demos), out, repo_id or f"local/unitachand_{spec.module}_{domain}", domain,
                         S.FPS, env.projector, extra_meta=extra, cameras=cameras, state_names=list(spec.state_names),
                         action_names=list(spec.action_names), progress=progress)
