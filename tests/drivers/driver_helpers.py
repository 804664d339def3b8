"""Helpers shared by the driver tests (a uniquely named module: conftest.py is not importable by name)."""

from lerobot_robot_unitachand.loopback import free_port  # noqa: F401 - re-exported for the tests
from polling import wait_until  # noqa: F401 - re-exported for the tests
