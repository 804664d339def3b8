"""``unitachand_sim`` camera: frames made on a background thread at ``fps``, like a real camera's driver.

Each frame is a colour gradient shifted by its index, with the index drawn as 16 black/white blocks along the
top edge (``frame_index`` reads it back, also after lossy video encoding), so that a recording shows which
camera frames it kept: consecutive indices mean no frame was skipped or repeated.
"""

import threading
import time

import numpy as np

from lerobot.cameras import Camera
from lerobot.utils.errors import DeviceNotConnectedError
from lerobot_robot_unitachand.config_sim_camera import UnitachandSimCameraConfig


INDEX_BITS = 16


def _blocks(frame: np.ndarray) -> list[np.ndarray]:
    """The index blocks: views into the top band of the frame, most significant bit first."""
    size = frame.shape[1] // INDEX_BITS
    return [frame[:size, i * size:(i + 1) * size] for i in range(INDEX_BITS)]


def frame_index(frame: np.ndarray) -> int:
    """The index (mod 2^16) a ``unitachand_sim`` frame carries."""
    return int("".join("1" if block.mean() > 127 else "0" for block in _blocks(frame)), 2)


class UnitachandSimCamera(Camera):
    def __init__(self, config: UnitachandSimCameraConfig):
        super().__init__(config)
        self.config = config
        x = np.linspace(0, 255, config.width)[None, :, None]
        y = np.linspace(0, 255, config.height)[:, None, None]
        self._base = np.concatenate([np.broadcast_to(x, (config.height, config.width, 1)),
                                     np.broadcast_to(y, (config.height, config.width, 1)),
                                     np.full((config.height, config.width, 1), 128.0)], axis=2).astype(np.uint8)
        self._latest: tuple[np.ndarray, float] | None = None
        self._new = threading.Condition()
        self._consumed = True
        self._running = threading.Event()
        self._thread: threading.Thread | None = None

    def __str__(self) -> str:
        return f"UnitachandSimCamera({self.width}x{self.height}@{self.fps})"

    @property
    def is_connected(self) -> bool:
        return self._running.is_set()

    @staticmethod
    def find_cameras() -> list:
        return []

    def connect(self, warmup: bool = True) -> None:
        self._running.set()
        self._thread = threading.Thread(target=self._run, name=str(self), daemon=True)
        self._thread.start()
        if warmup:
            self.async_read(timeout_ms=1000)

    def _run(self) -> None:
        period, index = 1.0 / self.fps, 0
        next_t = time.monotonic()
        while self._running.is_set():
            frame = np.roll(self._base, 4 * index, axis=1)
            for bit, block in zip(f"{index % 2**INDEX_BITS:0{INDEX_BITS}b}", _blocks(frame)):
                block[:] = 255 if bit == "1" else 0
            with self._new:
                self._latest, self._consumed = (frame, time.monotonic()), False
                self._new.notify_all()
            index += 1
            next_t = max(next_t + period, time.monotonic() - period)
            time.sleep(max(0.0, next_t - time.monotonic()))

    def read(self) -> np.ndarray:
        return self.async_read(timeout_ms=1000 + 2000 / self.fps)

    def async_read(self, timeout_ms: float = 200) -> np.ndarray:
        """The next frame not returned by ``async_read`` yet (waits up to ``timeout_ms``)."""
        if not self.is_connected:
            raise DeviceNotConnectedError(f"{self} is not connected")
        with self._new:
            if not self._new.wait_for(lambda: not self._consumed, timeout_ms / 1000):
                raise TimeoutError(f"{self}: no new frame within {timeout_ms:.0f} ms")
            self._consumed = True
            return self._latest[0]

    def read_latest(self, max_age_ms: int = 500) -> np.ndarray:
        if not self.is_connected or self._latest is None:
            raise DeviceNotConnectedError(f"{self} is not connected")
        frame, t = self._latest
        age_ms = (time.monotonic() - t) * 1000
        if age_ms > max_age_ms:
            raise TimeoutError(f"{self}: latest frame is {age_ms:.0f} ms old (max {max_age_ms} ms)")
        return frame

    def disconnect(self) -> None:
        if not self.is_connected:
            raise DeviceNotConnectedError(f"{self} is not connected")
        self._running.clear()
        self._thread.join(timeout=2.0)
        self._latest = None
