"""The real closed-source ``Robotic_Arm`` SDK against the JSON-over-TCP emulator, through our driver."""

import threading
import time

import numpy as np
import pytest

from driver_helpers import free_port, wait_until
from lerobot_unitachand.drivers.errors import DeviceConnectionError, DeviceError
from lerobot_unitachand.drivers.realman import RealManArm
from lerobot_unitachand.emulators.realman_server import RealManEmulator, joints_from_wire
from lerobot_unitachand.kinematics.realman import arm_model
from lerobot_robot_unitachand.loopback import push_port  # one push port per process: the SDK hears only ~5

HANDSHAKE = ["get_arm_software_info", "get_arm_current_trajectory", "get_realtime_push", "get_current_work_frame",
             "get_current_tool_frame", "get_install_pose", "get_joint_min_pos", "get_joint_max_pos",
             "get_joint_max_acc", "get_joint_max_speed", "get_DH_data"]
Q = np.array([0.3, -0.2, 0.5, 0.1, 0.4, -0.3])


@pytest.fixture
def controller():
    emulator = RealManEmulator(push_port=push_port()).start()
    yield emulator
    emulator.stop()


@pytest.fixture
def arm(controller):
    driver = RealManArm(*controller.address, timeout_s=0.3, reconnect_timeout_s=5.0).connect()
    yield driver
    driver.close()


def _commands(controller, name=None):
    return [m for _, m in controller.received if name is None or m["command"] == name]


def test_sdk_completes_the_handshake_and_reads_state(arm, controller):
    assert [m["command"] for m in _commands(controller)][:len(HANDSHAKE)] == HANDSHAKE
    assert arm._arm.arm_dof == 6
    state = arm.query_state()
    assert state.source == "query" and state.errors == ()
    np.testing.assert_allclose(state.q, 0.0)
    np.testing.assert_allclose(state.pose[:3], [0, 0, 0.8505], atol=1e-6)


def test_state_arrives_by_udp_push(arm):
    state = wait_until(lambda: (s := arm.state()).source == "push" and s, what="a UDP push")
    np.testing.assert_allclose(state.pose[2], 0.8505, atol=1e-5)


def test_blocking_joint_move(arm, controller):
    arm.move_joints(Q, speed=1.0)
    np.testing.assert_allclose(controller.q, Q, atol=1e-4)
    np.testing.assert_allclose(arm.query_state().q, Q, atol=1e-4)
    wire = np.array(_commands(controller, "movej")[-1]["joint"])  # 0.001° (the SDK truncates float32 degrees)
    np.testing.assert_allclose(wire, np.degrees(Q) * 1000, atol=1)


def test_pose_moves(arm, controller):
    arm.move_joints(Q, speed=1.0)
    target = arm.query_state().pose + [0.03, -0.02, 0.01, 0, 0, 0]
    arm.move_pose(target, speed=1.0, linear=True)
    np.testing.assert_allclose(arm.query_state().pose[:3], target[:3], atol=2e-3)
    target[:3] -= 0.04
    arm.move_pose(target, speed=1.0)
    np.testing.assert_allclose(arm.query_state().pose[:3], target[:3], atol=2e-3)
    assert _commands(controller, "movel") and _commands(controller, "movej_p")


def test_canfd_stream_is_speed_capped_and_reaches_the_target(arm, controller):
    arm.start_servo()

    def follow():
        arm.servo(Q)  # a teleop loop keeps the target fresh; a stale one is not followed (watchdog)
        return np.allclose(controller.q, Q, atol=1e-3)

    wait_until(follow, what="arm at the servo target")
    arm.stop_servo()
    streamed = np.array([joints_from_wire(m["joint"])[:6] for m in _commands(controller, "movej_canfd")])
    assert len(streamed) > 10 and all(m["follow"] for m in _commands(controller, "movej_canfd"))
    max_step = arm_model("RM65").max_speed_rad_s * arm.speed_scale * arm.servo_period_s
    assert np.all(np.abs(np.diff(streamed, axis=0)) <= max_step + 1e-4)


def test_movep_canfd_through_the_sdk(arm, controller):
    arm.move_joints(Q, speed=1.0)
    target = arm.query_state().pose + [0.01, 0.0, -0.01, 0, 0, 0]
    sdk_arm = arm._arm  # the SDK's own call: our driver streams joints, a pose stream is the SDK's business

    def stream():
        sdk_arm.rm_movep_canfd(target.tolist(), False)
        return np.allclose(arm.query_state().pose[:3], target[:3], atol=1e-3)

    wait_until(stream, what="pose reached by movep_canfd")
    assert _commands(controller, "movep_canfd")[-1]["follow"] is False


def test_servo_target_is_clamped_to_the_joint_limits(arm, controller):
    arm.start_servo()
    low, high = arm_model("RM65").limits_rad
    wait_until(lambda: arm.servo(np.full(6, 3.2)) or len(_commands(controller, "movej_canfd")) > 3, what="streaming")
    arm.stop_servo()
    last = joints_from_wire(_commands(controller, "movej_canfd")[-1]["joint"])[:6]
    assert np.all(last <= high + 1e-6) and np.all(last >= low - 1e-6)


def test_stop_halts_a_move(arm, controller):
    arm.move_joints([1.5, 0, 0, 0, 0, 0], speed=0.05, block=False)
    wait_until(lambda: controller.q[0] > 0.01, what="motion")
    arm.stop()
    halted = controller.q
    time.sleep(0.05)
    np.testing.assert_allclose(controller.q, halted)
    assert halted[0] < 1.5


def test_moves_outside_the_limits_are_refused(arm):
    with pytest.raises(ValueError, match="joint limits"):
        arm.move_joints([0, 2.5, 0, 0, 0, 0])
    arm.start_servo()
    with pytest.raises(RuntimeError, match="stop_servo"):
        arm.move_joints(Q)


def test_servo_reconnects_after_the_controller_restarts(arm, controller):
    arm.start_servo()
    wait_until(lambda: arm.servo_sent > 5, what="streaming")
    port, push_port = controller.port, controller.push["port"]
    controller.stop()
    replacement = RealManEmulator(port=port, push_port=push_port)
    timer = threading.Timer(0.5, replacement.start)
    timer.start()
    try:
        timer.join()
        for _ in range(300):  # keep the target fresh while the driver reconnects (bounded by 5 s)
            arm.servo(Q)
            if replacement.received and np.allclose(replacement.q, Q, atol=1e-3):
                break
            time.sleep(0.02)
        assert arm.reconnects == 1
        np.testing.assert_allclose(replacement.q, Q, atol=1e-3)
    finally:
        arm.stop_servo()
        replacement.stop()


def test_rm75(controller):
    with RealManEmulator(model="RM75", push_port=push_port()) as rm75:
        with RealManArm(*rm75.address, model="RM75") as arm:
            q = np.linspace(-0.3, 0.3, 7)
            arm.move_joints(q, speed=1.0)
            np.testing.assert_allclose(arm.query_state().q, q, atol=1e-4)
        with pytest.raises(DeviceConnectionError, match="7 joints"):
            RealManArm(*rm75.address, model="RM65").connect()


def test_unreachable_controller_fails_at_connect():
    with pytest.raises(DeviceConnectionError, match="rm_create_robot_arm failed"):
        RealManArm("127.0.0.1", free_port()).connect()


def test_refused_command_is_an_error(arm, controller):
    with pytest.raises(DeviceError, match="movel: controller refused"):
        arm.move_pose([2.0, 0, 0, 0, 0, 0], linear=True)


def test_stale_servo_target_is_not_followed(arm, controller):
    arm.watchdog_s = 0.05
    arm.start_servo()
    arm.servo(Q)
    wait_until(lambda: arm.servo_sent > 0, what="streaming")
    time.sleep(0.2)
    sent = arm.servo_sent
    time.sleep(0.1)
    assert arm.servo_sent == sent  # holding still: nothing streamed while the target is stale
    assert not np.allclose(controller.q, Q, atol=1e-3)
    arm.stop_servo()
