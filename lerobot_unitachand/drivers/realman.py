"""RealMan RM65 / RM75 arm through the official ``Robotic_Arm`` SDK (robotic-arm 1.1.6), in SI units.

The SDK talks JSON over TCP (port 8080) and, in triple-thread mode, listens for the controller's UDP state
push. This wrapper adds what a teleoperation loop needs on top:

- **state** from the UDP push when it is fresh (no request/response), else one TCP query;
- **blocking moves** (``movej`` / ``movej_p`` / ``movel``) for resets, checked against the joint limits;
- a **servo thread** that streams ``movej_canfd`` at a steady period (default 10 ms, the limit for the
  controller's high-follow mode). ``movej_canfd`` has no reply, so the loop never waits on the network.
  Each tick it moves the last sent joints towards the latest :meth:`RealManArm.servo` target by at most
  ``speed_scale`` × the joint speed limit × period, clamped to the joint limits; a target older than
  ``watchdog_s`` is not followed (the arm holds still) until a fresh one comes;
- **reconnection**: the SDK does not reconnect by itself (after a controller restart every call returns -1),
  so a lost connection gets a new SDK handle, with backoff, for up to ``reconnect_timeout_s``.

The SDK's realtime callback is process-global and reports the controller by IP only (its port field was
seen to be 0 after a reconnect), so pushes are dispatched by IP: one arm per controller IP per process.
"""

import logging
import socket
import threading
import time
from dataclasses import dataclass

import numpy as np

from lerobot_unitachand.drivers.errors import (DeviceConnectionError, DeviceError, DeviceProtocolError,
                                               DeviceTimeoutError)
from lerobot_unitachand.kinematics.realman import arm_model, check_joints, check_pose

log = logging.getLogger(__name__)

DEFAULT_HOST = "192.168.1.18"
DEFAULT_PORT = 8080
_SDK_LOCK = threading.Lock()
_sdk = None
_push_targets: dict[str, "RealManArm"] = {}
_push_callback = None  # kept referenced: the C library holds a pointer to it


def _load_sdk():
    """Import the SDK and initialise it once per process in triple-thread mode (the only one with UDP push)."""
    global _sdk, _push_callback
    with _SDK_LOCK:
        if _sdk is None:
            from Robotic_Arm import rm_robot_interface as sdk

            sdk.rm_init(sdk.rm_thread_mode_e.RM_TRIPLE_MODE_E)
            _push_callback = sdk.rm_realtime_arm_state_callback_ptr(_on_push)
            sdk.rm_realtime_arm_state_call_back(_push_callback)
            _sdk = sdk
        return _sdk


def _on_push(data) -> None:
    arm = _push_targets.get(data.arm_ip.decode(errors="replace"))
    if arm is None or data.errCode != 0:
        return
    dof = arm.model.dof
    q = np.radians(np.array(data.joint_status.joint_position[:dof], dtype=float))
    w = data.waypoint
    pose = np.array([w.position.x, w.position.y, w.position.z, w.euler.rx, w.euler.ry, w.euler.rz], dtype=float)
    arm._pushed = ArmState(time.monotonic(), q, pose, tuple(c for c in data.err.err[:data.err.err_len] if c), "push")


@dataclass(frozen=True)
class ArmState:
    t: float  # time.monotonic() when it was received
    q: np.ndarray  # (dof,) rad
    pose: np.ndarray  # flange [x, y, z, rx, ry, rz] in m, rad (R = Rz·Ry·Rx)
    errors: tuple[int, ...]  # controller error codes, empty when fine
    source: str  # "push" (UDP) or "query" (TCP)


class RealManArm:
    """One arm: joints in rad, poses ``[x, y, z, rx, ry, rz]`` in m and rad, speeds as fractions of the limits."""

    def __init__(self, host: str = DEFAULT_HOST, port: int = DEFAULT_PORT, *, model: str = "RM65",
                 timeout_s: float = 0.5, reconnect_timeout_s: float = 5.0, servo_period_s: float = 0.01,
                 follow: bool = True, speed_scale: float = 0.5, watchdog_s: float = 0.25,
                 push_max_age_s: float = 0.05, sdk_log_level: int = 3):
        if not 0 < speed_scale <= 1:
            raise ValueError(f"speed_scale: expected a fraction in (0, 1], got {speed_scale}")
        self.host, self.port = host, port
        self.model = arm_model(model)
        self.device = f"RealMan {self.model.name} {host}:{port}"
        self.timeout_s, self.reconnect_timeout_s = timeout_s, reconnect_timeout_s
        self.servo_period_s, self.follow, self.speed_scale = servo_period_s, follow, speed_scale
        self.watchdog_s, self.push_max_age_s, self.sdk_log_level = watchdog_s, push_max_age_s, sdk_log_level
        self.reconnects = 0
        self.servo_sent = 0  # movej_canfd commands sent since start_servo()
        self.servo_late = 0  # ticks that started more than one period late
        self._ip = host  # resolved at connect(): pushes are matched by IP
        self._arm = None
        self._retired: list = []  # handles replaced by a reconnection, deleted at close()
        self._pushed: ArmState | None = None
        self._connect_lock = threading.Lock()
        self._target: tuple[np.ndarray, float] | None = None
        self._servo_thread: threading.Thread | None = None
        self._servo_run = threading.Event()

    # -- connection ---------------------------------------------------------------------------------------
    def connect(self) -> "RealManArm":
        sdk = _load_sdk()
        try:
            self._ip = socket.gethostbyname(self.host)
        except OSError as err:
            raise DeviceConnectionError(self.device, f"cannot resolve the host name: {err}") from err
        with self._connect_lock:
            if self._arm is None:
                self._arm = self._create(sdk)
                _push_targets[self._ip] = self
        return self

    def close(self) -> None:
        """Stop streaming and release every SDK handle (the arm keeps its last command)."""
        self.stop_servo()
        with self._connect_lock:
            _push_targets.pop(self._ip, None)
            for arm in [*self._retired, self._arm]:
                if arm is not None:
                    arm.rm_delete_robot_arm()
            self._arm, self._retired = None, []

    def __enter__(self) -> "RealManArm":
        return self.connect()

    def __exit__(self, *exc) -> None:
        self.close()

    def _create(self, sdk):
        arm = sdk.RoboticArm()  # no mode: the process-wide initialisation is done once by _load_sdk
        arm.rm_set_timeout(int(self.timeout_s * 1000))
        handle = arm.rm_create_robot_arm(self._ip, self.port, self.sdk_log_level)
        if handle.id == -1:
            arm.rm_delete_robot_arm()
            raise DeviceConnectionError(self.device, "rm_create_robot_arm failed (unreachable, or the controller did "
                                        "not complete the handshake)")
        if arm.arm_dof != self.model.dof:
            arm.rm_delete_robot_arm()
            raise DeviceConnectionError(self.device, f"controller reports {arm.arm_dof} joints, the {self.model.name} "
                                        f"model has {self.model.dof}")
        return arm

    def _reconnect(self, reason: str, failed) -> None:
        """Replace the SDK handle ``failed`` by a new connection, with backoff, unless another thread already did.

        The old handle is kept until :meth:`close` rather than deleted, because another thread may still be
        inside a call on it (a blocking move, say) and deleting it under that call is not safe.
        """
        with self._connect_lock:
            if self._arm is not failed:
                if self._arm is None:
                    raise DeviceConnectionError(self.device, f"{reason}; closed")
                return
            log.warning("%s: %s; reconnecting (up to %.1f s)", self.device, reason, self.reconnect_timeout_s)
            start = time.monotonic()
            backoff = 0.1
            while True:
                try:
                    new = self._create(_sdk)
                except DeviceConnectionError as err:
                    if time.monotonic() + backoff - start > self.reconnect_timeout_s:
                        raise DeviceConnectionError(self.device, f"{reason}; could not reconnect within "
                                                    f"{self.reconnect_timeout_s:.1f} s") from err
                    time.sleep(backoff)
                    backoff = min(2 * backoff, 1.0)
                    continue
                self._retired.append(failed)
                self._arm = new
                self.reconnects += 1
                log.warning("%s: reconnected after %.2f s", self.device, time.monotonic() - start)
                return

    def _sdk_arm(self):
        arm = self._arm
        if arm is None:
            raise DeviceConnectionError(self.device, "not connected (call connect() first)")
        return arm

    def _call(self, what: str, request) -> object:
        """``request(sdk_arm)``; on a lost connection (SDK code -1) reconnect and try once more. Returns the
        SDK's result (code or (code, data)); raises on a non-zero code."""
        arm = self._sdk_arm()
        result = request(arm)
        if _code(result) == -1:
            self._reconnect(f"{what}: connection lost", arm)
            result = request(self._sdk_arm())
        self._check(_code(result), what)
        return result

    def _check(self, code: int, what: str) -> None:
        if code == 0:
            return
        if code == -1:
            raise DeviceConnectionError(self.device, f"{what}: send failed (connection lost)")
        if code in (-2, -5):
            raise DeviceTimeoutError(self.device, f"{what}: no reply within {self.timeout_s:.2f} s")
        if code == -3:
            raise DeviceProtocolError(self.device, f"{what}: reply did not parse")
        raise DeviceError(self.device, f"{what}: controller refused (SDK code {code})")

    # -- state --------------------------------------------------------------------------------------------
    def state(self) -> ArmState:
        """Latest UDP push if younger than ``push_max_age_s``, else a TCP query (reconnecting once if needed)."""
        pushed = self._pushed
        if pushed is not None and time.monotonic() - pushed.t <= self.push_max_age_s:
            return pushed
        return self.query_state()

    def query_state(self) -> ArmState:
        """One ``get_current_arm_state`` request/response (about 2 ms on loopback)."""
        _, state = self._call("get_current_arm_state", lambda arm: arm.rm_get_current_arm_state())
        return ArmState(time.monotonic(), np.radians(np.asarray(state["joint"][:self.model.dof], dtype=float)),
                        np.asarray(state["pose"], dtype=float),
                        tuple(int(c) for c in state["err"]["err"] if int(c)), "query")

    # -- blocking moves ------------------------------------------------------------------------------------
    def move_joints(self, q_rad, speed: float = 0.2, block: bool = True) -> None:
        """Planned joint move (``movej``) at ``speed`` × the joint speed limits; waits for arrival if ``block``."""
        q = self._check_limits(q_rad)
        self._refuse_while_servoing("move_joints")
        v = _percent(speed)
        self._call("movej", lambda arm: arm.rm_movej(np.degrees(q).tolist(), v, 0, 0, int(block)))

    def move_pose(self, pose, speed: float = 0.2, linear: bool = False, block: bool = True) -> None:
        """Planned move of the flange to ``pose``: straight line (``movel``) or joint space (``movej_p``)."""
        p, v = check_pose(pose).tolist(), _percent(speed)
        self._refuse_while_servoing("move_pose")
        if linear:
            self._call("movel", lambda arm: arm.rm_movel(p, v, 0, 0, int(block)))
        else:
            self._call("movej_p", lambda arm: arm.rm_movej_p(p, v, 0, 0, int(block)))

    def stop(self) -> None:
        """Stop streaming and halt the arm at once (``set_arm_stop``: the current trajectory is discarded)."""
        self.stop_servo()
        self._call("set_arm_stop", lambda arm: arm.rm_set_arm_stop())

    def _check_limits(self, q_rad) -> np.ndarray:
        q = check_joints(self.model, q_rad)
        low, high = self.model.limits_rad
        if np.any(q < low) or np.any(q > high):
            raise ValueError(f"q_rad: outside the {self.model.name} joint limits ±{list(self.model.limit_deg)}°: "
                             f"{np.degrees(q).round(1).tolist()}°")
        return q

    def _refuse_while_servoing(self, what: str) -> None:
        if self._servo_run.is_set():
            raise RuntimeError(f"{what}: the servo stream is running; call stop_servo() first")

    # -- servo stream --------------------------------------------------------------------------------------
    def start_servo(self) -> None:
        """Start the ``movej_canfd`` stream, holding the current joints until :meth:`servo` sets a target."""
        if self._servo_run.is_set():
            return
        q = self.state().q
        self._target = (q, time.monotonic())
        self.servo_sent = self.servo_late = 0
        self._servo_run.set()
        self._servo_thread = threading.Thread(target=self._servo_loop, args=(q,), name="realman-servo", daemon=True)
        self._servo_thread.start()

    def servo(self, q_rad) -> None:
        """Set the streaming target (rad); the servo thread follows it, speed-capped and clamped to the limits."""
        if not self._servo_run.is_set():
            raise RuntimeError("servo: call start_servo() first")
        self._target = (check_joints(self.model, q_rad), time.monotonic())

    def stop_servo(self) -> None:
        self._servo_run.clear()
        if self._servo_thread is not None and self._servo_thread is not threading.current_thread():
            self._servo_thread.join(timeout=self.reconnect_timeout_s + 1.0)
        self._servo_thread = None

    def _servo_loop(self, sent: np.ndarray) -> None:
        period = self.servo_period_s
        max_step = self.model.max_speed_rad_s * self.speed_scale * period
        low, high = self.model.limits_rad
        stale = False
        next_tick = time.perf_counter()
        while self._servo_run.is_set():
            next_tick += period
            delay = next_tick - time.perf_counter()
            if delay > 0:
                time.sleep(delay)
            elif delay < -period:
                self.servo_late += 1
                next_tick = time.perf_counter()
            target, stamp = self._target
            if time.monotonic() - stamp > self.watchdog_s:
                if not stale:
                    log.warning("%s: no servo target for %.2f s; holding still", self.device, self.watchdog_s)
                stale = True
                continue
            stale = False
            sent = np.clip(sent + np.clip(target - sent, -max_step, max_step), low, high)
            arm = self._arm
            if arm is None:
                return  # closed
            code = arm.rm_movej_canfd(np.degrees(sent).tolist(), self.follow, 0, 0, 0)
            if code == 0:
                self.servo_sent += 1
                continue
            try:
                self._reconnect(f"movej_canfd returned {code}", arm)
            except DeviceConnectionError as err:
                log.error("%s: servo stream stopped: %s", self.device, err)
                self._servo_run.clear()


def _code(result) -> int:
    return result[0] if isinstance(result, tuple) else result


def _percent(speed: float) -> int:
    if not 0 < speed <= 1:
        raise ValueError(f"speed: expected a fraction of the maximum in (0, 1], got {speed}")
    return max(1, int(round(speed * 100)))
