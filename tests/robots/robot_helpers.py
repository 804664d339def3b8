"""Helpers of the robot tests: the loopback rig with ready robot/teleop configs, waits, log search.

(A uniquely named module: conftest.py is not importable by name.)
"""

import subprocess

from lerobot_robot_unitachand import RealManInspireConfig, UnitachandGloveConfig
from lerobot_robot_unitachand.loopback import Loopback
from polling import wait_until  # noqa: F401 - re-exported for the tests


class Rig(Loopback):
    """The emulators, plus in-process configs that reach them (calibrations under ``calibration_dir``), with
    shorter timeouts than the defaults: device 1.0 s, action 0.5 s, glove 1.0 s."""

    def __init__(self, touch, calibration_dir):
        super().__init__(touch)
        self.calibration_dir = calibration_dir

    def robot_config(self, **overrides) -> RealManInspireConfig:
        settings = dict(id="loop", arm_host="127.0.0.1", arm_port=self.realman.port, hand_host="127.0.0.1",
                        hand_port=self.inspire.port, device_timeout_s=1.0, action_timeout_s=0.5)
        return RealManInspireConfig(**{**settings, **overrides})

    def teleop_config(self, **overrides) -> UnitachandGloveConfig:
        settings = dict(id="loop", glove=self.glove_stream(timeout_s=1.0), calibration_dir=self.calibration_dir)
        return UnitachandGloveConfig(**{**settings, **overrides})


def log_lines(result: subprocess.CompletedProcess, *needles: str) -> list[str]:
    """The output lines containing any of ``needles``."""
    return [line for line in (result.stdout + result.stderr).splitlines() if any(n in line for n in needles)]
