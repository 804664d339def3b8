"""``realman_inspire`` + ``unitachand_glove`` against the emulators, in process: observations, safety, faults.

Stated times (the rig's test settings): device_timeout_s = 1.0 s, action_timeout_s = 0.5 s, glove timeout 1.0 s.
"""

import time

import numpy as np
import pytest

from lerobot_robot_unitachand import (RealManInspire, UnitachandGlove, UnitachandHuman, UnitachandHumanConfig,
                                      UnitachandPaired, UnitachandPairedConfig, names)
from lerobot_robot_unitachand.loopback import free_port
from lerobot_unitachand.drivers import inspire_protocol as P
from lerobot_unitachand.drivers.errors import DeviceConnectionError, DeviceTimeoutError
from robot_helpers import wait_until

TAXELS = names.taxels()
FINGER_PADS = [i for i, k in enumerate(TAXELS) if "_pad_" in k and "thumb" not in k]
PALM = [i for i, k in enumerate(TAXELS) if k.startswith("tactile.palm_")]


@pytest.fixture
def robot(rig):
    robot = RealManInspire(rig.robot_config())
    robot.connect()
    yield robot
    if robot.is_connected:
        robot.disconnect()


@pytest.fixture
def teleop(rig):
    teleop = UnitachandGlove(rig.teleop_config())
    teleop.connect()
    yield teleop
    teleop.disconnect()


def _run(robot, teleop, seconds: float, until=None) -> list[dict]:
    """The record loop's order at 40 Hz: observation, teleop action, send."""
    observations = []
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        observations.append(robot.get_observation())
        robot.send_action(teleop.get_action())
        if until is not None and until(observations[-1]):
            break
        time.sleep(0.025)
    return observations


def _taxels(obs) -> np.ndarray:
    return np.array([obs[k] for k in TAXELS])


def _canfd(rig) -> int:
    return sum(m.get("command") == "movej_canfd" for _, m in rig.realman.received)


def _state_queries(rig) -> int:
    return sum(m.get("command") == "get_current_arm_state" for _, m in rig.realman.received)


def _wait_arm_stopped(rig) -> None:
    wait_until(lambda: any(m.get("command") == "set_arm_stop" for _, m in rig.realman.received), what="set_arm_stop")


def test_teleop_grasps_the_simulated_ball(robot, teleop, rig):
    assert teleop.calibration_fpath.is_file()  # calibrated on first connect, stored the LeRobot way
    obs = _run(robot, teleop, 6.0, until=lambda o: o["force.middle.pos"] > 1.0)
    open_, grasp = _taxels(obs[0]), _taxels(obs[-1])
    assert obs[-1]["force.middle.pos"] > 1.0 and obs[-1]["hand.middle.pos"] > 0.1
    assert not open_.any() and grasp[FINGER_PADS].any() and not grasp[PALM].any()
    assert set(obs[-1]) == set(robot.observation_features)
    np.testing.assert_allclose([obs[-1][k] for k in names.arm_joints(6)], rig.realman.q, atol=1e-3)
    assert _canfd(rig) > 0
    # state comes from the UDP push: the 100 Hz poller would send >= 2.5 queries per 40 Hz observation otherwise;
    # a query only fills in when the push is late (a loaded machine), which must stay the exception
    pushed = robot.arm.arm._pushed
    assert pushed is not None and pushed.source == "push" and time.monotonic() - pushed.t < 1.0
    assert _state_queries(rig) < len(obs)


def test_sent_action_is_capped_per_tick(robot, rig):
    obs = robot.get_observation()
    action = {k: obs[k] for k in robot.action_features}
    action["eef.z.pos"] -= 0.15  # reachable, far: one tick moves each joint at most max_joint_step_deg
    sent = robot.send_action(action)
    assert 0 < obs["eef.z.pos"] - sent["eef.z.pos"] < 0.03
    action["eef.z.pos"] += 1.0  # beyond reach even clamped to the workspace box: the previous target is held
    assert robot.send_action(action)["eef.z.pos"] == pytest.approx(sent["eef.z.pos"], abs=1e-4)
    action["hand.index.pos"] = 9.0  # beyond the hand's range: clamped
    assert robot.send_action(action)["hand.index.pos"] == pytest.approx(robot.hand_model.q_ranges[3, 1])


def test_action_watchdog_stops_the_arm_opens_the_hand_and_resumes(robot, teleop, rig, caplog):
    _run(robot, teleop, 6.0, until=lambda o: o["hand.middle.pos"] > 0.1)
    wait_until(lambda: "no action for 0.50 s" in caplog.text, timeout=3.0, what="the watchdog")
    _wait_arm_stopped(rig)
    wait_until(lambda: (rig.inspire.read_field(P.ANGLE_SET) == P.RAW_MAX).all(), what="the hand opened")
    sent = _canfd(rig)
    _run(robot, teleop, 0.3)
    assert "streaming resumed" in caplog.text
    wait_until(lambda: _canfd(rig) > sent, what="streaming again")


def test_disconnect_opens_the_hand_and_stops_streaming(robot, teleop, rig):
    _run(robot, teleop, 6.0, until=lambda o: o["hand.middle.pos"] > 0.1)
    robot.disconnect()
    assert (rig.inspire.read_field(P.ANGLE_SET) == P.RAW_MAX).all()
    time.sleep(0.1)  # commands already on the wire
    sent = _canfd(rig)
    time.sleep(0.1)
    assert _canfd(rig) == sent and not robot.is_connected


# -- faults ---------------------------------------------------------------------------------------------
def test_hand_power_cycle_mid_episode_is_ridden_through(robot, teleop, rig, caplog):
    _run(robot, teleop, 0.5)
    rig.restart_inspire(after_s=0.2)
    obs = _run(robot, teleop, 1.5)  # the driver reconnects within ~0.3 s; nothing trips (device_timeout 1 s)
    assert robot.fault is None and robot.hand.link.reconnects >= 1
    assert "reconnected after" in caplog.text and obs[-1]["hand.pinky.pos"] == pytest.approx(
        rig.inspire.model.raw_to_q(rig.inspire.read_field(P.ANGLE_ACT))[0], abs=0.02)


@pytest.mark.parametrize("fault", ["stall", "unplug"])
def test_lost_hand_stops_the_robot_within_the_device_timeout(robot, rig, fault):
    robot.get_observation()
    if fault == "stall":
        rig.inspire.stall = True  # takes requests, never answers
    else:
        rig.inspire.stop()
    wait_until(lambda: robot.fault is not None, timeout=3.0, what="the device watchdog")  # 1 s + a reconnect try
    assert f"Inspire hand 127.0.0.1:{rig.inspire.port}: no reading for" in robot.fault
    _wait_arm_stopped(rig)
    with pytest.raises(DeviceConnectionError, match="stopped: Inspire hand.*disconnect and reconnect"):
        robot.get_observation()
    with pytest.raises(DeviceConnectionError):
        robot.send_action({})


def test_lost_arm_controller_stops_the_robot(robot, rig):
    robot.get_observation()
    rig.realman.stop()
    wait_until(lambda: robot.fault is not None, timeout=8.0, what="the device watchdog")
    assert f"RealMan RM65 127.0.0.1:{rig.realman.port}: no reading for" in robot.fault
    with pytest.raises(DeviceConnectionError, match="RealMan"):
        robot.get_observation()


def test_malformed_replies_are_retried(robot, rig, caplog):
    reads = robot.hand_poller.reads
    for kind in ("protocol_id", "function", "byte_count", "duplicate"):
        rig.inspire.inject_malformed(kind)
        wait_until(lambda: robot.hand_poller.reads > reads + 3, what="hand cycles")
        reads = robot.hand_poller.reads
    assert robot.fault is None and "malformed reply header" in caplog.text
    robot.get_observation()


def test_unreachable_hand_fails_connect_and_releases_the_arm(rig):
    robot = RealManInspire(rig.robot_config(hand_port=free_port()))
    with pytest.raises(DeviceConnectionError, match=r"Inspire hand 127\.0\.0\.1:\d+: cannot connect"):
        robot.connect()
    assert not robot.is_connected
    wait_until(lambda: rig.realman._peer_ip is None, what="the arm connection closed")
    assert robot.arm.arm is None


def test_dropped_glove_stream_trips_the_robot_then_the_teleop_raises(robot, teleop, rig, caplog):
    _run(robot, teleop, 0.3)
    rig.glove.stop()
    with pytest.raises(DeviceTimeoutError, match=f"glove udp 127.0.0.1:{rig.glove_port}: no frame for 1.0 s"):
        _run(robot, teleop, 5.0)
    text = caplog.text
    silent, watchdog = text.index("stream silent"), text.index("no action for 0.50 s")
    assert silent < watchdog  # the wait is logged, then the robot stops while the teleop still waits
    assert (rig.inspire.read_field(P.ANGLE_SET) == P.RAW_MAX).all()


def test_human_robot_records_the_glove_and_actuates_nothing(rig):
    human = UnitachandHuman(UnitachandHumanConfig(glove=rig.glove_stream()))
    human.connect()
    try:
        obs = human.get_observation()
        assert list(obs) == names.EEF + names.HAND + names.HUMAN
        assert obs["eef.z.pos"] == pytest.approx(0.318, abs=1e-3) and obs["hand.index.pos"] == 0.0  # home, open
        frame = human.glove.hub.frame(1.0, 1.0)
        assert obs["wrist.x.pos"] == pytest.approx(frame.wrist_pose[0, 3]) and obs["wrist.qw.pos"] == pytest.approx(1.0)
        action = dict.fromkeys(human.action_features, 0.25)
        assert human.send_action(action) == action
        assert human.get_observation()["hand.index.pos"] == 0.25  # a robot that follows exactly
    finally:
        human.disconnect()


def test_paired_robot_records_hand_and_glove(rig):
    paired = UnitachandPaired(UnitachandPairedConfig(id="loop", hand_host="127.0.0.1", hand_port=rig.inspire.port,
                                                     glove=rig.glove_stream()))
    teleop = UnitachandGlove(rig.teleop_config(action_space="hand"))
    teleop.connect()
    paired.connect()
    try:
        obs = _run(paired, teleop, 6.0, until=lambda o: _taxels(o)[FINGER_PADS].any())
        assert list(obs[-1]) == names.HAND + names.taxels() + names.HUMAN and _taxels(obs[-1])[FINGER_PADS].any()
        assert obs[-1]["wrist.x.pos"] == pytest.approx(0.4)  # the glove sender's wrist
        assert not teleop.calibration_fpath.exists()  # hand only: no wrist mapping to calibrate
    finally:
        paired.disconnect()
        teleop.disconnect()


def test_lerobot_calibrate_flow_stores_and_reloads_the_calibration(rig):
    teleop = UnitachandGlove(rig.teleop_config(id="calib"))
    teleop.connect(calibrate=False)  # what lerobot-calibrate does, then calibrate()
    try:
        assert not teleop.is_calibrated
        teleop.calibrate()
    finally:
        teleop.disconnect()
    again = UnitachandGlove(rig.teleop_config(id="calib"))
    assert again.is_calibrated and again.calibration == teleop.calibration
    assert again.calibration_fpath == rig.calibration_dir / "calib.json"


def test_teleop_replays_a_recorded_glove_file(rig, tmp_path):
    from lerobot_unitachand.drivers.glove_stream import save_npz
    from lerobot_unitachand.emulators.glove_sender import synthetic_frames

    save_npz(tmp_path / "glove.npz", synthetic_frames(seconds=1.0))
    teleop = UnitachandGlove(rig.teleop_config(glove=rig.glove_stream(file=str(tmp_path / "glove.npz"))))
    teleop.connect()
    try:
        first = teleop.get_action()
        time.sleep(0.3)
        later = teleop.get_action()
        assert list(first) == list(teleop.action_features) and later != first  # frames advance in real time
        assert teleop.hub.device.startswith("glove file")
    finally:
        teleop.disconnect()
