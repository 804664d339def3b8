"""The paired dataset: many demonstrations over the paired object set, reproducible from one seed.

``plan(n_trajectories, seed, library)`` decides everything that is not physics: the object-stratified
70/30 split (within every category, 70 % of the objects train and the rest validate, so validation objects
are unseen), which object and grasp each trajectory uses, the simulated subjects' hand shapes and the hand
orientations. Every trajectory then gets its own seed, so ``generate`` gives the same episodes however many
worker processes share the work. Episodes are staged on disk one by one as they finish (an interrupted run
resumes where it stopped) and written as one LeRobot dataset at the end.
"""

import logging
import multiprocessing as mp
from pathlib import Path

import numpy as np
from tqdm import tqdm

from lerobot_unitachand.sim.episode import ORIENTATIONS, EpisodeSpec

log = logging.getLogger(__name__)
N_SUBJECTS = 8
SUBJECT_BETA_SD = 0.8
VAL_FRACTION = 0.3


def grasp_options(obj) -> tuple[str, ...]:
    """Grasp types a person would use for an object of this size and shape."""
    extents = np.diff(obj.bounds, axis=0)[0]
    thin, radius = extents.min(), obj.bounding_radius
    if obj.shape in ("torus", "tube"):
        return ("hook", "power")
    if thin < 0.014 and radius > 0.03:
        return ("lateral", "pinch")
    if radius > 0.06:
        return ("power",)
    if radius > 0.03:
        return ("power", "tripod")
    return ("pinch", "tripod", "power")


def object_split(names: list[str], library, seed: int) -> dict[str, str]:
    """Object -> "train"/"val", 70/30 within each category (at least one validation object per category)."""
    rng = np.random.default_rng([seed, 1])
    split = {}
    for category in sorted({library.get(n).category for n in names}):
        members = [n for n in names if library.get(n).category == category]
        rng.shuffle(members)
        n_val = max(1, int(round(VAL_FRACTION * len(members)))) if len(members) > 1 else 0
        split.update({n: ("val" if k < n_val else "train") for k, n in enumerate(members)})
    return split


def plan(n_trajectories: int, seed: int, library, object_set: str = "paired", fps: float = 40.0) -> list[EpisodeSpec]:
    if n_trajectories < 1:
        raise ValueError(f"n_trajectories: expected >= 1, got {n_trajectories}")
    names = [o.name for o in library.subset(object_set)]
    split = object_split(names, library, seed)
    rng = np.random.default_rng([seed, 2])
    subjects = np.clip(rng.normal(0, SUBJECT_BETA_SD, (N_SUBJECTS, 10)), -2, 2)
    order = np.concatenate([rng.permutation(len(names)) for _ in range(-(-n_trajectories // len(names)))])[:n_trajectories]
    specs = []
    for index, k in enumerate(order):
        obj = library.get(names[k])
        subject = int(rng.integers(N_SUBJECTS))
        specs.append(EpisodeSpec(
            index=index, seed=int(np.random.SeedSequence([seed, 3, index]).generate_state(1)[0]), object=obj.name,
            grasp=str(rng.choice(grasp_options(obj))), subject=subject, betas=tuple(float(b) for b in subjects[subject]),
            orientation=str(rng.choice(list(ORIENTATIONS))), split=split[obj.name], fps=fps))
    return specs


_WORKER = {}


def _init_worker(stage_dir: str) -> None:
    from lerobot_unitachand.datasets.stage import EpisodeStage
    from lerobot_unitachand.sim.episode import PairedSimulator
    from lerobot_unitachand.sim.objects import load_object_library
    from lerobot_unitachand.tactile.canonical import get_projector

    _WORKER["sim"] = PairedSimulator(get_projector(), load_object_library())
    _WORKER["stage"] = EpisodeStage(stage_dir)


def _init_pool_worker(stage_dir: str) -> None:
    import torch

    torch.set_num_threads(1)  # one process per core, tiny tensors
    _init_worker(stage_dir)


def _run(spec: EpisodeSpec) -> int:
    from lerobot_unitachand.datasets.record import EpisodeRecord

    episode = _WORKER["sim"].run(spec)
    _WORKER["stage"].put(spec.index, EpisodeRecord(episode["frames"], episode["task"], episode["meta"]))
    return episode["meta"]["n_frames"]


def generate(specs: list[EpisodeSpec], stage_dir: Path, workers: int = 1, progress: bool = True) -> int:
    """Simulate every spec not yet staged in ``stage_dir``; returns the number of frames simulated now."""
    from lerobot_unitachand.datasets.stage import EpisodeStage

    done = set(EpisodeStage(stage_dir).indices())
    todo = [s for s in specs if s.index not in done]
    if done:
        log.info("resuming: %d of %d episodes already staged in %s", len(done), len(specs), stage_dir)
    frames = 0
    bar = tqdm(total=len(specs), initial=len(specs) - len(todo), desc="simulating paired episodes", unit="ep", disable=not progress)
    if workers <= 1:
        _init_worker(str(stage_dir))
        for spec in todo:
            frames += _run(spec)
            bar.update()
    else:
        with mp.get_context("spawn").Pool(workers, _init_pool_worker, (str(stage_dir),)) as pool:
            for n in pool.imap_unordered(_run, todo, chunksize=4):
                frames += n
                bar.update()
    bar.close()
    return frames


def sessions(stage, specs: list[EpisodeSpec], library):
    """Staged demonstrations grouped into one recording session (one LeRobot episode) per object, each frame
    tagged with its demonstration's index; per-demonstration provenance goes into the session's metadata."""
    from lerobot_unitachand.datasets.record import EpisodeRecord

    by_object: dict[str, list[EpisodeSpec]] = {}
    for spec in specs:
        by_object.setdefault(spec.object, []).append(spec)
    for name, members in by_object.items():
        records = [stage.load(s.index) for s in members]
        frames = {k: np.concatenate([r.frames[k] for r in records]) for k in records[0].frames}
        lengths = [len(r.frames["action"]) for r in records]
        frames["observation.trajectory"] = np.concatenate([np.full((n, 1), s.index, dtype=np.int64) for s, n in zip(members, lengths)])
        starts = np.concatenate([[0], np.cumsum(lengths)[:-1]])
        demos = [{**r.meta, "start": int(a), "task": r.task} for r, a in zip(records, starts)]
        yield EpisodeRecord(frames, f"paired grasps of {name}", {"object": name, "category": library.get(name).category,
                                                                "split": members[0].split, "demonstrations": demos})
