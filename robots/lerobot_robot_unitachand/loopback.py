"""A loopback rig: the three device emulators on free ports, and the stock-CLI flags that reach them.

Used by the tests and ``unitachand bench drivers``: the Inspire emulator feels a simulated scene, the RealMan
emulator starts at the robot's home, the glove sender replays a grasp cycle. ``run_lerobot`` runs a stock
``lerobot-<command>`` offline (no Hub), with calibrations and datasets kept under one folder.
"""

import functools
import os
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from lerobot_robot_unitachand.config_realman_inspire import HOME_JOINTS_DEG
from lerobot_robot_unitachand.glove_hub import GloveStreamConfig
from lerobot_unitachand.emulators.glove_sender import GloveSender, synthetic_frames
from lerobot_unitachand.emulators.inspire_server import InspireEmulator
from lerobot_unitachand.emulators.realman_server import RealManEmulator


def free_port(kind=socket.SOCK_STREAM) -> int:
    with socket.socket(socket.AF_INET, kind) as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


@functools.cache
def push_port() -> int:
    """One RealMan UDP push port per process: the SDK stops hearing pushes after about 5 distinct ports in one
    process (tested: the 6th arm on a new port gets none), so every emulated controller here shares one."""
    return free_port(socket.SOCK_DGRAM)


class Loopback:
    def __init__(self, touch):
        """``touch``: the Inspire emulator's touch source (e.g. ``emulators.scene.scene(["ball"])``)."""
        self.touch = touch
        self.inspire = InspireEmulator(touch_source=touch).start()
        self.realman = RealManEmulator(push_port=push_port(), q0_rad=np.radians(HOME_JOINTS_DEG)).start()
        self.glove_port = free_port(socket.SOCK_DGRAM)
        self.glove = GloveSender(synthetic_frames(), port=self.glove_port).start()

    def __enter__(self) -> "Loopback":
        return self

    def __exit__(self, *exc) -> None:
        self.stop()

    def restart_inspire(self, after_s: float) -> InspireEmulator:
        """Kill the hand emulator and start a new one on the same port ``after_s`` later (a power cycle)."""
        port = self.inspire.port
        self.inspire.stop()
        time.sleep(after_s)
        self.inspire = InspireEmulator(port=port, touch_source=self.touch).start()
        return self.inspire

    def glove_stream(self, **overrides) -> GloveStreamConfig:
        return GloveStreamConfig(host="127.0.0.1", port=self.glove_port, **overrides)

    def robot_flags(self, robot: str = "realman_inspire") -> list[str]:
        hand = ["--robot.hand_host=127.0.0.1", f"--robot.hand_port={self.inspire.port}"]
        glove = ["--robot.glove.host=127.0.0.1", f"--robot.glove.port={self.glove_port}"]
        flags = {"realman_inspire": ["--robot.arm_host=127.0.0.1", f"--robot.arm_port={self.realman.port}", *hand],
                 "unitachand_paired": [*hand, *glove], "unitachand_human": glove}
        return [f"--robot.type={robot}", "--robot.id=loop", *flags[robot]]

    def teleop_flags(self) -> list[str]:
        return ["--teleop.type=unitachand_glove", "--teleop.id=loop", "--teleop.glove.host=127.0.0.1",
                f"--teleop.glove.port={self.glove_port}"]

    def stop(self) -> None:
        for device in (self.glove, self.realman, self.inspire):
            device.stop()


def lerobot_env(home: Path) -> dict:
    return {**os.environ, "HF_HUB_OFFLINE": "1", "HF_LEROBOT_HOME": str(home / "lerobot"),
            "HF_LEROBOT_CALIBRATION": str(home / "calibration"), "WANDB_MODE": "disabled"}


def run_lerobot(command: str, args: list[str], home: Path, timeout: float = 300) -> subprocess.CompletedProcess:
    """``lerobot-<command> args`` from this interpreter's environment, offline, state kept under ``home``."""
    return subprocess.run([str(Path(sys.executable).parent / f"lerobot-{command}"), *args], env=lerobot_env(home),
                          capture_output=True, text=True, timeout=timeout)
