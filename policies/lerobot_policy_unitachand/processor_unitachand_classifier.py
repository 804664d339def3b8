"""Pre/post-processors of ``unitachand_classifier``: the shared tactile pipelines, under the name LeRobot looks up."""

from .tactile_processor import make_tactile_pre_post_processors as make_unitachand_classifier_pre_post_processors

__all__ = ["make_unitachand_classifier_pre_post_processors"]
