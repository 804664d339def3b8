"""Loopback fixtures: each emulator on a free port, torn down after the test."""

import pytest

from lerobot_unitachand.drivers.inspire_modbus import InspireHand
from lerobot_unitachand.emulators.inspire_server import InspireEmulator
from lerobot_unitachand.kinematics.inspire import InspireHandModel


@pytest.fixture(scope="session")
def hand_model():
    return InspireHandModel()


@pytest.fixture
def inspire(hand_model):
    emulator = InspireEmulator(model=hand_model).start()
    yield emulator
    emulator.stop()


@pytest.fixture
def hand(inspire, hand_model):
    driver = InspireHand(*inspire.address, model=hand_model, timeout_s=0.3, reconnect_timeout_s=5.0).connect()
    yield driver
    driver.close()
