"""Inspire RH56DFTP over Modbus TCP: the register map, codes and frame layout shared by driver and emulator.

Facts (from the project's hardware research, Inspire §1; no vendor code was used):

- **Byte addressing.** Every address is a byte offset; an FC03 read of N registers at A returns the 2N bytes
  starting at byte A, in address order. 16-bit fields are big-endian on the wire (taxels: see below); 8-bit
  fields (ERROR, STATUS, TEMP) are one byte per DoF in address order, so a read of 3 registers returns 6 of them.
  A single-register write (FC06) to an 8-bit field sets that byte to the low byte of the value (this is how
  the known clients write ``CLEAR_ERROR`` = 1).
- **Quirks.** The firmware echoes the transaction id off by one (clients must not validate it); every write is
  answered by a 12-byte ACK that must be read, or the hand's send buffer fills and it stops answering; wait
  about 300 ms between close and reconnect; one TCP client at a time.
- Taxels: 1062 at bytes 3000..5123 in Modbus address order; the patch table and the byte order are the
  tactile layout's (``lerobot_unitachand.tactile.inspire_layout``); the taxels were found big-endian on real
  hardware, although the manual says low byte first.
- Values: angles 0..1000 (1000 = open; -1 = leave this DoF), forces 0..1000 (raw 1000 ≈ 7 N at the index
  fingertip, a calibration of the DFX), speeds 0..1000, taxels 0..4095.
"""

import struct
from dataclasses import dataclass

import numpy as np

from lerobot_unitachand.tactile.inspire_layout import MAX_READ_REGISTERS, modbus_read_plan  # noqa: F401 - FC03 limit, re-exported

DEFAULT_HOST = "192.168.123.211"
DEFAULT_PORT = 6000
UNIT_ID = 1
RECONNECT_DELAY_S = 0.3

DOF_NAMES = ("pinky", "ring", "middle", "index", "thumb_bend", "thumb_rotation")
N_DOF = 6
RAW_MAX = 1000
RAW_LEAVE = -1  # ANGLE_SET value that leaves a DoF where it is
FORCE_N_PER_RAW = 7.0 / 1000.0  # raw 1000 ≈ 7 N: correlllab's rh56_controller calibration of the DFX index finger
TAXEL_MAX = 4095


@dataclass(frozen=True)
class Field:
    """A block of the register map: ``count`` values of ``width`` bytes starting at byte ``address``."""

    address: int
    count: int
    width: int  # 1: u8 per value; 2: i16 per value, big-endian (taxels: the layout's byte order)

    @property
    def n_bytes(self) -> int:
        return self.count * self.width

    @property
    def n_registers(self) -> int:
        return (self.n_bytes + 1) // 2


HAND_ID = Field(1000, 1, 1)
REDU_RATIO = Field(1002, 1, 1)
CLEAR_ERROR = Field(1004, 1, 1)
SAVE = Field(1005, 1, 1)
RESET_PARA = Field(1006, 1, 1)
GESTURE_FORCE_CLB = Field(1009, 1, 1)
DEFAULT_SPEED_SET = Field(1032, N_DOF, 2)
DEFAULT_FORCE_SET = Field(1044, N_DOF, 2)
POS_SET = Field(1474, N_DOF, 2)
ANGLE_SET = Field(1486, N_DOF, 2)
FORCE_SET = Field(1498, N_DOF, 2)
SPEED_SET = Field(1522, N_DOF, 2)
POS_ACT = Field(1534, N_DOF, 2)
ANGLE_ACT = Field(1546, N_DOF, 2)
FORCE_ACT = Field(1582, N_DOF, 2)
CURRENT = Field(1594, N_DOF, 2)  # mA
ERROR = Field(1606, N_DOF, 1)
STATUS = Field(1612, N_DOF, 1)
TEMP = Field(1618, N_DOF, 1)  # °C
N_TAXELS = 1062
TACTILE = Field(3000, N_TAXELS, 2)

WRITABLE = (HAND_ID, REDU_RATIO, CLEAR_ERROR, SAVE, RESET_PARA, GESTURE_FORCE_CLB, DEFAULT_SPEED_SET,
            DEFAULT_FORCE_SET, POS_SET, ANGLE_SET, FORCE_SET, SPEED_SET)
MAP_END = TACTILE.address + TACTILE.n_bytes  # first byte past the map

STATUS_NAMES = {0: "releasing", 1: "grasping", 2: "position_reached", 3: "force_reached",
                5: "current_protection_stop", 6: "stall_stop", 7: "actuator_fault", 255: "error"}
ERROR_BITS = ("stall", "over_temperature", "over_current", "motor_abnormal", "communication")

# Modbus TCP framing.
MBAP = struct.Struct(">HHHB")  # transaction id, protocol id (0), length (unit id + PDU bytes), unit id
MBAP_SIZE = MBAP.size
FC_READ_HOLDING = 0x03
FC_WRITE_SINGLE = 0x06
FC_WRITE_MULTIPLE = 0x10
MAX_WRITE_REGISTERS = 123  # FC16 limit
ACK_SIZE = MBAP_SIZE + 5  # the 12-byte write ACK: header + fc + address + value/count
MAX_FRAME_LENGTH = 254  # largest MBAP length field (unit id + 253-byte PDU)
EXC_ILLEGAL_FUNCTION, EXC_ILLEGAL_ADDRESS, EXC_ILLEGAL_VALUE = 1, 2, 3


def frame(transaction_id: int, pdu: bytes, unit_id: int = UNIT_ID) -> bytes:
    """One Modbus TCP ADU: MBAP header + PDU."""
    return MBAP.pack(transaction_id & 0xFFFF, 0, len(pdu) + 1, unit_id) + pdu


def read_pdu(address: int, n_registers: int) -> bytes:
    return struct.pack(">BHH", FC_READ_HOLDING, address, n_registers)


def write_single_pdu(address: int, value: int) -> bytes:
    return struct.pack(">BHH", FC_WRITE_SINGLE, address, value & 0xFFFF)


def write_multiple_pdu(address: int, values) -> bytes:
    words = [int(v) & 0xFFFF for v in values]
    return struct.pack(f">BHHB{len(words)}H", FC_WRITE_MULTIPLE, address, len(words), 2 * len(words), *words)


def tactile_read_plan(layout) -> list[tuple[int, int, tuple[str, ...]]]:
    """FC03 batches ``(byte address, registers, patch names)`` for an :class:`InspireLayout`, checked here:
    each batch fits one FC03 read, and the batches tile the tactile block exactly, so that placing batch k
    at offset ``(address - 3000) / 2`` fills the whole vector in Modbus address order.
    """
    plan = sorted((int(a), int(n), tuple(names)) for a, n, names in modbus_read_plan(layout))
    expected = TACTILE.address
    for address, n_registers, names in plan:
        if address != expected or not 0 < n_registers <= MAX_READ_REGISTERS:
            raise ValueError(f"tactile read plan: batch {names} at byte {address} with {n_registers} registers; "
                             f"expected byte {expected} and 1..{MAX_READ_REGISTERS} registers")
        expected += 2 * n_registers
    if expected != MAP_END:
        raise ValueError(f"tactile read plan ends at byte {expected}, expected {MAP_END} (1062 taxels)")
    return plan


def taxel_dtype(layout) -> np.dtype:
    """16-bit taxel words in the layout's byte order (``big`` on the hardware tested so far)."""
    if layout.byte_order not in ("big", "little"):
        raise ValueError(f"layout byte_order: expected 'big' or 'little', got {layout.byte_order!r}")
    return np.dtype(">i2" if layout.byte_order == "big" else "<i2")
