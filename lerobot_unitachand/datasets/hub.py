"""Publish a UniTacHand dataset through LeRobot's own ``push_to_hub`` (upload, card, version tag)."""

from pathlib import Path

from lerobot_unitachand.datasets.card import CARD_TAGS, card_kwargs, write_card
from lerobot_unitachand.datasets.reader import open_unitachand


def push_dataset(root: str | Path, repo_id: str, private: bool = False, license: str = "apache-2.0",
                 **push_kwargs) -> None:
    """Upload the dataset at ``root`` to ``repo_id`` (a dataset repo) with our card; ``push_kwargs`` go to
    ``LeRobotDataset.push_to_hub`` (``branch``, ``push_videos``, ``tag_version`` ...)."""
    ds, _ = open_unitachand(root, repo_id=repo_id)
    write_card(root, repo_id, license)  # the uploaded README.md is the card pushed below
    ds.push_to_hub(tags=CARD_TAGS, license=license, private=private, **card_kwargs(root), **push_kwargs)
