"""UniTacHand datasets on LeRobotDataset v3: schemas, crash-safe writer, staging, readers, converter, card, push.

A UniTacHand dataset is a plain LeRobot v3 dataset (every stock tool reads it) plus ``meta/unitachand.json``
(kind, projection metadata, episodes, splits, objects) and ``meta/unitachand/`` (copies of the layouts).

Names are imported on first use, so that light users (simulator workers staging episodes) do not pay for
importing LeRobot.
"""

import importlib

_EXPORTS = {
    "build_card": "card", "write_card": "card",
    "convert_recorded": "convert", "default_name_map": "convert",
    "push_dataset": "hub",
    "mix_datasets": "mix",
    "FORMAT_VERSION": "meta", "KINDS": "meta", "dataset_projection_config": "meta", "read_meta": "meta",
    "check_projection": "reader", "load_paired_arrays": "reader", "open_unitachand": "reader", "read_columns": "reader",
    "build_features": "schema", "load_schema": "schema", "pose_from_keypoints": "schema", "validate_episode": "schema",
    "EpisodeStage": "stage",
    "EpisodeRecord": "record",
    "write_dataset": "writer",
}
__all__ = sorted(_EXPORTS)


def __getattr__(name):
    if name in _EXPORTS:
        return getattr(importlib.import_module(f"{__name__}.{_EXPORTS[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
