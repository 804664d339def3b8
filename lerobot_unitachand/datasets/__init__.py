"""UniTacHand datasets on LeRobotDataset v3: schemas, crash-safe writer, staging, readers, converter, card, push.

A UniTacHand dataset is a plain LeRobot v3 dataset (every stock tool reads it) plus ``meta/unitachand.json``
(kind, projection metadata, episodes, splits, objects) and ``meta/unitachand/`` (copies of the layouts).
"""

from lerobot_unitachand.datasets.card import build_card, write_card
from lerobot_unitachand.datasets.convert import convert_recorded, default_name_map
from lerobot_unitachand.datasets.hub import push_dataset
from lerobot_unitachand.datasets.meta import FORMAT_VERSION, KINDS, dataset_projection_config, read_meta
from lerobot_unitachand.datasets.reader import check_projection, load_paired_arrays, open_unitachand, read_columns
from lerobot_unitachand.datasets.schema import build_features, load_schema, pose_from_keypoints, validate_episode
from lerobot_unitachand.datasets.stage import EpisodeStage
from lerobot_unitachand.datasets.writer import EpisodeRecord, write_dataset

__all__ = ["FORMAT_VERSION", "KINDS", "EpisodeRecord", "EpisodeStage", "build_card", "build_features",
           "check_projection", "convert_recorded", "dataset_projection_config", "default_name_map",
           "load_paired_arrays", "load_schema", "open_unitachand", "pose_from_keypoints", "push_dataset",
           "read_columns", "read_meta", "validate_episode", "write_card", "write_dataset"]
