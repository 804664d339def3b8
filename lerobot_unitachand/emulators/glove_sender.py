"""Replays glove frames over UDP-JSON (the protocol of :mod:`lerobot_unitachand.drivers.glove_stream`).

Frames come from a list (e.g. :func:`glove_stream.load_npz`) or :func:`synthetic_frames`, a stand-in
hand that opens and closes with pressures following the grip, for demos without a recording.
"""

import logging
import socket
import threading
import time

import numpy as np

from lerobot_unitachand.drivers.glove_stream import DEFAULT_PORT, N_PRESSURES, GloveFrame, encode_datagram

log = logging.getLogger(__name__)

# Stand-in right hand in the hand frame (+x radial, +y distal, +z palmar): base joint and segment lengths (m).
_FINGER_BASES = {"index": (0.030, 0.090), "middle": (0.010, 0.095), "ring": (-0.010, 0.090), "pinky": (-0.030, 0.080)}
_FINGER_SEGMENTS = (0.045, 0.027, 0.022)
_THUMB_BASE, _THUMB_SEGMENTS, _THUMB_SPREAD = (0.020, 0.025), (0.040, 0.032, 0.028), np.radians(50)


def stand_in_keypoints(closure: float) -> np.ndarray:
    """21 keypoints (OpenPose order) of a hand curled by ``closure`` ∈ [0, 1] (0 = flat)."""
    keypoints = np.zeros((21, 3))

    def chain(base, heading: np.ndarray, segments, curl: float) -> list[np.ndarray]:
        points, point, angle = [np.asarray(base, dtype=float)], np.asarray(base, dtype=float), 0.0
        for length in segments:
            angle += curl
            point = point + length * (np.cos(angle) * heading + np.sin(angle) * np.array([0.0, 0.0, 1.0]))
            points.append(point)
        return points

    thumb_heading = np.array([np.sin(_THUMB_SPREAD), np.cos(_THUMB_SPREAD), 0.0])
    keypoints[1:5] = chain((*_THUMB_BASE, 0.0), thumb_heading, _THUMB_SEGMENTS, 0.5 * closure)
    for index, (x, y) in enumerate(_FINGER_BASES.values()):
        keypoints[5 + 4 * index:9 + 4 * index] = chain((x, y, 0.0), np.array([0.0, 1.0, 0.0]), _FINGER_SEGMENTS,
                                                       1.2 * closure)
    return keypoints


def synthetic_frames(seconds: float = 4.0, rate_hz: float = 40.0) -> list[GloveFrame]:
    """One grasp cycle: the hand closes and opens once; pressures rise with the closure."""
    rng = np.random.default_rng(0)
    gain = rng.uniform(0.5, 1.0, N_PRESSURES)
    wrist = np.eye(4)
    wrist[:3, 3] = (0.4, 0.0, 0.3)
    frames = []
    for k in range(int(seconds * rate_hz)):
        closure = 0.5 - 0.5 * np.cos(2 * np.pi * k / (seconds * rate_hz))
        frames.append(GloveFrame(k / rate_hz, stand_in_keypoints(closure), wrist, gain * max(0.0, closure - 0.3) / 0.7))
    return frames


class GloveSender:
    """Sends ``frames`` to ``host:port`` at ``rate_hz`` from a background thread, looping when ``loop``."""

    def __init__(self, frames: list[GloveFrame], host: str = "127.0.0.1", port: int = DEFAULT_PORT,
                 rate_hz: float = 40.0, loop: bool = True):
        if not frames:
            raise ValueError("frames: expected at least one GloveFrame")
        self.frames, self.host, self.port, self.rate_hz, self.loop = frames, host, port, rate_hz, loop
        self.sent = 0
        self._sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self._running = threading.Event()
        self._thread: threading.Thread | None = None

    def start(self) -> "GloveSender":
        self._running.set()
        self._thread = threading.Thread(target=self._run, name="glove-sender", daemon=True)
        self._thread.start()
        log.info("glove sender: %d frames to %s:%d at %.0f Hz%s", len(self.frames), self.host, self.port,
                 self.rate_hz, " (looping)" if self.loop else "")
        return self

    def stop(self) -> None:
        self._running.clear()
        if self._thread is not None:
            self._thread.join(timeout=2.0)
        self._sock.close()

    def __enter__(self) -> "GloveSender":
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()

    def wait(self) -> None:
        """Block until a non-looping replay has sent every frame."""
        if self._thread is not None:
            self._thread.join()

    def _run(self) -> None:
        period = 1.0 / self.rate_hz
        next_send = time.monotonic()
        while self._running.is_set():
            frame = self.frames[self.sent % len(self.frames)]
            stamped = GloveFrame(time.monotonic(), frame.keypoints, frame.wrist_pose, frame.pressures)
            self._sock.sendto(encode_datagram(stamped, self.sent), (self.host, self.port))
            self.sent += 1
            if not self.loop and self.sent >= len(self.frames):
                return
            next_send += period
            time.sleep(max(0.0, next_send - time.monotonic()))
