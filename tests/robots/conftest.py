"""Fixtures of the robot tests: the simulated touch (built once) and a fresh loopback rig per test."""

import pytest

from lerobot_unitachand.emulators.scene import scene
from robot_helpers import Rig


@pytest.fixture(scope="session")
def ball():
    return scene(["ball"])


@pytest.fixture
def rig(ball, tmp_path):
    rig = Rig(ball, tmp_path / "calibration")
    yield rig
    rig.stop()
