"""A loopback RealMan arm controller: the JSON-over-TCP protocol that the official ``Robotic_Arm`` SDK speaks.

Messages are JSON objects, one per line ending in ``\\r\\n``, with fixed-point numbers: joints in 0.001°,
positions in µm, orientations in 0.001 rad. The connect handshake of the SDK (robotic-arm 1.1.6, found by
logging what the closed library sends and answering until ``rm_create_robot_arm`` returned a valid handle)
asks, in order: ``get_arm_software_info``, ``get_arm_current_trajectory``, ``get_realtime_push``,
``get_current_work_frame``, ``get_current_tool_frame``, ``get_install_pose``, ``get_joint_min_pos``,
``get_joint_max_pos``, ``get_joint_max_acc``, ``get_joint_max_speed``, ``get_DH_data``. Each unanswered step
costs the client its 500 ms timeout and leaves the handle id at -1; answering all of them takes ~30 ms.

Motion: ``movej`` (joint space, all joints arriving together at v% of the joint speed limits), ``movel``
(straight line, v% of 0.25 m/s and 0.6 rad/s, IK per tick), ``movej_p`` (IK, then joint space) are
acknowledged with ``receive_state`` and followed by a ``current_trajectory_state`` push on arrival.
``movej_canfd`` / ``movep_canfd`` (no reply) set a follow target approached at the joint speed limits.
``set_arm_stop`` / ``set_arm_slow_stop`` end any motion. While a client is connected and push is enabled,
a ``realtime_arm_joint_state`` UDP datagram goes to the client's address on the push port every
``cycle`` ms; the SDK (triple-thread mode) listens there and hands it to its realtime callback.
Every message in and out is logged at debug level; :attr:`RealManEmulator.received` keeps the last ones
with their arrival time, ``(time.monotonic(), message)``.
"""

import collections
import json
import logging
import socket
import threading
import time

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from lerobot_unitachand.emulators.tcp_server import SingleClientServer
from lerobot_unitachand.kinematics.realman import AlgoKinematics, arm_model, check_joints

log = logging.getLogger(__name__)

MAX_LINE_SPEED_M_S = 0.25
MAX_ANGULAR_SPEED_RAD_S = 0.6


def joints_to_wire(q_rad) -> list[int]:
    return [int(round(v)) for v in np.degrees(q_rad) * 1000]


def joints_from_wire(values) -> np.ndarray:
    return np.radians(np.asarray(values, dtype=float) / 1000)


def pose_to_wire(pose) -> list[int]:
    return [int(round(v)) for v in np.concatenate([np.asarray(pose[:3]) * 1e6, np.asarray(pose[3:]) * 1000])]


def pose_from_wire(values) -> np.ndarray:
    arr = np.asarray(values, dtype=float)
    return np.concatenate([arr[:3] / 1e6, arr[3:6] / 1000])


class _Trajectory:
    """A planned move: ``at(elapsed) -> q`` (None when it cannot continue), ``duration`` s."""

    def __init__(self, kind: str, duration: float, at):
        self.kind, self.duration, self.at = kind, duration, at
        self.started = time.monotonic()


class RealManEmulator(SingleClientServer):
    name = "RealMan emulator"

    def __init__(self, host: str = "127.0.0.1", port: int = 0, *, model: str = "RM65", push_port: int = 8089,
                 push_cycle_ms: int = 5, q0_rad=None, tick_hz: float = 200.0):
        super().__init__(host, port)
        self.model = arm_model(model)
        self.kinematics = AlgoKinematics(model)
        self.tick_hz = tick_hz
        self.push = {"cycle": push_cycle_ms, "enable": True, "port": push_port, "ip": "", "force_coordinate": -1,
                     "custom": {}}
        self.received: collections.deque[tuple[float, dict]] = collections.deque(maxlen=4096)
        self._q = np.zeros(self.model.dof) if q0_rad is None else check_joints(self.model, q0_rad, "q0_rad")
        self._trajectory: _Trajectory | None = None
        self._follow: np.ndarray | None = None
        self._status = "idle"
        self._lock = threading.Lock()
        self._send_lock = threading.Lock()
        self._peer_ip: str | None = None
        self._udp: socket.socket | None = None
        self._ticker: threading.Thread | None = None

    # -- lifecycle -----------------------------------------------------------------------------------------
    def start(self) -> "RealManEmulator":
        self._udp = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        super().start()
        self._ticker = threading.Thread(target=self._tick_loop, name=f"realman-tick-{self.port}", daemon=True)
        self._ticker.start()
        return self

    def stop(self) -> None:
        super().stop()
        if self._ticker is not None:
            self._ticker.join(timeout=2.0)
            self._ticker = None
        if self._udp is not None:
            self._udp.close()
            self._udp = None

    @property
    def q(self) -> np.ndarray:
        with self._lock:
            return self._q.copy()

    # -- TCP -----------------------------------------------------------------------------------------------
    def serve_client(self, conn: socket.socket) -> None:
        self._peer_ip = conn.getpeername()[0]
        buf = b""
        try:
            while True:
                chunk = conn.recv(65536)
                if not chunk:
                    return
                buf += chunk
                *lines, buf = buf.split(b"\r\n")
                for line in lines:
                    self._on_line(conn, line)
        finally:
            self._peer_ip = None

    def _on_line(self, conn: socket.socket, line: bytes) -> None:
        if not line.strip():
            return
        log.debug("%s rx %s", self.name, line.decode(errors="replace"))
        try:
            message = json.loads(line)
            command = message["command"]
        except (ValueError, KeyError, TypeError):
            log.warning("%s: ignoring malformed message %r", self.name, line[:200])
            return
        self.received.append((time.monotonic(), message))
        handler = getattr(self, f"_cmd_{command}", None)
        try:
            reply = handler(message) if handler is not None else self._static_reply(command)
        except (KeyError, TypeError, ValueError) as err:
            log.warning("%s: ignoring %s with bad fields (%r): %s", self.name, command, err, line[:200])
            return
        if reply is None and handler is None:
            log.warning("%s: no answer for unsupported command %r", self.name, command)
        if reply is not None:
            self._send(conn, reply)

    def _send(self, conn: socket.socket, message: dict) -> None:
        data = json.dumps(message, separators=(",", ":"))
        log.debug("%s tx %s", self.name, data)
        with self._send_lock:
            conn.sendall(data.encode() + b"\r\n")

    def _push_event(self, message: dict) -> None:
        with self._client_lock:
            conn = self._client
        if conn is not None:
            try:
                self._send(conn, message)
            except OSError as err:
                log.info("%s: could not push %s: %s", self.name, message.get("state"), err)

    # -- queries -------------------------------------------------------------------------------------------
    def _static_reply(self, command: str) -> dict | None:
        m, dof = self.model, self.model.dof
        limits = [int(v * 1000) for v in m.limit_deg]
        replies = {
            "get_arm_software_info": lambda: {
                "state": "arm_software_info", "Product_version": f"{m.name}-B",
                "algorithm_info": {"version": "emulator"}, "dynamic_info": {"model_version": "emulator"},
                **{key: {"build_time": "emulator", "version": "emulator"}
                   for key in ("ctrl_info", "plan_info", "communication_info")}},
            "get_arm_current_trajectory": lambda: {
                "state": "arm_current_trajectory", "type": "movej" if self._trajectory else "none",
                "data": joints_to_wire(self.q)},
            "get_realtime_push": lambda: {"command": "get_realtime_push", **self.push},
            "get_current_work_frame": lambda: {"state": "current_work_frame", "frame_name": "World", "pose": [0] * 6},
            "get_current_tool_frame": lambda: {"state": "current_tool_frame", "tool_name": "Arm_Tip", "pose": [0] * 6,
                                               "payload": 0, "position": [0, 0, 0]},
            "get_install_pose": lambda: {"state": "install_pose", "pose": [0, 0, 0]},
            "get_joint_min_pos": lambda: {"state": "joint_min_pos", "min_pos": [-v for v in limits]},
            "get_joint_max_pos": lambda: {"state": "joint_max_pos", "max_pos": limits},
            "get_joint_max_speed": lambda: {"state": "joint_max_speed",
                                            "joint_speed": [int(v * 1000) for v in m.max_speed_deg_s]},
            "get_joint_max_acc": lambda: {"state": "joint_max_acc", "joint_acc": [600_000] * dof},
            "get_DH_data": lambda: {"command": "get_DH_data", **{
                f"joint_{i + 1}": [round(alpha * 1000), round(a * 1e6), round(d * 1e6), round(off * 1000)]
                for i, (alpha, a, d, off) in enumerate(zip(m.alpha_deg, m.a, m.d, m.offset_deg))}},
            "get_current_arm_state": lambda: {"state": "current_arm_state", "arm_state": {
                "joint": joints_to_wire(self.q), "pose": pose_to_wire(self.kinematics.fk(self.q)), "err": [0]}},
        }
        return replies[command]() if command in replies else None

    def _cmd_set_realtime_push(self, message: dict) -> dict:
        self.push.update({k: message[k] for k in ("cycle", "enable", "port", "ip", "force_coordinate") if k in message})
        return {"command": "set_realtime_push", "state": True}

    # -- motion commands -----------------------------------------------------------------------------------
    def _cmd_movej(self, message: dict) -> dict:
        return self._plan("movej", self._joint_move(joints_from_wire(message["joint"]), message.get("v", 20)))

    def _cmd_movej_p(self, message: dict) -> dict:
        try:
            target = self.kinematics.ik(pose_from_wire(message["pose"]), self.q)
        except ValueError as err:
            log.warning("%s: movej_p: %s", self.name, err)
            return {"command": "movej_p", "receive_state": False}
        return self._plan("movej_p", self._joint_move(target, message.get("v", 20)))

    def _cmd_movel(self, message: dict) -> dict:
        return self._plan("movel", self._line_move(pose_from_wire(message["pose"]), message.get("v", 20)))

    def _cmd_movej_canfd(self, message: dict) -> None:
        self._set_follow(joints_from_wire(message["joint"])[:self.model.dof], "move_through_joint")

    def _cmd_movep_canfd(self, message: dict) -> None:
        try:
            target = self.kinematics.ik(pose_from_wire(message["pose"]), self.q)
        except ValueError as err:
            log.warning("%s: movep_canfd: %s", self.name, err)
            return
        self._set_follow(target, "move_through_pose")

    def _cmd_set_arm_stop(self, message: dict) -> dict:
        self._halt()
        return {"command": "set_arm_stop", "arm_stop": True}

    def _cmd_set_arm_slow_stop(self, message: dict) -> dict:
        self._halt()
        return {"command": "set_arm_slow_stop", "arm_slow_stop": True}

    def _within_limits(self, q: np.ndarray) -> bool:
        low, high = self.model.limits_rad
        return q.shape == (self.model.dof,) and bool(np.all((q >= low) & (q <= high)))

    def _joint_move(self, target: np.ndarray, v_percent) -> _Trajectory | None:
        """All joints at constant speed, arriving together; the slowest sets the pace at v% of its limit."""
        if not self._within_limits(target):
            return None
        start = self.q
        speed = self.model.max_speed_rad_s * float(np.clip(v_percent, 1, 100)) / 100
        duration = float(np.max(np.abs(target - start) / speed))

        def at(elapsed: float) -> np.ndarray:
            return target if elapsed >= duration else start + (target - start) * (elapsed / duration)

        return _Trajectory("move_J", duration, at)

    def _line_move(self, pose: np.ndarray, v_percent) -> _Trajectory | None:
        """Straight line with slerped orientation at v% of the Cartesian limits, IK seeded tick by tick."""
        seed = self.q
        try:
            self.kinematics.ik(pose, seed)
        except ValueError:
            return None
        start = self.kinematics.fk(seed)
        scale = float(np.clip(v_percent, 1, 100)) / 100
        rotations = Rotation.from_euler("xyz", [start[3:], pose[3:]])
        slerp = Slerp([0.0, 1.0], rotations)
        duration = float(max(np.linalg.norm(pose[:3] - start[:3]) / (MAX_LINE_SPEED_M_S * scale),
                             (rotations[0].inv() * rotations[1]).magnitude() / (MAX_ANGULAR_SPEED_RAD_S * scale)))

        def at(elapsed: float) -> np.ndarray | None:
            nonlocal seed
            s = 1.0 if elapsed >= duration else elapsed / duration
            waypoint = np.concatenate([start[:3] + (pose[:3] - start[:3]) * s, slerp(s).as_euler("xyz")])
            try:
                seed = self.kinematics.ik(waypoint, seed)
            except ValueError:
                return None  # the line leaves the workspace: the move ends, reported as failed
            return seed

        return _Trajectory("move_L", duration, at)

    def _plan(self, command: str, trajectory: _Trajectory | None) -> dict:
        if trajectory is None:
            log.warning("%s: %s rejected (outside the joint limits or unreachable)", self.name, command)
            return {"command": command, "receive_state": False}
        with self._lock:
            self._trajectory, self._follow, self._status = trajectory, None, trajectory.kind
        return {"command": command, "receive_state": True}

    def _set_follow(self, target: np.ndarray, status: str) -> None:
        if not self._within_limits(target):
            log.warning("%s: %s target outside the joint limits, ignored", self.name, status)
            return
        with self._lock:
            self._follow, self._trajectory, self._status = target, None, status

    def _halt(self) -> None:
        with self._lock:
            aborted, self._trajectory, self._follow, self._status = self._trajectory, None, None, "idle"
        if aborted is not None:
            self._arrived(False)

    def _arrived(self, ok: bool) -> None:
        self._push_event({"state": "current_trajectory_state", "trajectory_state": ok, "device": 0,
                          "trajectory_connect": 0})

    # -- tick: motion and UDP push -------------------------------------------------------------------------
    def _tick_loop(self) -> None:
        period = 1.0 / self.tick_hz
        last_push = 0.0
        while self._running.is_set():
            time.sleep(period)
            now = time.monotonic()
            self._advance(period, now)
            if self.push["enable"] and now - last_push >= self.push["cycle"] / 1000 - 1e-4:
                last_push = now
                self._send_udp_state()

    def _advance(self, dt: float, now: float) -> None:
        arrived = None
        with self._lock:
            if self._trajectory is not None:
                elapsed = now - self._trajectory.started
                q = self._trajectory.at(elapsed)
                if q is None or elapsed >= self._trajectory.duration:
                    arrived = q is not None
                    self._trajectory, self._status = None, "idle"
                if q is not None:
                    self._q = q
            elif self._follow is not None:
                step = self.model.max_speed_rad_s * dt
                self._q = self._q + np.clip(self._follow - self._q, -step, step)
        if arrived is not None:
            self._arrived(arrived)

    def _send_udp_state(self) -> None:
        peer = self.push["ip"] or self._peer_ip
        if peer is None:
            return
        q = self.q
        pose = self.kinematics.fk(q)
        dof = self.model.dof
        quat = Rotation.from_euler("xyz", pose[3:]).as_quat(scalar_first=True)
        message = {"state": "realtime_arm_joint_state", "err": [0], "arm_current_status": self._status,
                   "joint_status": {"joint_position": joints_to_wire(q), "joint_en_flag": [1] * dof,
                                    "joint_err_code": [0] * dof, "joint_current": [0] * dof,
                                    "joint_temperature": [30_000] * dof, "joint_voltage": [24_000] * dof},
                   "waypoint": {"position": pose_to_wire(pose)[:3], "euler": pose_to_wire(pose)[3:],
                                "quat": [int(round(v * 1e6)) for v in quat]}}
        try:
            self._udp.sendto(json.dumps(message, separators=(",", ":")).encode(), (peer, int(self.push["port"])))
        except OSError as err:
            log.debug("%s: UDP push to %s:%s failed: %s", self.name, peer, self.push["port"], err)
