"""Tiny task datasets for the policy tests: tactile and poses taken from the simulated paired dataset (so the
encoders see realistic contacts), synthetic arm state/actions and camera frames of the right shapes."""

from functools import lru_cache
from pathlib import Path

import numpy as np

from lerobot_unitachand.datasets.reader import read_columns
from lerobot_unitachand.datasets.record import EpisodeRecord
from lerobot_unitachand.datasets.writer import write_dataset
from lerobot_unitachand.tactile.canonical import get_projector

SOURCES = {"human": ("observation.glove.raw", "observation.glove.keypoints", "observation.glove.wrist_pose"),
           "robot": ("observation.inspire.raw", "observation.inspire.joints")}


@lru_cache(maxsize=2)
def _paired(root: str) -> dict[str, np.ndarray]:
    return read_columns(root, [*SOURCES["human"], *SOURCES["robot"]])


def episodes(paired_root, kind: str, n: int, length: int, cameras: dict | None = None, action_dim: int = 6,
             onehot: bool = False, seed: int = 0, state_dim: int = 6) -> list[EpisodeRecord]:
    """``n`` episodes of ``kind`` ("human"/"robot"); actions are ``action_dim`` arm targets or, with ``onehot``,
    a one-hot class of ``action_dim`` categories (the object's category)."""
    columns, rng = _paired(str(paired_root)), np.random.default_rng(seed)
    out = []
    for i in range(n):
        start = (i * length * 3 + 7 * seed) % (len(columns[SOURCES[kind][0]]) - length)
        frames = {k: columns[k][start:start + length] for k in SOURCES[kind]}
        category = (i + seed) % action_dim
        frames["observation.object_id"] = np.full((length, 1), category)
        frames["observation.category_id"] = np.full((length, 1), category)
        frames["observation.state"] = rng.normal(0, 0.3, (length, state_dim)).astype(np.float32)
        if onehot:
            frames["action"] = np.repeat(np.eye(action_dim, dtype=np.float32)[category][None], length, 0)
        else:
            frames["action"] = rng.normal(0, 0.3, (length, action_dim)).astype(np.float32)
        for name, cam in (cameras or {}).items():
            frames[f"observation.images.{name}"] = rng.integers(0, 256, (length, *cam["shape"]), dtype=np.uint8)
        out.append(EpisodeRecord(frames, f"{kind} task", {"object": f"obj{category}", "category": f"cat{category}",
                                                          "split": "val" if n > 2 and i == n - 1 else "train"}))
    return out


def write_task_dataset(root, paired_root, kind: str, n: int = 3, length: int = 12, cameras: dict | None = None,
                       action_dim: int = 6, onehot: bool = False, seed: int = 0, state_dim: int = 6) -> Path:
    eps = episodes(paired_root, kind, n, length, cameras, action_dim, onehot, seed, state_dim)
    names = [f"class{c}" for c in range(action_dim)] if onehot else [f"target.{i}" for i in range(action_dim)]
    return write_dataset(eps, root, f"local/{Path(root).name}", kind, 40, get_projector(), cameras=cameras,
                         state_names=[f"arm.j{i}.pos" for i in range(state_dim)], action_names=names, progress=False)


def load_checkpoint(ckpt: Path):
    """(policy, preprocessor, postprocessor) of a saved policy, as lerobot-eval loads them."""
    import lerobot_policy_unitachand  # noqa: F401
    from lerobot.configs import PreTrainedConfig
    from lerobot.policies.factory import get_policy_class, make_pre_post_processors

    cfg = PreTrainedConfig.from_pretrained(ckpt)
    policy = get_policy_class(cfg.type).from_pretrained(ckpt, config=cfg)
    pre, post = make_pre_post_processors(cfg, pretrained_path=str(ckpt))
    return policy, pre, post


def observation(root: Path, index: int) -> dict:
    """One unbatched frame's ``observation.*`` tensors, as a robot (not an env) hands them over."""
    from lerobot.datasets import LeRobotDataset

    item = LeRobotDataset(f"local/{Path(root).name}", root=root)[index]
    return {k: v for k, v in item.items() if k.startswith("observation.")}
