"""The Inspire RH56DFTP hand as a LeRobot robot, optionally on the RealMan arm and with the glove recorded.

Base of ``realman_inspire`` (hand + arm) and ``unitachand_paired`` (hand + glove). Each device is read on its
own thread (:class:`Poller`): the hand's status and 1062 taxels in one Modbus cycle that also writes the
newest hand target, the arm's state from its UDP push. ``get_observation`` assembles the newest readings and
``send_action`` only sets targets, so the 40 Hz record loop never waits on a wire.

Safety, with its times (all configurable):

- arm targets pass :class:`ArmLimits` (workspace box, joint limits minus a margin, a per-tick step from the
  measured joints); the driver's servo stream caps the speed again and holds still when its target is
  older than 0.25 s; hand targets are clamped to the hand's range and limited in force (FORCE_SET);
- watchdog (every 20 ms): no action for ``action_timeout_s`` (teleop stream or policy lost, or the caller
  paused) → arm stopped (``set_arm_stop``), hand opened, a WARNING; the next action restarts the stream;
  no reading from a device for ``device_timeout_s`` (unplugged, stalled, or reconnecting for too long)
  → the same stop, an ERROR, and every later call raises :class:`DeviceConnectionError` naming the device;
- ``disconnect`` opens the hand and stops the servo stream.
"""

import logging
import threading
import time

import numpy as np

from lerobot.cameras import make_cameras_from_configs
from lerobot.robots import Robot
from lerobot_robot_unitachand import names
from lerobot_robot_unitachand.arm_side import ArmSide
from lerobot_robot_unitachand.config_inspire_rig import InspireRigConfig
from lerobot_robot_unitachand.glove_hub import GloveRecorder, GloveStreamConfig
from lerobot_robot_unitachand.hand_io import HandIO
from lerobot_robot_unitachand.poller import Poller
from lerobot_unitachand.drivers.errors import DeviceConnectionError, DeviceError
from lerobot_unitachand.drivers.inspire_modbus import InspireHand
from lerobot_unitachand.kinematics.inspire import InspireHandModel

log = logging.getLogger(__name__)

WATCHDOG_PERIOD_S = 0.02


class InspireRig(Robot):
    def __init__(self, config: InspireRigConfig, arm: ArmSide | None, glove: GloveStreamConfig | None,
                 with_forces: bool):
        super().__init__(config)
        self.config = config
        self.arm = arm
        self.hand_model = InspireHandModel(thumb_rotation_convention=config.thumb_rotation_convention)
        self.cameras = make_cameras_from_configs(config.cameras)
        self.glove = GloveRecorder(glove) if glove is not None else None
        self.with_forces = with_forces
        self._state_keys = ((arm.state_keys if arm else []) + names.HAND + (names.FORCE if with_forces else [])
                            + names.taxels(self.hand_model.layout) + (names.HUMAN if glove else []))
        self._action_keys = (arm.action_keys if arm else []) + names.HAND
        self.hand: InspireHand | None = None
        self.hand_poller: Poller | None = None
        self.fault: str | None = None  # set by the watchdog when a device is lost; latched until reconnect
        self._lost: str | None = None  # that device
        self._lock = threading.RLock()  # one command at a time (send_action, watchdog)
        self._running = threading.Event()
        self._watchdog: threading.Thread | None = None

    # -- features -----------------------------------------------------------------------------------------
    @property
    def observation_features(self) -> dict:
        return {**dict.fromkeys(self._state_keys, float),
                **{key: (cam.height, cam.width, 3) for key, cam in self.config.cameras.items()}}

    @property
    def action_features(self) -> dict:
        return dict.fromkeys(self._action_keys, float)

    @property
    def is_connected(self) -> bool:
        return self._running.is_set()

    @property
    def is_calibrated(self) -> bool:
        return True  # the arm and the hand carry their own calibration

    def calibrate(self) -> None:
        pass

    def configure(self) -> None:
        pass  # speeds and force limits are written by the hand cycle (again after every reconnect)

    # -- lifecycle ------------------------------------------------------------------------------------------
    def connect(self, calibrate: bool = True) -> None:
        c = self.config
        self.fault = self._lost = None
        self._last_action_t: float | None = None  # the action watchdog is armed by the first action
        self._stopped = False
        try:
            pollers = [self.arm.connect()] if self.arm else []
            self.hand = InspireHand(c.hand_host, c.hand_port, timeout_s=c.io_timeout_s,
                                    reconnect_timeout_s=c.device_timeout_s, model=self.hand_model).connect()
            self.hand_io = HandIO(self.hand, c.hand_speed, c.hand_force_limit_n)
            self.hand_poller = Poller(self.hand.link.device, self.hand_io.step, c.hand_rate_hz)
            self.hand_poller.start(c.device_timeout_s)
            self._pollers = [*pollers, self.hand_poller]
            if self.glove is not None:
                self.glove.connect()
            for cam in self.cameras.values():
                cam.connect()
        except BaseException:
            self._release()
            raise
        self._running.set()
        self._watchdog = threading.Thread(target=self._watch, name=f"{self.name} watchdog", daemon=True)
        self._watchdog.start()
        log.info("%s connected: %s%s, %d cameras", self, f"{self.arm.device}, " if self.arm else "",
                 self.hand.link.device, len(self.cameras))

    def disconnect(self) -> None:
        """Hand opened, servo stream stopped, every connection closed (the arm keeps its last position)."""
        self._running.clear()
        if self._watchdog is not None:
            self._watchdog.join(timeout=2.0)
        self._release()
        log.info("%s disconnected", self)

    def _release(self) -> None:
        if self.hand_poller is not None:
            self.hand_poller.stop()
        if self.hand is not None:
            if self._lost != self.hand.link.device:
                _best_effort("open the hand", lambda: self.hand.set_angles(self.hand_io.open_q))
            self.hand.close()
        self.hand = self.hand_poller = None
        if self.arm is not None:
            self.arm.close()
        if self.glove is not None:
            self.glove.disconnect()
        for cam in self.cameras.values():
            if cam.is_connected:
                cam.disconnect()

    # -- observation and action -----------------------------------------------------------------------------
    def get_observation(self) -> dict:
        self._check()
        hand = self.hand_poller.value
        parts = [self.arm.values()] if self.arm else []
        parts += [hand.q, hand.force_n, hand.taxels] if self.with_forces else [hand.q, hand.taxels]
        if self.glove is not None:
            parts.append(self.glove.values())
        obs = dict(zip(self._state_keys, np.concatenate(parts).tolist()))
        for key, cam in self.cameras.items():
            obs[key] = cam.read_latest()
        return obs

    def send_action(self, action: dict) -> dict:
        """Arm and hand targets (see the module docstring for the checks); returns what was actually sent."""
        self._check()
        missing = [k for k in self._action_keys if k not in action]
        if missing:
            raise ValueError(f"action: missing {len(missing)} of {self.name}'s action keys (first: {missing[:3]}); "
                             "does the teleoperator use the same action_space?")
        values = np.array([float(action[k]) for k in self._action_keys])
        n_arm = len(self._action_keys) - len(names.HAND)
        with self._lock:
            self._last_action_t = time.monotonic()
            if self._stopped:
                if self.arm:
                    self.arm.resume()
                self._stopped = False
                log.warning("%s: actions again after a watchdog stop: streaming resumed", self)
            sent = []
            if self.arm:
                try:
                    sent.append(self.arm.command(values[:n_arm]))
                except DeviceConnectionError as err:
                    self._lose(self.arm.device, str(err))
                    raise
            self.hand_io.command(values[n_arm:])
            sent.append(self.hand_io.target)
            return dict(zip(self._action_keys, np.concatenate(sent).tolist()))

    # -- watchdog -----------------------------------------------------------------------------------------
    def _check(self) -> None:
        if not self.is_connected:
            raise DeviceConnectionError(self.name, "not connected (call connect() first)")
        if self.fault is not None:
            raise DeviceConnectionError(self.name, f"stopped: {self.fault}; disconnect and reconnect")

    def _watch(self) -> None:
        """Device silence is counted in ticks of this thread (at most two periods each), not in wall time: when
        the whole process stalls (a GIL-holding import, a model load) no device is blamed for it."""
        c = self.config
        seen = {p: (p.ok_t, 0.0) for p in self._pollers}  # poller -> (last reading seen, silent time since)
        last = time.monotonic()
        while self._running.is_set():
            time.sleep(WATCHDOG_PERIOD_S)
            now = time.monotonic()
            tick, last = min(now - last, 2 * WATCHDOG_PERIOD_S), now
            if self.fault is not None:
                continue
            for poller, (ok_t, silent) in seen.items():
                seen[poller] = (poller.ok_t, 0.0) if poller.ok_t != ok_t else (ok_t, silent + tick)
            stale = next((p for p, (_, silent) in seen.items() if silent > c.device_timeout_s), None)
            if stale is not None:
                self._lose(stale.device, f"{stale.device}: no reading for {seen[stale][1]:.2f} s (last error: "
                           f"{stale.error})")
            elif (not self._stopped and self._last_action_t is not None
                  and time.monotonic() - self._last_action_t > c.action_timeout_s):
                self._stop(f"no action for {c.action_timeout_s:.2f} s (teleoperator or policy stream lost, or "
                           "the caller paused, e.g. lerobot-record saving an episode)", logging.WARNING)

    def _lose(self, device: str, fault: str) -> None:
        self._lost, self.fault = device, fault
        self._stop(fault, logging.ERROR)

    def _stop(self, reason: str, level: int) -> None:
        with self._lock:
            log.log(level, "%s watchdog: %s: stopping the arm and opening the hand", self, reason)
            self._stopped = True
            self.hand_io.command(self.hand_io.open_q)
            if self.arm:
                _best_effort("stop the arm", self.arm.stop)


def _best_effort(what: str, call) -> None:
    try:
        call()
    except (DeviceError, OSError) as err:
        log.error("could not %s: %s", what, err)
