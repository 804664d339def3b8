"""A loopback Inspire RH56DFTP: a Modbus TCP server with the hand's register map, motion and quirks.

What it emulates (see :mod:`lerobot_unitachand.drivers.inspire_protocol` for the map):

- the byte-addressed register file; FC03 reads anywhere in 1000..5123, FC06/FC16 writes to the set-point and
  control fields (other addresses answer Modbus exception 2); ANGLE_SET words of -1 leave that DoF;
- the quirks: replies carry the request's transaction id **plus one**; every write is answered with the
  12-byte ACK; taxels in the layout's byte order (big-endian); one client at a time (others wait in the backlog);
- the small send buffer: the accepted socket's send buffer is shrunk, and a reply that cannot be queued at
  once wedges the connection (no further replies) — what the real hand does to a client that does not read
  its write ACKs. A client that reads every reply never triggers it;
- motion: a background tick moves each DoF towards ANGLE_SET at 2 raw/s per unit of SPEED_SET (full stroke
  in 0.5 s at speed 1000; our assumption). A finger that is closing stops once its contact force reaches
  FORCE_SET. FORCE_ACT = contact force (sum of the finger's taxels / 80, capped at 1000; a crude stand-in)
  plus 20 raw while moving; STATUS = releasing / grasping / position reached / force reached; CURRENT follows;
- touch: ``touch_source(q_rad6, t) -> (1062,) 0..4095`` is called every tick when given; otherwise the taxels
  keep what :meth:`InspireEmulator.set_tactile` wrote (zeros at start);
- faults for tests: :attr:`stall` (read requests, never answer), :meth:`drop_client`, and
  :meth:`inject_malformed` (the next reply is corrupted, or duplicated, in a chosen way).
"""

import collections
import logging
import socket
import threading
import time
from typing import Callable

import numpy as np

from lerobot_unitachand.drivers import inspire_protocol as P
from lerobot_unitachand.kinematics.inspire import InspireHandModel
from lerobot_unitachand.emulators.tcp_server import SingleClientServer, recv_exact

log = logging.getLogger(__name__)

TouchSource = Callable[[np.ndarray, float], np.ndarray]

RAW_PER_S_PER_SPEED = 2.0
MOTION_FORCE_RAW = 20
CONTACT_SCALE = 80.0
SEND_BUFFER_BYTES = 4096
MALFORMATIONS = ("protocol_id", "function", "byte_count", "duplicate")


class InspireEmulator(SingleClientServer):
    name = "Inspire emulator"

    def __init__(self, host: str = "127.0.0.1", port: int = 0, *, touch_source: TouchSource | None = None,
                 model: InspireHandModel | None = None, tick_hz: float = 100.0):
        super().__init__(host, port)
        self.touch_source = touch_source
        self.model = model if model is not None else InspireHandModel()
        self._taxel_dtype = P.taxel_dtype(self.model.layout)
        fingers = ("pinky", "ring", "middle", "index", "thumb")  # DoF order; thumb rotation feels no contact
        self._finger_taxels = [np.concatenate([np.arange(p.start, p.stop) for p in self.model.layout.patches
                                               if p.finger == finger]) for finger in fingers]
        self.tick_hz = tick_hz
        self.stall = False
        self.requests: collections.deque[tuple[int, int, int]] = collections.deque(maxlen=4096)  # (fc, address, n)
        self._malformed: str | None = None
        self._mem = bytearray(P.MAP_END)
        self._lock = threading.Lock()
        self._angle = np.full(P.N_DOF, float(P.RAW_MAX))
        self._ticker: threading.Thread | None = None
        self._power_on()

    def _power_on(self) -> None:
        self._put(P.HAND_ID, [P.UNIT_ID])
        for default, live, value in ((P.DEFAULT_SPEED_SET, P.SPEED_SET, 1000), (P.DEFAULT_FORCE_SET, P.FORCE_SET, 500)):
            self._put(default, [value] * P.N_DOF)
            self._put(live, [value] * P.N_DOF)
        self._put(P.ANGLE_SET, self._angle)
        self._put(P.ANGLE_ACT, self._angle)
        self._put(P.STATUS, [2] * P.N_DOF)
        self._put(P.TEMP, [30] * P.N_DOF)

    # -- lifecycle -----------------------------------------------------------------------------------------
    def start(self) -> "InspireEmulator":
        super().start()
        self._ticker = threading.Thread(target=self._tick_loop, name=f"inspire-tick-{self.port}", daemon=True)
        self._ticker.start()
        return self

    def stop(self) -> None:
        super().stop()
        if self._ticker is not None:
            self._ticker.join(timeout=2.0)
            self._ticker = None

    # -- test and simulator access -------------------------------------------------------------------------
    def read_field(self, field: P.Field) -> np.ndarray:
        with self._lock:
            return self._get(field)

    def set_tactile(self, values) -> None:
        """Taxels 0..4095 in Modbus address order (1062,)."""
        with self._lock:
            self._put(P.TACTILE, _check_taxels(values, "values"))

    def tactile(self) -> np.ndarray:
        return self.read_field(P.TACTILE)

    def set_errors(self, codes) -> None:
        """Latch hand faults: per DoF an ERROR bit mask (bits: stall, over-temp, over-current, motor, comm)."""
        with self._lock:
            self._put(P.ERROR, np.asarray(codes, dtype=int))

    def inject_malformed(self, kind: str) -> None:
        """Corrupt the next reply: its protocol id, its function code, its FC03 byte count, or send it twice
        (the second copy is a stale reply that the client must drain before its next request)."""
        if kind not in MALFORMATIONS:
            raise ValueError(f"kind: expected one of {MALFORMATIONS}, got {kind!r}")
        self._malformed = kind

    # -- register file -------------------------------------------------------------------------------------
    def _dtype(self, field: P.Field) -> np.dtype:
        if field.width == 1:
            return np.dtype(np.uint8)
        return self._taxel_dtype if field is P.TACTILE else np.dtype(">i2")

    def _get(self, field: P.Field) -> np.ndarray:
        raw = bytes(self._mem[field.address:field.address + field.n_bytes])
        return np.frombuffer(raw, dtype=self._dtype(field)).astype(int)

    def _put(self, field: P.Field, values) -> None:
        arr = np.rint(np.asarray(values, dtype=float)).astype(int)
        self._mem[field.address:field.address + field.n_bytes] = (arr & 0xFF if field.width == 1 else arr).astype(
            self._dtype(field)).tobytes()

    def _write(self, address: int, words: list[int], single: bool) -> int | None:
        """Apply a write; None when it is accepted, else a Modbus exception code."""
        field = next((f for f in P.WRITABLE if f.address <= address < f.address + f.n_bytes), None)
        if field is None:
            return P.EXC_ILLEGAL_ADDRESS
        if field.width == 1:
            if not single:
                return P.EXC_ILLEGAL_ADDRESS
            self._mem[address] = words[0] & 0xFF
        else:
            first = (address - field.address) // 2
            if (address - field.address) % 2 or first + len(words) > field.count:
                return P.EXC_ILLEGAL_ADDRESS
            values = self._get(field)
            new = np.array([w - 0x10000 if w & 0x8000 else w for w in words])
            if field is P.ANGLE_SET:
                new = np.where(new == P.RAW_LEAVE, values[first:first + len(new)], new)
            values[first:first + len(new)] = np.clip(new, 0, P.RAW_MAX)
            self._put(field, values)
        if field is P.CLEAR_ERROR and self._mem[address]:
            self._put(P.ERROR, self._get(P.ERROR) & 0b10)  # over-temperature stays latched
            self._mem[address] = 0
        return None

    # -- Modbus server -------------------------------------------------------------------------------------
    def serve_client(self, conn: socket.socket) -> None:
        conn.setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF, SEND_BUFFER_BYTES)
        wedged = False
        while True:
            header = recv_exact(conn, P.MBAP_SIZE)
            if header is None:
                return
            tx, protocol, length, unit = P.MBAP.unpack(header)
            pdu = recv_exact(conn, max(0, length - 1))
            if pdu is None:
                return
            if protocol != 0 or not pdu:
                log.warning("%s: ignoring malformed request %s", self.name, (header + pdu).hex())
                continue
            reply = self._answer(pdu)
            log.debug("%s: tx %d request %s -> %s", self.name, tx, pdu.hex(), reply.hex())
            if self.stall or wedged:
                continue
            adu = self._corrupt(P.frame(tx + 1, reply, unit))
            try:
                sent = conn.send(adu, socket.MSG_DONTWAIT)
            except BlockingIOError:
                sent = 0
            if sent < len(adu):
                wedged = True
                log.warning("%s: send buffer full (the client is not reading its replies): no more replies on "
                            "this connection, as the real hand does", self.name)

    def _answer(self, pdu: bytes) -> bytes:
        function = pdu[0]
        if function == P.FC_READ_HOLDING and len(pdu) == 5:
            address, n = int.from_bytes(pdu[1:3], "big"), int.from_bytes(pdu[3:5], "big")
            self.requests.append((function, address, n))
            if not 0 < n <= P.MAX_READ_REGISTERS:
                return bytes([function | 0x80, P.EXC_ILLEGAL_VALUE])
            if address < P.HAND_ID.address or address + 2 * n > P.MAP_END:
                return bytes([function | 0x80, P.EXC_ILLEGAL_ADDRESS])
            with self._lock:
                data = bytes(self._mem[address:address + 2 * n])
            return bytes([function, 2 * n]) + data
        if function == P.FC_WRITE_SINGLE and len(pdu) == 5:
            address, word = int.from_bytes(pdu[1:3], "big"), int.from_bytes(pdu[3:5], "big")
            self.requests.append((function, address, 1))
            with self._lock:
                error = self._write(address, [word], single=True)
            return pdu if error is None else bytes([function | 0x80, error])
        if function == P.FC_WRITE_MULTIPLE and len(pdu) >= 6:
            address, n, count = int.from_bytes(pdu[1:3], "big"), int.from_bytes(pdu[3:5], "big"), pdu[5]
            self.requests.append((function, address, n))
            if count != 2 * n or len(pdu) != 6 + count or not 0 < n <= P.MAX_WRITE_REGISTERS:
                return bytes([function | 0x80, P.EXC_ILLEGAL_VALUE])
            words = [int.from_bytes(pdu[6 + 2 * i:8 + 2 * i], "big") for i in range(n)]
            with self._lock:
                error = self._write(address, words, single=False)
            return pdu[:5] if error is None else bytes([function | 0x80, error])
        return bytes([function | 0x80, P.EXC_ILLEGAL_FUNCTION])

    def _corrupt(self, adu: bytes) -> bytes:
        kind, self._malformed = self._malformed, None
        if kind is None:
            return adu
        out = bytearray(adu)
        if kind == "duplicate":
            out += adu
        elif kind == "protocol_id":
            out[2:4] = b"\x00\x07"
        elif kind == "function":
            out[P.MBAP_SIZE] ^= 0x04
        else:  # byte_count: claims one register fewer than it carries
            out[P.MBAP_SIZE + 1] = max(0, out[P.MBAP_SIZE + 1] - 2)
        log.warning("%s: sending a malformed reply (%s)", self.name, kind)
        return bytes(out)

    # -- physics -------------------------------------------------------------------------------------------
    def _tick_loop(self) -> None:
        period = 1.0 / self.tick_hz
        last = time.monotonic()
        while self._running.is_set():
            time.sleep(period)
            now = time.monotonic()
            self.tick(now - last, now)
            last = now

    def tick(self, dt: float, t: float) -> None:
        """Advance the fingers by ``dt`` seconds and refresh the taxels (called by the background thread)."""
        q = self.model.raw_to_q(self._angle)
        taxels = None if self.touch_source is None else _check_taxels(self.touch_source(q, t), "touch_source output")
        with self._lock:
            if taxels is not None:
                self._put(P.TACTILE, taxels)
            target = self._get(P.ANGLE_SET).astype(float)
            force_limit = self._get(P.FORCE_SET)
            faulted = self._get(P.ERROR) != 0
            contact = self._contact_force()
            step = RAW_PER_S_PER_SPEED * self._get(P.SPEED_SET) * dt
            delta = np.clip(target - self._angle, -step, step)
            closing = delta < 0
            blocked = closing & (contact >= force_limit)
            moving = (delta != 0) & ~blocked & ~faulted
            self._angle = np.where(moving, self._angle + delta, self._angle)
            status = np.where(np.abs(target - self._angle) < 0.5, 2, np.where(closing, 1, 0))
            status = np.where(blocked, 3, np.where(faulted, 255, status))
            self._put(P.ANGLE_ACT, self._angle)
            self._put(P.FORCE_ACT, np.minimum(contact + MOTION_FORCE_RAW * moving, P.RAW_MAX))
            self._put(P.CURRENT, 50 + 250 * moving + contact // 2)
            self._put(P.STATUS, status)

    def _contact_force(self) -> np.ndarray:
        """Raw force per DoF from the taxels of its finger (thumb bend: the thumb; thumb rotation: none)."""
        taxels = self._get(P.TACTILE)
        force = np.zeros(P.N_DOF, dtype=int)
        for dof, index in enumerate(self._finger_taxels):
            force[dof] = min(P.RAW_MAX, int(taxels[index].sum() / CONTACT_SCALE))
        return force


def _check_taxels(values, name: str) -> np.ndarray:
    arr = np.asarray(values, dtype=float)
    if arr.shape != (P.N_TAXELS,):
        raise ValueError(f"{name}: expected shape (1062,) in Modbus address order, got {arr.shape}")
    if not np.all(np.isfinite(arr)) or arr.min() < 0 or arr.max() > P.TAXEL_MAX:
        raise ValueError(f"{name}: expected finite taxel values in 0..4095, got range "
                         f"[{np.nanmin(arr):g}, {np.nanmax(arr):g}]")
    return arr
