"""Read UniTacHand datasets: as a LeRobotDataset (training, replay) or as flat arrays (alignment training).

The arrays come straight from the parquet files, which is much faster than indexing the dataset frame by
frame and never decodes video.
"""

from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
from lerobot.datasets import LeRobotDataset
from lerobot.datasets.io_utils import load_info

from lerobot_unitachand.datasets.meta import read_meta
from lerobot_unitachand.tactile.canonical import TactileProjector

# load_paired_arrays name -> dataset column
PAIRED_ARRAYS = {"glove": "observation.glove.raw", "human_pose": "observation.glove.pose",
                 "robot": "observation.inspire.raw", "robot_pose": "observation.inspire.joints",
                 "uv_human": "observation.uv.human", "uv_robot": "observation.uv.robot",
                 "episode": "episode_index", "frame": "frame_index", "object_id": "observation.object_id",
                 "trajectory": "observation.trajectory"}


def open_unitachand(root: str | Path, kind: str | None = None, repo_id: str | None = None,
                    **dataset_kwargs) -> tuple[LeRobotDataset, dict]:
    """The dataset at ``root`` (checked to be a UniTacHand one, of ``kind`` if given) and its UniTacHand meta.

    ``repo_id`` defaults to the recorded one; ``dataset_kwargs`` go to ``LeRobotDataset`` (``delta_timestamps``,
    ``video_backend`` ...). The metadata is checked first: LeRobot would otherwise create a missing ``root``
    and try to download the dataset from the Hub.
    """
    meta = read_meta(root, kind)
    return LeRobotDataset(repo_id or meta["repo_id"], root=Path(root), **dataset_kwargs), meta


def read_columns(root: str | Path, columns: list[str]) -> dict[str, np.ndarray]:
    """Columns of every data parquet file, in frame-index order: vectors (N, dim), scalars (N,)."""
    files = sorted((Path(root) / "data").glob("chunk-*/file-*.parquet"))
    if not files:
        raise FileNotFoundError(f"{root}: no data/chunk-*/file-*.parquet files")
    table = pa.concat_tables(pq.read_table(f, columns=[*dict.fromkeys([*columns, "index"])]) for f in files)
    order = np.argsort(table.column("index").to_numpy(), kind="stable")
    return {c: _to_numpy(table.column(c))[order] for c in columns}


def _to_numpy(column: pa.ChunkedArray) -> np.ndarray:
    array = column.combine_chunks()
    if pa.types.is_list(array.type) or pa.types.is_large_list(array.type) or pa.types.is_fixed_size_list(array.type):
        return array.flatten().to_numpy(zero_copy_only=False).reshape(len(array), -1)
    return array.to_numpy(zero_copy_only=False)


def load_paired_arrays(root: str | Path) -> dict:
    """Frame arrays for the alignment: ``glove`` (N, 137) and ``robot`` (N, 1062) raw readings, ``human_pose``
    (N, 60), ``robot_pose`` (N, 6) joints, ``uv_human``/``uv_robot`` (N, D), ``episode``, ``frame``,
    ``trajectory``, ``object_id`` and ``is_val`` (N,) from the recorded split, and ``meta`` (the UniTacHand
    metadata)."""
    meta = read_meta(root)
    features = load_info(Path(root)).features
    missing = [c for c in PAIRED_ARRAYS.values() if c not in features]
    if missing:
        raise ValueError(f"{root}: a {meta['kind']!r} dataset lacks the keys {missing} that paired arrays need "
                         "(both the human and the robot domain); use a 'paired' dataset")
    columns = read_columns(root, list(PAIRED_ARRAYS.values()))
    arrays = {name: columns[col] for name, col in PAIRED_ARRAYS.items()}
    arrays["object_id"] = arrays["object_id"].reshape(-1)
    arrays["trajectory"] = arrays["trajectory"].reshape(-1)
    arrays["is_val"] = np.isin(arrays["episode"], meta["split"]["val"])
    for name, empty in (("train", arrays["is_val"].all()), ("val", not arrays["is_val"].any())):
        if empty:
            raise ValueError(f"{root}: the {name} split is empty (split: train {len(meta['split']['train'])} "
                             f"episodes, val {len(meta['split']['val'])}); set meta['split'] when writing")
    return {**arrays, "meta": meta}


def check_projection(meta: dict, projector: TactileProjector) -> None:
    """Refuse a dataset projected differently from ``projector`` (paths aside: the same content is the same)."""
    ours = projector.metadata()
    recorded = meta.get("projection", {})
    differing = [k for k in ours if k != "projection_config" and recorded.get(k) != ours[k]]
    if differing:
        raise ValueError(f"dataset projection differs from the projector's in {differing} (fingerprint "
                         f"{recorded.get('fingerprint')!r} vs {ours['fingerprint']!r}); use the dataset's own "
                         "layouts (dataset_projection_config) or re-project the data")
