"""Simulated touch for the Inspire emulator, and simulated glove frames for the glove sender."""

import numpy as np
import pytest

from lerobot_unitachand.emulators.scene import Placement, TouchScene, press_glove_frames, scene
from lerobot_unitachand.kinematics.inspire import InspireHandModel
from lerobot_unitachand.tactile.canonical import get_projector

FINGERS_CLOSED = np.array([0.5, 0.5, 0.5, 0.5, 0.0, 0.0])


def _patches(readings) -> dict[str, int]:
    """Loaded taxels per patch."""
    layout = InspireHandModel().layout
    return {p.name: int((readings[p.start:p.stop] > 0).sum()) for p in layout.patches}


def test_ball_is_clear_of_the_open_hand_and_felt_by_the_closing_fingers(ball):
    assert not ball(np.zeros(6), 0.0).any()
    loaded = _patches(ball(FINGERS_CLOSED, 0.0))
    assert loaded["middle_pad"] > 0 and loaded["index_pad"] > 0
    assert loaded["palm"] == 0 and loaded["thumb_pad"] == 0  # the ball sits over the fingers


def test_objects_over_time(ball):
    touch = scene(["bar", "none"], period_s=1.0, projector=get_projector())
    bar_pose = np.array([0.3, 0.3, 0.3, 0.3, 0.0, 0.0])
    assert touch(bar_pose, 10.0).any()  # t = 0 of the scene: the bar
    assert not touch(bar_pose, 11.5).any()  # 1.5 s later: nothing
    assert touch(bar_pose, 12.2).any()  # the sequence repeats every 2 s
    with pytest.raises(ValueError, match="period_s"):
        scene(["ball", "bar"])
    with pytest.raises(ValueError, match="expected preset names"):
        scene(["cube"])
    with pytest.raises(ValueError, match="first at 0 s"):
        TouchScene([Placement(None, np.eye(4), 0.0, start_s=1.0)], ball.hand)


def test_press_glove_frames_ramp_up_and_release():
    frames = press_glove_frames(press_s=1.0, rate_hz=20.0, levels=4)
    assert len(frames) == 3 * 20 and frames[0].pressures.shape == (137,)
    total = np.array([f.pressures.sum() for f in frames[:20]])
    assert total[10] > total[0] + 1000 and total[10] > total[19]  # the first press peaks mid-way
    assert np.allclose(np.diff([f.t for f in frames]), 0.05)


def test_emulate_cli_takes_a_scene_and_simulated_presses():
    import argparse

    from lerobot_unitachand.cli import emulate

    parser = argparse.ArgumentParser()
    emulate.add_parser(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["emulate", "inspire", "--scene", "ball,none", "--scene-period", "3"])
    assert (args.scene, args.scene_period) == ("ball,none", 3.0)
    assert parser.parse_args(["emulate", "glove", "--presses"]).presses
    with pytest.raises(SystemExit):
        parser.parse_args(["emulate", "glove", "--presses", "--file", "x.npz"])
