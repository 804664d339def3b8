"""Inspire RH56DFTP hand over Modbus TCP, in SI units.

The framing is written here rather than taken from a stock Modbus client because the hand breaks their
assumptions (see :mod:`.inspire_protocol`): replies carry the transaction id off by one (we never check it),
every write's 12-byte ACK must be read (we always wait for it), and stale bytes are drained before each
request. One lock serialises requests, so a tactile reader and a command writer may share one hand.

Failure behaviour, each with a stated bound:

- unreachable at :meth:`InspireHand.connect`: :class:`DeviceConnectionError` after at most ``connect_timeout_s``;
- connection dropped mid-stream: logged, then reconnected with backoff (first try ≥ 300 ms after the close,
  as the firmware needs) for up to ``reconnect_timeout_s``; the request is retried once on the new connection;
- no reply within ``timeout_s`` (stalled hand): :class:`DeviceTimeoutError` naming the address; the socket
  is closed, so the next request starts on a fresh connection;
- a reply that does not parse: :class:`DeviceProtocolError` (the socket is closed for the same reason).
"""

import logging
import socket
import threading
import time
from dataclasses import dataclass

import numpy as np

from lerobot_unitachand.drivers import inspire_protocol as P
from lerobot_unitachand.drivers.errors import (DeviceConnectionError, DeviceError, DeviceProtocolError,
                                               DeviceTimeoutError, ModbusExceptionError)
from lerobot_unitachand.kinematics.inspire import InspireHandModel

log = logging.getLogger(__name__)

_MAX_BACKOFF_S = 2.0


class ModbusTcpLink:
    """One Modbus TCP connection to a byte-addressed device, tolerant of the Inspire quirks."""

    def __init__(self, host: str, port: int, *, unit_id: int = P.UNIT_ID, timeout_s: float = 0.5,
                 connect_timeout_s: float = 1.0, reconnect_timeout_s: float = 5.0, name: str = "Inspire hand"):
        self.host, self.port, self.unit_id = host, port, unit_id
        self.timeout_s, self.connect_timeout_s = timeout_s, connect_timeout_s
        self.reconnect_timeout_s = reconnect_timeout_s
        self.device = f"{name} {host}:{port}"
        self.reconnects = 0  # successful reconnections since connect()
        self._sock: socket.socket | None = None
        self._wanted = False
        self._closed_at = -np.inf
        self._tx = 0
        self._lock = threading.Lock()

    # -- connection ---------------------------------------------------------------------------------------
    def connect(self) -> None:
        with self._lock:
            self._wanted = True
            if self._sock is None:
                self._wait_reconnect_delay()
                try:
                    self._sock = self._open()
                except OSError as err:
                    self._wanted = False
                    raise DeviceConnectionError(self.device, f"cannot connect within {self.connect_timeout_s:.1f} s: "
                                                f"{err}") from err

    def close(self) -> None:
        with self._lock:
            self._wanted = False
            self._drop()

    def _open(self) -> socket.socket:
        sock = socket.create_connection((self.host, self.port), timeout=self.connect_timeout_s)
        sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        sock.settimeout(self.timeout_s)
        return sock

    def _drop(self) -> None:
        if self._sock is not None:
            self._sock.close()
            self._sock = None
            self._closed_at = time.monotonic()

    def _wait_reconnect_delay(self) -> None:
        wait = self._closed_at + P.RECONNECT_DELAY_S - time.monotonic()
        if wait > 0:
            time.sleep(wait)

    def _reconnect(self, reason: str) -> socket.socket:
        """Re-open the connection with exponential backoff, or raise after ``reconnect_timeout_s``."""
        log.warning("%s: %s; reconnecting (up to %.1f s)", self.device, reason, self.reconnect_timeout_s)
        start = time.monotonic()
        deadline = start + self.reconnect_timeout_s
        backoff = P.RECONNECT_DELAY_S
        while True:
            self._wait_reconnect_delay()
            try:
                self._sock = self._open()
            except OSError as err:
                self._closed_at = time.monotonic()
                if self._closed_at + backoff > deadline:
                    raise DeviceConnectionError(self.device, f"{reason}; could not reconnect within "
                                                f"{self.reconnect_timeout_s:.1f} s: {err}") from err
                time.sleep(max(0.0, backoff - P.RECONNECT_DELAY_S))
                backoff = min(2 * backoff, _MAX_BACKOFF_S)
                continue
            self.reconnects += 1
            log.warning("%s: reconnected after %.2f s", self.device, time.monotonic() - start)
            return self._sock

    # -- requests -----------------------------------------------------------------------------------------
    def read(self, address: int, n_registers: int) -> bytes:
        """FC03: the 2·n bytes starting at byte ``address``."""
        if not 0 < n_registers <= P.MAX_READ_REGISTERS:
            raise ValueError(f"n_registers: expected 1..{P.MAX_READ_REGISTERS}, got {n_registers}")
        what = f"FC03 read of {n_registers} registers at byte {address}"
        pdu = self._transact(P.read_pdu(address, n_registers), what)
        if len(pdu) != 2 + 2 * n_registers or pdu[1] != 2 * n_registers:
            self._fail(f"FC03 reply at byte {address}: {len(pdu)} PDU bytes (byte count field "
                       f"{pdu[1] if len(pdu) > 1 else 'missing'}), expected {2 + 2 * n_registers}")
        return pdu[2:]

    def write(self, address: int, values) -> None:
        """FC06 for one value, FC16 for several; returns once the 12-byte ACK is read."""
        values = [int(v) for v in values]
        if not 0 < len(values) <= P.MAX_WRITE_REGISTERS:
            raise ValueError(f"values: expected 1..{P.MAX_WRITE_REGISTERS} registers, got {len(values)}")
        if len(values) == 1:
            request, what = P.write_single_pdu(address, values[0]), f"FC06 write at byte {address}"
            expected = request
        else:
            request = P.write_multiple_pdu(address, values)
            what = f"FC16 write of {len(values)} registers at byte {address}"
            expected = request[:5]
        pdu = self._transact(request, what)
        if pdu != expected:
            self._fail(f"{what}: ACK {pdu.hex()} does not echo the request ({expected.hex()})")

    def _transact(self, request: bytes, what: str) -> bytes:
        with self._lock:
            if not self._wanted:
                raise DeviceConnectionError(self.device, "not connected (call connect() first)")
            if self._sock is None:
                self._reconnect("connection closed after an error")
            try:
                return self._exchange(request, what)
            except DeviceError:
                raise
            except OSError as err:  # reset, broken pipe, EOF: the connection is gone; retry once on a new one
                self._reconnect(f"connection lost during {what} ({err})")
            try:
                return self._exchange(request, what)
            except DeviceError:
                raise
            except OSError as err:
                raise DeviceConnectionError(self.device, f"connection lost again during {what}: {err}") from err

    def _exchange(self, request: bytes, what: str) -> bytes:
        """One request and its reply on the current socket; any failure closes the socket."""
        sock = self._sock
        self._tx = (self._tx + 1) & 0xFFFF
        try:
            self._drain(sock)
            sock.sendall(P.frame(self._tx, request, self.unit_id))
            return self._receive(sock, request[0], what)
        except TimeoutError as err:  # socket.timeout: the hand took the request and went silent
            self._drop()
            raise DeviceTimeoutError(self.device, f"no reply to {what} within {self.timeout_s:.2f} s "
                                     "(device stalled?)") from err
        except OSError:
            self._drop()
            raise

    def _drain(self, sock: socket.socket) -> None:
        """Discard bytes that arrived unasked (late replies), so the next reply read is ours."""
        stale = 0
        sock.settimeout(0.0)
        while True:
            try:
                chunk = sock.recv(4096)
            except BlockingIOError:
                break
            if not chunk:
                raise ConnectionResetError("peer closed the connection")
            stale += len(chunk)
        sock.settimeout(self.timeout_s)
        if stale:
            log.debug("%s: drained %d stale bytes", self.device, stale)

    def _receive(self, sock: socket.socket, function: int, what: str) -> bytes:
        deadline = time.monotonic() + self.timeout_s
        header = _recv_exact(sock, P.MBAP_SIZE, deadline)
        _tx, protocol, length, _unit = P.MBAP.unpack(header)  # the transaction id is off by one: not checked
        if protocol != 0 or not 2 <= length <= P.MAX_FRAME_LENGTH:
            self._fail(f"malformed reply header {header.hex()} to {what} (protocol id {protocol}, length {length})")
        pdu = _recv_exact(sock, length - 1, deadline)
        if pdu[0] == function | 0x80:
            raise ModbusExceptionError(self.device, f"Modbus exception {pdu[1] if len(pdu) > 1 else '?'} "
                                       f"in reply to {what}", pdu[1] if len(pdu) > 1 else -1)
        if pdu[0] != function:
            self._fail(f"reply function code 0x{pdu[0]:02x} to {what} (expected 0x{function:02x})")
        return pdu

    def _fail(self, message: str):
        self._drop()  # the stream may be out of step: start the next request on a fresh connection
        raise DeviceProtocolError(self.device, message)


def _recv_exact(sock: socket.socket, n: int, deadline: float) -> bytes:
    buf = bytearray()
    while len(buf) < n:
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            raise TimeoutError
        sock.settimeout(remaining)
        chunk = sock.recv(n - len(buf))
        if not chunk:
            raise ConnectionResetError("peer closed the connection")
        buf += chunk
    return bytes(buf)


@dataclass(frozen=True)
class HandStatus:
    """One read of the hand's actual state (DoF order :data:`inspire_protocol.DOF_NAMES`)."""

    t: float  # time.monotonic() when the reads completed
    q: np.ndarray  # (6,) rad
    force_n: np.ndarray  # (6,) N, FORCE_ACT × 7 N / 1000
    current_a: np.ndarray  # (6,) A
    status: tuple[str, ...]  # per DoF, names of STATUS codes
    errors: dict[str, tuple[str, ...]]  # per DoF name, the set error bits (empty: fine)
    temperature_c: np.ndarray  # (6,) °C


class InspireHand:
    """The RH56DFTP in SI units: joint angles in rad, forces in N, taxels 0..4095 in Modbus address order.

    ``model`` (default ``InspireHandModel()``) converts raw 0..1000 ↔ rad, which includes the thumb-rotation
    convention, and carries the tactile layout that gives the read plan and the taxel byte order.
    """

    def __init__(self, host: str = P.DEFAULT_HOST, port: int = P.DEFAULT_PORT, *, unit_id: int = P.UNIT_ID,
                 timeout_s: float = 0.5, connect_timeout_s: float = 1.0, reconnect_timeout_s: float = 5.0,
                 model: InspireHandModel | None = None):
        self.link = ModbusTcpLink(host, port, unit_id=unit_id, timeout_s=timeout_s, connect_timeout_s=connect_timeout_s,
                                  reconnect_timeout_s=reconnect_timeout_s)
        self.model = model if model is not None else InspireHandModel()
        self._plan = P.tactile_read_plan(self.model.layout)
        self._taxel_dtype = P.taxel_dtype(self.model.layout)

    def connect(self, clear_errors: bool = True) -> "InspireHand":
        """Open the connection; by default clear latched faults, as a start-up should (hardware notes §6)."""
        self.link.connect()
        if clear_errors:
            self.clear_errors()
        return self

    def close(self) -> None:
        self.link.close()

    def __enter__(self) -> "InspireHand":
        return self.connect()

    def __exit__(self, *exc) -> None:
        self.close()

    # -- commands -------------------------------------------------------------------------------------------
    def set_angles(self, q_rad) -> None:
        """ANGLE_SET from joint angles (rad); NaN leaves that DoF as it is. Angles outside the model's
        ranges raise ValueError."""
        q = np.asarray(q_rad, dtype=float)
        if q.shape != (P.N_DOF,) or np.isinf(q).any():
            raise ValueError(f"q_rad: expected 6 angles (rad, NaN = leave) in DoF order {', '.join(P.DOF_NAMES)}; "
                             f"got {q!r}")
        raw = np.clip(np.rint(self.model.q_to_raw(np.nan_to_num(q))), 0, P.RAW_MAX).astype(int)
        raw[np.isnan(q)] = P.RAW_LEAVE
        self.link.write(P.ANGLE_SET.address, raw)

    def set_forces(self, newton) -> None:
        """FORCE_SET (per-DoF force limit) in N, 0 .. 7 N (raw 1000 ≈ 7 N)."""
        f = _check_range(newton, "newton", 0.0, P.RAW_MAX * P.FORCE_N_PER_RAW)
        self.link.write(P.FORCE_SET.address, np.rint(f / P.FORCE_N_PER_RAW).astype(int))

    def set_speeds(self, fraction) -> None:
        """SPEED_SET as a fraction 0..1 of the maximum (raw 0..1000; the hand documents no physical unit)."""
        s = _check_range(fraction, "fraction", 0.0, 1.0)
        self.link.write(P.SPEED_SET.address, np.rint(s * P.RAW_MAX).astype(int))

    def clear_errors(self) -> None:
        """CLEAR_ERROR = 1: clears stall, over-current, abnormal and communication faults (not over-temperature)."""
        self.link.write(P.CLEAR_ERROR.address, [1])

    # -- state ----------------------------------------------------------------------------------------------
    def get_angles(self) -> np.ndarray:
        """ANGLE_ACT in rad (raw clipped to 0..1000 first: a reading a step outside must not raise)."""
        raw = _i16(self.link.read(P.ANGLE_ACT.address, P.ANGLE_ACT.n_registers))
        return self.model.raw_to_q(np.clip(raw, 0, P.RAW_MAX))

    def get_forces(self) -> np.ndarray:
        """FORCE_ACT in N (signed)."""
        return _i16(self.link.read(P.FORCE_ACT.address, P.FORCE_ACT.n_registers)) * P.FORCE_N_PER_RAW

    def errors(self) -> dict[str, tuple[str, ...]]:
        return decode_errors(self.link.read(P.ERROR.address, P.ERROR.n_registers))

    def status(self) -> HandStatus:
        """ANGLE_ACT, then FORCE_ACT..TEMP in one read (they are contiguous: bytes 1582..1623)."""
        q = self.get_angles()
        block = self.link.read(P.FORCE_ACT.address, (P.TEMP.address + P.TEMP.n_bytes - P.FORCE_ACT.address) // 2)
        t = time.monotonic()

        def field(f: P.Field) -> bytes:
            return block[f.address - P.FORCE_ACT.address:][:f.n_bytes]

        return HandStatus(
            t=t, q=q, force_n=_i16(field(P.FORCE_ACT)) * P.FORCE_N_PER_RAW, current_a=_i16(field(P.CURRENT)) / 1000.0,
            status=tuple(P.STATUS_NAMES.get(code, f"unknown_{code}") for code in field(P.STATUS)),
            errors=decode_errors(field(P.ERROR)), temperature_c=np.frombuffer(field(P.TEMP), np.uint8).astype(float))

    def read_tactile(self) -> np.ndarray:
        """All 1062 taxels (0..4095, float) in Modbus address order, read with the batched plan (11 FC03 reads).

        Batches are read one after another, so a sweep spans a few milliseconds on the device.
        """
        out = np.empty(P.N_TAXELS)
        for address, n_registers, _names in self._plan:
            offset = (address - P.TACTILE.address) // 2
            out[offset:offset + n_registers] = np.frombuffer(self.link.read(address, n_registers), self._taxel_dtype)
        return out


def decode_errors(raw: bytes) -> dict[str, tuple[str, ...]]:
    return {dof: tuple(name for bit, name in enumerate(P.ERROR_BITS) if code >> bit & 1)
            for dof, code in zip(P.DOF_NAMES, raw)}


def _i16(data: bytes) -> np.ndarray:
    return np.frombuffer(data, dtype=">i2").astype(np.float64)


def _check_range(values, name: str, low: float, high: float) -> np.ndarray:
    arr = np.asarray(values, dtype=float)
    if arr.shape != (P.N_DOF,):
        raise ValueError(f"{name}: expected shape (6,) in DoF order {', '.join(P.DOF_NAMES)}; got shape {arr.shape}")
    if not np.all((arr >= low) & (arr <= high)):
        raise ValueError(f"{name}: expected values in [{low:g}, {high:g}]; got {arr.tolist()}")
    return arr

