"""Glove frames (hand keypoints, wrist pose, 137 pressures) and the sources that deliver them.

Every source yields :class:`GloveFrame`, validated on construction, through one protocol
(:class:`GloveSource`: ``read(timeout) -> GloveFrame | None`` and ``close()``):

- :class:`UdpGloveSource` — the UDP-JSON stream below (a glove bridge or ``unitachand emulate glove``);
- :class:`FileGloveSource` — replay of an ``.npz`` with arrays ``t`` (N,), ``keypoints`` (N, 21, 3),
  ``wrist_pose`` (N, 4, 4), ``pressures`` (N, 137) (see :func:`save_npz`);
- :class:`CallableGloveSource` — frames from a function of time (the simulator plugs in here).

**UDP-JSON protocol.** One datagram per frame, a UTF-8 JSON object with

- ``t``: float, the sender's ``time.monotonic()`` in seconds (informative: clocks differ between machines);
- ``seq``: int, +1 per frame; a gap counts as dropped frames;
- ``keypoints``: 63 floats, the 21 × 3 keypoints row-major, metres, in the hand frame, OpenPose order;
- ``wrist_pose``: 16 floats, the 4 × 4 world ← hand transform row-major, metres;
- ``pressures``: 137 floats, in the order of ``datasets_cfg/glove_137.yaml``.

A received frame's ``t`` is the receiver's ``time.monotonic()`` at arrival: the project's one clock.
"""

import json
import socket
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Protocol

import numpy as np

N_KEYPOINTS = 21
N_PRESSURES = 137
DEFAULT_PORT = 9870
_SHAPES = {"keypoints": (N_KEYPOINTS, 3), "wrist_pose": (4, 4), "pressures": (N_PRESSURES,)}


class GloveFrameError(ValueError):
    """A frame whose fields have the wrong shape, non-finite values or an invalid pose."""


@dataclass(frozen=True, eq=False)
class GloveFrame:
    t: float  # time.monotonic(), s
    keypoints: np.ndarray  # (21, 3) m, hand frame, OpenPose order
    wrist_pose: np.ndarray  # (4, 4) world ← hand
    pressures: np.ndarray  # (137,) glove units, glove_137 order

    def __post_init__(self):
        if not np.isfinite(self.t):
            raise GloveFrameError(f"t: expected a finite time in seconds, got {self.t!r}")
        for name, shape in _SHAPES.items():
            value = getattr(self, name)
            try:
                arr = np.array(value, dtype=np.float64).reshape(shape)
            except (TypeError, ValueError):
                raise GloveFrameError(f"{name}: expected {np.prod(shape)} numbers of shape {shape}, got "
                                      f"{np.shape(value)}") from None
            bad = np.flatnonzero(~np.isfinite(arr))
            if bad.size:
                raise GloveFrameError(f"{name}: {bad.size} non-finite values (first at flat index {bad[0]})")
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        _check_rigid(self.wrist_pose)


def _check_rigid(pose: np.ndarray) -> None:
    if not np.allclose(pose[3], [0, 0, 0, 1], atol=1e-6):
        raise GloveFrameError(f"wrist_pose: last row must be [0, 0, 0, 1], got {pose[3].tolist()}")
    rotation = pose[:3, :3]
    if not np.allclose(rotation.T @ rotation, np.eye(3), atol=1e-3) or np.linalg.det(rotation) < 0:
        raise GloveFrameError("wrist_pose: the upper-left 3 × 3 block is not a rotation (orthonormal, det +1)")


class GloveSource(Protocol):
    def read(self, timeout: float | None = None) -> GloveFrame | None:
        """The next frame, or None when none came within ``timeout`` seconds (or the source ended)."""

    def close(self) -> None: ...


# -- UDP-JSON ---------------------------------------------------------------------------------------------
def encode_datagram(frame: GloveFrame, seq: int) -> bytes:
    return json.dumps({"t": frame.t, "seq": int(seq), "keypoints": frame.keypoints.ravel().tolist(),
                       "wrist_pose": frame.wrist_pose.ravel().tolist(), "pressures": frame.pressures.tolist()},
                      separators=(",", ":")).encode()


def decode_datagram(data: bytes, t: float) -> tuple[int, float, GloveFrame]:
    """(seq, sender t, frame stamped ``t``); GloveFrameError naming the field when anything is wrong."""
    try:
        message = json.loads(data)
    except (UnicodeDecodeError, ValueError) as err:
        raise GloveFrameError(f"datagram: not JSON ({err}); starts with {data[:40]!r}") from None
    if not isinstance(message, dict):
        raise GloveFrameError(f"datagram: expected a JSON object, got {type(message).__name__}")
    missing = [k for k in ("t", "seq", *_SHAPES) if k not in message]
    if missing:
        raise GloveFrameError(f"datagram: missing fields {missing}")
    seq = message["seq"]
    if not isinstance(seq, int) or isinstance(seq, bool):
        raise GloveFrameError(f"seq: expected an integer, got {seq!r}")
    try:
        sender_t = float(message["t"])
    except (TypeError, ValueError):
        raise GloveFrameError(f"t: expected a number, got {message['t']!r}") from None
    return seq, sender_t, GloveFrame(t, message["keypoints"], message["wrist_pose"], message["pressures"])


class UdpGloveSource:
    """Frames from UDP-JSON datagrams on ``host:port``.

    With ``latest_only`` (teleoperation) a read returns the newest queued frame and counts the older ones in
    :attr:`skipped`; without it (recording) every frame is returned in order. :attr:`dropped` counts frames
    lost on the way (gaps in ``seq``).
    """

    def __init__(self, host: str = "0.0.0.0", port: int = DEFAULT_PORT, latest_only: bool = True):
        self.latest_only = latest_only
        self.received = self.dropped = self.skipped = 0
        self._last_seq: int | None = None
        self._sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self._sock.bind((host, port))

    @property
    def address(self) -> tuple[str, int]:
        return self._sock.getsockname()

    def read(self, timeout: float | None = None) -> GloveFrame | None:
        self._sock.settimeout(timeout)
        try:
            data = self._sock.recv(65536)
        except TimeoutError:
            return None
        if self.latest_only:
            self._sock.settimeout(0.0)
            while True:
                try:
                    newer = self._sock.recv(65536)
                except BlockingIOError:
                    break
                self._count(data)
                self.skipped += 1
                data = newer
        return self._count(data)

    def _count(self, data: bytes) -> GloveFrame:
        seq, _sender_t, frame = decode_datagram(data, time.monotonic())
        if self._last_seq is not None and seq > self._last_seq + 1:
            self.dropped += seq - self._last_seq - 1
        self._last_seq = seq
        self.received += 1
        return frame

    def close(self) -> None:
        self._sock.close()


# -- file replay ------------------------------------------------------------------------------------------
def save_npz(path: str | Path, frames: list[GloveFrame]) -> None:
    np.savez_compressed(path, t=np.array([f.t for f in frames]), keypoints=np.stack([f.keypoints for f in frames]),
                        wrist_pose=np.stack([f.wrist_pose for f in frames]),
                        pressures=np.stack([f.pressures for f in frames]))


def load_npz(path: str | Path) -> list[GloveFrame]:
    with np.load(path) as data:
        missing = [k for k in ("t", *_SHAPES) if k not in data]
        if missing:
            raise GloveFrameError(f"{path}: missing arrays {missing} (expected t, keypoints, wrist_pose, pressures)")
        t = data["t"]
        if t.ndim != 1 or np.any(np.diff(t) < 0):
            raise GloveFrameError(f"{path}: t must be a non-decreasing (N,) array, got shape {t.shape}")
        arrays = {k: data[k] for k in _SHAPES}
    for name, arr in arrays.items():
        if arr.shape[:1] != t.shape:
            raise GloveFrameError(f"{path}: {name} has {arr.shape[:1]} frames, t has {t.shape[0]}")
    return [GloveFrame(float(t[i]), **{k: arrays[k][i] for k in _SHAPES}) for i in range(t.shape[0])]


class FileGloveSource:
    """Replays recorded frames, paced by their recorded timestamps when ``realtime`` (re-stamped at emission)."""

    def __init__(self, path: str | Path, realtime: bool = True, loop: bool = False):
        self.frames = load_npz(path)
        if not self.frames:
            raise GloveFrameError(f"{path}: no frames")
        self.realtime, self.loop = realtime, loop
        self._index = 0
        self._origin: float | None = None  # monotonic time at which frame 0 (of this pass) is due

    def read(self, timeout: float | None = None) -> GloveFrame | None:
        if not self.frames:  # closed
            return None
        if self._index >= len(self.frames):
            if not self.loop:
                return None
            self._index, self._origin = 0, None
        frame = self.frames[self._index]
        now = time.monotonic()
        if self.realtime:
            if self._origin is None:
                self._origin = now
            wait = self._origin + frame.t - self.frames[0].t - now
            if timeout is not None and wait > timeout:
                time.sleep(timeout)
                return None
            if wait > 0:
                time.sleep(wait)
        self._index += 1
        return GloveFrame(time.monotonic(), frame.keypoints, frame.wrist_pose, frame.pressures)

    def close(self) -> None:
        self.frames = []


# -- callable ---------------------------------------------------------------------------------------------
class CallableGloveSource:
    """Frames from ``frame_at(t) -> GloveFrame | None`` at ``rate_hz`` (None: as fast as read is called)."""

    def __init__(self, frame_at: Callable[[float], GloveFrame | None], rate_hz: float | None = 40.0):
        self.frame_at, self.rate_hz = frame_at, rate_hz
        self._next: float | None = None

    def read(self, timeout: float | None = None) -> GloveFrame | None:
        now = time.monotonic()
        if self.rate_hz is not None:
            due = now if self._next is None else self._next
            if timeout is not None and due - now > timeout:
                time.sleep(timeout)
                return None
            time.sleep(max(0.0, due - now))
            self._next = max(due, time.monotonic() - 1.0 / self.rate_hz) + 1.0 / self.rate_hz
        frame = self.frame_at(time.monotonic())
        if frame is not None and not isinstance(frame, GloveFrame):
            raise TypeError(f"frame_at: expected a GloveFrame or None, got {type(frame).__name__}")
        return frame

    def close(self) -> None:
        pass
