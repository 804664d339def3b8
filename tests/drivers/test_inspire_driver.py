"""Inspire driver ↔ emulator on loopback: register groups, tactile plan, quirks, faults."""

import socket
import struct
import threading
import time

import numpy as np
import pytest

from driver_helpers import free_port, wait_until
from lerobot_unitachand.drivers import inspire_protocol as P
from lerobot_unitachand.drivers.errors import (DeviceConnectionError, DeviceProtocolError, DeviceTimeoutError,
                                               ModbusExceptionError)
from lerobot_unitachand.drivers.inspire_modbus import InspireHand
from lerobot_unitachand.emulators.inspire_server import InspireEmulator

Q = np.array([0.4, 0.6, 0.8, 1.0, 0.3, 0.9])


# -- register groups ------------------------------------------------------------------------------------
def test_angles_round_trip(hand, inspire, hand_model):
    hand.set_speeds(np.ones(6))
    hand.set_angles(Q)
    expected = np.rint(hand_model.q_to_raw(Q)).astype(int)
    assert inspire.read_field(P.ANGLE_SET).tolist() == expected.tolist()
    wait_until(lambda: np.array_equal(inspire.read_field(P.ANGLE_ACT), expected), what="fingers at the target")
    np.testing.assert_allclose(hand.get_angles(), hand_model.raw_to_q(expected))
    np.testing.assert_allclose(hand.get_angles(), Q, atol=1.5e-3)  # one raw step is 1.47 mrad


def test_nan_leaves_a_dof(hand, inspire):
    hand.set_angles(Q)
    before = inspire.read_field(P.ANGLE_SET)
    hand.set_angles(np.where(np.arange(6) == 2, np.nan, 0.1))
    after = inspire.read_field(P.ANGLE_SET)
    assert after[2] == before[2] and not np.array_equal(after, before)


def test_forces_speeds_and_status(hand, inspire):
    hand.set_forces([0.7, 1.4, 2.1, 3.5, 7.0, 0.0])
    assert inspire.read_field(P.FORCE_SET).tolist() == [100, 200, 300, 500, 1000, 0]
    hand.set_speeds([1.0, 0.5, 0.25, 0.1, 0.0, 1.0])
    assert inspire.read_field(P.SPEED_SET).tolist() == [1000, 500, 250, 100, 0, 1000]
    status = hand.status()
    assert status.status == ("position_reached",) * 6
    assert status.errors == {dof: () for dof in P.DOF_NAMES}
    np.testing.assert_allclose(status.temperature_c, 30.0)
    np.testing.assert_allclose(status.current_a, inspire.read_field(P.CURRENT) / 1000)


def test_contact_force_stops_a_closing_finger(hand, inspire):
    taxels = np.zeros(P.N_TAXELS)
    index = [p for p in hand.model.layout.patches if p.finger == "index"]
    taxels[index[0].start:index[-1].stop] = 400  # about 185 × 400 / 80 ≈ 925 raw of contact force on the index
    inspire.set_tactile(taxels)
    hand.set_forces([3.5] * 6)  # raw 500
    hand.set_angles([1.2, 1.2, 1.2, 1.2, 0.5, 1.2])
    wait_until(lambda: hand.status().status[3] == "force_reached", what="index force reached")
    forces = hand.get_forces()
    np.testing.assert_allclose(forces, inspire.read_field(P.FORCE_ACT) * P.FORCE_N_PER_RAW)
    assert forces[3] > 3.5
    assert inspire.read_field(P.ANGLE_ACT)[3] == 1000  # never moved: touching from the start


def test_errors_decode_and_clear(hand, inspire):
    inspire.set_errors([0b1, 0, 0b100, 0, 0b11, 0b10000])
    assert hand.errors() == {"pinky": ("stall",), "ring": (), "middle": ("over_current",), "index": (),
                             "thumb_bend": ("stall", "over_temperature"), "thumb_rotation": ("communication",)}
    wait_until(lambda: hand.status().status[0] == "error", what="STATUS = error on the next tick")
    hand.clear_errors()
    errors = hand.errors()
    assert errors["thumb_bend"] == ("over_temperature",)  # over-temperature is not cleared by CLEAR_ERROR
    assert sum(map(len, errors.values())) == 1


def test_bad_input_names_the_field(hand):
    with pytest.raises(ValueError, match="q_rad"):
        hand.set_angles(np.zeros(5))
    with pytest.raises(ValueError, match="newton"):
        hand.set_forces([8.0] * 6)
    with pytest.raises(ValueError, match="fraction"):
        hand.set_speeds([-0.1] * 6)


# -- tactile --------------------------------------------------------------------------------------------
def test_tactile_bit_exact_with_the_batched_plan(hand, inspire):
    values = np.random.default_rng(1).integers(0, 4096, P.N_TAXELS)
    values[:3] = [0, 4095, 256]  # extremes and a value whose bytes differ under the wrong byte order
    inspire.set_tactile(values)
    inspire.requests.clear()
    taxels = hand.read_tactile()
    assert taxels.shape == (1062,) and np.array_equal(taxels, values)
    reads = [(address, n) for fc, address, n in inspire.requests if fc == P.FC_READ_HOLDING]
    assert len(reads) == 11 and all(n <= 125 for _, n in reads)
    assert reads[0] == (3000, 105) and reads[-1] == (4900, 112)


def test_touch_source_plugs_into_the_emulator(hand_model):
    seen = []

    def touch(q, t):
        seen.append((np.shape(q), t))
        return np.full(P.N_TAXELS, 7.0)

    with InspireEmulator(touch_source=touch, model=hand_model) as emulator, \
            InspireHand(*emulator.address, model=hand_model) as hand:
        wait_until(lambda: seen, what="a tick")
        wait_until(lambda: np.all(hand.read_tactile() == 7), what="touch in the registers")
    assert seen[0][0] == (6,)


# -- quirks ---------------------------------------------------------------------------------------------
def _raw_client(address, rcvbuf: int | None = None) -> socket.socket:
    sock = socket.socket()
    if rcvbuf:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, rcvbuf)
    sock.connect(address)
    sock.settimeout(0.5)
    return sock


def test_replies_carry_the_transaction_id_off_by_one(inspire):
    with _raw_client(inspire.address) as sock:
        sock.sendall(P.frame(41, P.read_pdu(P.ANGLE_ACT.address, 6)))
        reply = sock.recv(64)
        tx, protocol, length, _unit = P.MBAP.unpack(reply[:P.MBAP_SIZE])
        assert (tx, protocol, length, len(reply)) == (42, 0, 2 + 12 + 1, P.MBAP_SIZE + 2 + 12)
        sock.sendall(P.frame(0xFFFF, P.write_single_pdu(P.CLEAR_ERROR.address, 1)))
        ack = sock.recv(64)
        assert len(ack) == P.ACK_SIZE == 12 and ack[:2] == b"\x00\x00"  # wraps around


def test_unread_acks_wedge_a_naive_client_but_not_the_driver(inspire, hand_model):
    angles = P.write_multiple_pdu(P.ANGLE_SET.address, [500] * 6)
    with _raw_client(inspire.address, rcvbuf=1024) as naive:
        for tx in range(3000):  # 36 kB of ACKs that nobody reads
            naive.sendall(P.frame(tx, angles))
        time.sleep(0.2)
        naive.settimeout(0.05)
        received = b""
        try:
            while chunk := naive.recv(65536):
                received += chunk
        except TimeoutError:
            pass
        assert len(received) < 3000 * P.ACK_SIZE  # the emulated hand stopped answering
        naive.sendall(P.frame(1, P.read_pdu(P.ANGLE_ACT.address, 6)))
        with pytest.raises(TimeoutError):
            naive.recv(64)

    with InspireHand(*inspire.address, model=hand_model) as hand:  # reads every ACK: fine for ever
        for _ in range(3000):
            hand.set_angles(Q)
        assert hand.read_tactile().shape == (1062,)


# -- faults ---------------------------------------------------------------------------------------------
def test_reconnects_after_the_emulator_restarts(hand, inspire, hand_model):
    hand.read_tactile()
    port = inspire.port
    inspire.stop()
    values = np.arange(P.N_TAXELS) % 4096
    replacement = InspireEmulator(port=port, model=hand_model)

    def restart():
        time.sleep(0.5)
        replacement.start()
        replacement.set_tactile(values)

    thread = threading.Thread(target=restart)
    thread.start()
    try:
        taxels = hand.read_tactile()  # blocks in the backoff loop, bounded by reconnect_timeout_s = 5 s
        thread.join()
        assert hand.link.reconnects == 1
        assert np.array_equal(taxels, values) or np.array_equal(hand.read_tactile(), values)
    finally:
        thread.join()
        replacement.stop()


def test_dropped_connection_is_reestablished(hand, inspire, caplog):
    hand.get_angles()
    inspire.drop_client()
    hand.get_angles()
    assert hand.link.reconnects == 1
    assert "reconnecting" in caplog.text and "reconnected after" in caplog.text


def test_stale_reply_is_drained(hand, inspire):
    values = np.random.default_rng(2).integers(0, 4096, P.N_TAXELS)
    inspire.set_tactile(values)
    inspire.inject_malformed("duplicate")
    hand.get_angles()  # leaves a second copy of its reply in the socket
    assert np.array_equal(hand.read_tactile(), values)
    assert hand.link.reconnects == 0


def test_stalled_device_raises_a_timeout_naming_the_address(hand, inspire):
    inspire.stall = True
    with pytest.raises(DeviceTimeoutError, match=rf"127\.0\.0\.1:{inspire.port}.*byte 1546.*0\.30 s") as info:
        hand.get_angles()
    assert isinstance(info.value, TimeoutError)
    inspire.stall = False
    hand.get_angles()  # a fresh connection works again


@pytest.mark.parametrize("kind", ["protocol_id", "function", "byte_count"])
def test_malformed_reply_raises_a_protocol_error(hand, inspire, kind):
    inspire.inject_malformed(kind)
    with pytest.raises(DeviceProtocolError, match="reply"):
        hand.read_tactile()
    assert hand.read_tactile().shape == (1062,)


def test_modbus_exception_is_reported(hand):
    with pytest.raises(ModbusExceptionError, match="exception 2") as info:
        hand.link.read(P.MAP_END, 1)
    assert info.value.code == P.EXC_ILLEGAL_ADDRESS
    hand.get_angles()


def test_unreachable_address_fails_at_connect(hand_model):
    hand = InspireHand("127.0.0.1", free_port(), model=hand_model, connect_timeout_s=0.5)
    with pytest.raises(DeviceConnectionError, match="cannot connect"):
        hand.connect()
    with pytest.raises(DeviceConnectionError, match="not connected"):
        hand.get_angles()


def test_reconnect_gives_up_after_its_deadline(hand, inspire):
    hand.link.reconnect_timeout_s = 0.5
    inspire.stop()
    with pytest.raises(DeviceConnectionError, match="could not reconnect within 0.5 s"):
        hand.get_angles()


def test_frame_layout():
    assert P.write_multiple_pdu(1486, [-1, 1000]) == struct.pack(">BHHBHH", 0x10, 1486, 2, 4, 0xFFFF, 1000)
    assert len(P.frame(1, P.write_single_pdu(1004, 1))) == P.ACK_SIZE
