"""A device read on its own thread at a steady rate, so that the control loop never waits on a wire.

The drivers bound every request (timeouts) and reconnect by themselves; the poller keeps the newest good
result with its time and the last error, and the robot's watchdog judges a device by how long no new result
came.
"""

import logging
import threading
import time
from typing import Callable, Generic, TypeVar

from lerobot_unitachand.drivers.errors import DeviceError

log = logging.getLogger(__name__)
T = TypeVar("T")


class Poller(Generic[T]):
    def __init__(self, device: str, step: Callable[[], T], rate_hz: float):
        self.device, self.step, self.period = device, step, 1.0 / rate_hz
        self.value: T | None = None
        self.ok_t = time.monotonic()  # when ``value`` was read (start time until the first read)
        self.error: Exception | None = None  # the last failure, kept until the next success
        self.reads = 0
        self._running = threading.Event()
        self._first = threading.Event()
        self._thread: threading.Thread | None = None

    def start(self, first_timeout_s: float) -> "Poller[T]":
        """Start reading; return once a first value is in, or raise the device's error after ``first_timeout_s``."""
        self.ok_t = time.monotonic()
        self._running.set()
        self._thread = threading.Thread(target=self._run, name=f"poll {self.device}", daemon=True)
        self._thread.start()
        if not self._first.wait(first_timeout_s):
            self.stop()
            raise self.error or DeviceError(self.device, f"no reading within {first_timeout_s:.1f} s")
        return self

    def stop(self) -> None:
        self._running.clear()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout=10.0)
        self._thread = None

    def _run(self) -> None:
        next_t = time.monotonic()
        while self._running.is_set():
            try:
                value = self.step()
            except (DeviceError, OSError) as err:  # bounded by the driver's timeouts; keep trying
                if self.error is None:
                    log.warning("%s: %s; retrying", self.device, err)
                self.error = err
            else:
                if self.error is not None:
                    log.warning("%s: reading again after %.2f s", self.device, time.monotonic() - self.ok_t)
                self.value, self.ok_t, self.error = value, time.monotonic(), None
                self.reads += 1
                self._first.set()
            next_t = max(next_t + self.period, time.monotonic() - self.period)
            time.sleep(max(0.0, next_t - time.monotonic()))
