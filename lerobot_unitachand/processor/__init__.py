"""LeRobot processor steps (registered with ``ProcessorStepRegistry`` when this package is imported)."""

from lerobot_unitachand.processor.uv_projection import UVProjectionStep

__all__ = ["UVProjectionStep"]
