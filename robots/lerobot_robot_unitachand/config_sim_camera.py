"""Configuration of the ``unitachand_sim`` camera: a paced synthetic image stream for loopback runs.

LeRobot's OpenCV camera cannot stand in on loopback: on a video file it refuses to set the frame size and,
if it could, would decode the file as fast as possible instead of at ``fps``.
"""

from dataclasses import dataclass

from lerobot.cameras import CameraConfig


@CameraConfig.register_subclass("unitachand_sim")
@dataclass(kw_only=True)
class UnitachandSimCameraConfig(CameraConfig):
    fps: int = 40
    width: int = 640
    height: int = 480
