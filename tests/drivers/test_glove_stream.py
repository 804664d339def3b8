"""Glove frames: validation, UDP-JSON on loopback (sender ↔ source), file replay, callable source."""

import json
import socket

import numpy as np
import pytest

from lerobot_unitachand.drivers.glove_stream import (CallableGloveSource, FileGloveSource, GloveFrame, GloveFrameError,
                                                     UdpGloveSource, encode_datagram, load_npz, save_npz)
from lerobot_unitachand.emulators.glove_sender import GloveSender, synthetic_frames


def _frame(t=0.0, **override):
    fields = {"keypoints": np.zeros((21, 3)), "wrist_pose": np.eye(4), "pressures": np.zeros(137)} | override
    return GloveFrame(t, **fields)


@pytest.fixture
def source():
    udp = UdpGloveSource("127.0.0.1", 0, latest_only=False)
    yield udp
    udp.close()


@pytest.mark.parametrize("override, match", [
    ({"keypoints": np.zeros((20, 3))}, "keypoints: expected 63 numbers"),
    ({"pressures": np.full(137, np.nan)}, "pressures: 137 non-finite"),
    ({"wrist_pose": np.diag([1.0, 1.0, 2.0, 1.0])}, "wrist_pose: .* not a rotation"),
    ({"wrist_pose": np.ones((4, 4))}, r"wrist_pose: last row"),
])
def test_frame_validation_names_the_field(override, match):
    with pytest.raises(GloveFrameError, match=match):
        _frame(**override)


def test_synthetic_frames_are_valid_and_move():
    frames = synthetic_frames(seconds=1.0)
    assert len(frames) == 40
    tips = np.array([f.keypoints[8] for f in frames])
    assert np.ptp(tips[:, 2]) > 0.02 and np.ptp([f.pressures.sum() for f in frames]) > 1


def test_udp_round_trip_with_the_sender(source):
    frames = synthetic_frames(seconds=0.25, rate_hz=200.0)
    with GloveSender(frames, *source.address, rate_hz=200.0, loop=False) as sender:
        sender.wait()
        got = [source.read(timeout=1.0) for _ in frames]
    assert source.received == len(frames) and source.dropped == 0
    for sent, received in zip(frames, got):
        np.testing.assert_array_equal(received.keypoints, sent.keypoints)
        np.testing.assert_array_equal(received.wrist_pose, sent.wrist_pose)
        np.testing.assert_array_equal(received.pressures, sent.pressures)
    assert all(b.t >= a.t for a, b in zip(got, got[1:]))  # stamped on arrival, one clock


def test_sequence_gaps_count_as_drops_and_latest_only_skips(source):
    source.latest_only = True
    frame = _frame()
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        for seq in (0, 1, 5, 6):
            sock.sendto(encode_datagram(frame, seq), source.address)
        assert source.read(timeout=1.0) is not None
    assert (source.received, source.dropped, source.skipped) == (4, 3, 3)
    assert source.read(timeout=0.01) is None


@pytest.mark.parametrize("payload, match", [
    (b"\xff not json", "not JSON"),
    (json.dumps({"t": 0, "seq": 0}).encode(), "missing fields"),
    (json.dumps({"t": 0, "seq": "x", "keypoints": [0] * 63, "wrist_pose": np.eye(4).ravel().tolist(),
                 "pressures": [0] * 137}).encode(), "seq: expected an integer"),
])
def test_malformed_datagram_is_a_clear_error(source, payload, match):
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        sock.sendto(payload, source.address)
    with pytest.raises(GloveFrameError, match=match):
        source.read(timeout=1.0)


def test_file_replay(tmp_path):
    frames = synthetic_frames(seconds=0.5, rate_hz=100.0)
    path = tmp_path / "glove.npz"
    save_npz(path, frames)
    assert len(load_npz(path)) == len(frames)
    replay = FileGloveSource(path, realtime=True)
    got = [replay.read() for _ in frames]
    assert replay.read() is None
    np.testing.assert_array_equal(got[-1].pressures, frames[-1].pressures)
    assert got[-1].t - got[0].t >= frames[-1].t - frames[0].t - 1e-3  # paced like the recording
    looping = FileGloveSource(path, realtime=False, loop=True)
    assert all(looping.read() is not None for _ in range(2 * len(frames)))


def test_file_with_missing_arrays_is_rejected(tmp_path):
    path = tmp_path / "bad.npz"
    np.savez(path, t=np.zeros(3))
    with pytest.raises(GloveFrameError, match="missing arrays"):
        load_npz(path)


def test_callable_source():
    calls = []
    source = CallableGloveSource(lambda t: calls.append(t) or _frame(t), rate_hz=200.0)
    frames = [source.read() for _ in range(5)]
    assert len(calls) == 5 and all(f.t == t for f, t in zip(frames, calls))
    bad = CallableGloveSource(lambda t: "frame", rate_hz=None)
    with pytest.raises(TypeError, match="GloveFrame"):
        bad.read()
