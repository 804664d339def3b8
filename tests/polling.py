"""``wait_until``, shared by the driver and robot tests (a uniquely named module: conftest.py is not importable by name)."""

import time


def wait_until(predicate, timeout: float = 5.0, what: str = "condition"):
    """Poll ``predicate`` until it is truthy (a wait, not a timing assertion)."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = predicate()
        if value:
            return value
        time.sleep(0.01)
    raise AssertionError(f"{what} not reached within {timeout} s")
