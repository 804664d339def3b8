"""One glove receiver per stream and process, shared by the teleoperator and the robots that record the glove.

In paired and human-only recording the teleoperator (retargeting) and the robot (recording) read the same
glove, and a UDP port binds only once: both hold the same :class:`GloveHub`, a thread that keeps the newest
frame. Frames are stamped on arrival with ``time.monotonic()``, the clock every age below is measured on.
"""

import logging
import threading
import time
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from lerobot_unitachand.drivers.errors import DeviceConnectionError, DeviceTimeoutError
from lerobot_unitachand.drivers.glove_stream import (DEFAULT_PORT, FileGloveSource, GloveFrame, GloveFrameError,
                                                     UdpGloveSource)

log = logging.getLogger(__name__)


@dataclass
class GloveStreamConfig:
    """Where glove frames come from: UDP-JSON on ``host:port`` (default), or an npz replay when ``file`` is set."""

    host: str = "0.0.0.0"  # address the UDP receiver binds
    port: int = DEFAULT_PORT
    file: str | None = None  # npz with t, keypoints, wrist_pose, pressures (drivers.glove_stream.save_npz)
    loop: bool = True  # file replay: start over at the end
    max_age_s: float = 0.2  # a frame this fresh is used at once; an older one makes the reader wait
    timeout_s: float = 2.0  # no new frame for this long: the stream is lost (DeviceTimeoutError)

    @property
    def key(self) -> tuple:
        return (self.host, self.port, self.file, self.loop)


def glove_values(frame: GloveFrame, previous: np.ndarray | None = None) -> np.ndarray:
    """The ``names.HUMAN`` values of a frame: pressures, keypoints, wrist position and quaternion (x, y, z, w),
    the quaternion kept in the previous one's hemisphere (q and -q are one rotation; learning wants one)."""
    quat = Rotation.from_matrix(frame.wrist_pose[:3, :3]).as_quat()
    if previous is not None and np.dot(quat, previous[-4:]) < 0:
        quat = -quat
    return np.concatenate([frame.pressures, frame.keypoints.ravel(), frame.wrist_pose[:3, 3], quat])


class GloveHub:
    """The newest frame of one glove stream, read on a background thread; get one with :meth:`acquire`."""

    _hubs: dict[tuple, "GloveHub"] = {}
    _lock = threading.Lock()

    @classmethod
    def acquire(cls, config: GloveStreamConfig) -> "GloveHub":
        """The process's hub for this stream (started on first use); pair every call with :meth:`release`."""
        with cls._lock:
            hub = cls._hubs.get(config.key)
            if hub is None:
                hub = cls._hubs[config.key] = cls(config)
            hub._users += 1
            return hub

    def __init__(self, config: GloveStreamConfig):
        self.key = config.key
        if config.file:
            self.device = f"glove file {config.file}"
            self._source = FileGloveSource(config.file, realtime=True, loop=config.loop)
        else:
            self.device = f"glove udp {config.host}:{config.port}"
            try:
                self._source = UdpGloveSource(config.host, config.port, latest_only=True)
            except OSError as err:
                raise DeviceConnectionError(self.device, f"cannot listen: {err}") from err
        self.malformed = 0  # datagrams that did not parse
        self._users = 0
        self._frame: GloveFrame | None = None
        self._waiting_since: float | None = None  # start of the current outage, while a reader waits
        self._changed = threading.Condition()
        self._running = True
        self._thread = threading.Thread(target=self._run, name=f"glove-hub-{config.port}", daemon=True)
        self._thread.start()

    def release(self) -> None:
        with GloveHub._lock:
            self._users -= 1
            if self._users > 0:
                return
            GloveHub._hubs.pop(self.key, None)
        self._running = False
        self._thread.join(timeout=2.0)
        self._source.close()

    def _run(self) -> None:
        while self._running:
            try:
                frame = self._source.read(timeout=0.1)
            except GloveFrameError as err:
                self.malformed += 1
                if self.malformed == 1 or self.malformed % 100 == 0:
                    log.warning("%s: dropped a malformed frame (%d so far): %s", self.device, self.malformed, err)
                continue
            except OSError:
                return  # closed by release()
            if frame is None:
                continue
            with self._changed:
                self._frame = frame
                self._changed.notify_all()

    def frame(self, max_age_s: float, timeout_s: float) -> GloveFrame:
        """The newest frame if at most ``max_age_s`` old, else the next one within ``timeout_s``
        (the wait is logged once per outage), else :class:`DeviceTimeoutError`."""
        with self._changed:
            current = self._frame
            now = time.monotonic()
            if current is not None and now - current.t <= max_age_s:
                self._end_outage(now)
                return current
            if current is not None and self._waiting_since is None:
                self._waiting_since = now
                log.warning("%s: stream silent (last frame %.2f s ago); waiting up to %.1f s", self.device,
                            now - current.t, timeout_s)
            if not self._changed.wait_for(lambda: self._frame is not current, timeout_s):
                raise DeviceTimeoutError(self.device, f"no frame for {timeout_s:.1f} s: stream lost")
            self._end_outage(time.monotonic())
            return self._frame

    def _end_outage(self, now: float) -> None:
        if self._waiting_since is not None:
            log.warning("%s: stream back after %.2f s", self.device, now - self._waiting_since)
            self._waiting_since = None


class GloveRecorder:
    """A robot's view of the glove: the ``names.HUMAN`` values of the newest frame, every observation."""

    def __init__(self, config: GloveStreamConfig):
        self.config = config
        self.hub: GloveHub | None = None
        self._last: np.ndarray | None = None

    def connect(self) -> None:
        self.hub = GloveHub.acquire(self.config)
        try:
            self.values()  # the first frame, or the stream's timeout error
        except DeviceTimeoutError:
            self.disconnect()
            raise

    def values(self) -> np.ndarray:
        frame = self.hub.frame(self.config.max_age_s, self.config.timeout_s)
        self._last = glove_values(frame, self._last)
        return self._last

    def disconnect(self) -> None:
        if self.hub is not None:
            self.hub.release()
            self.hub = None
