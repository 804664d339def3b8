"""``unitachand bench drivers``: driver ↔ emulator speed on loopback (host cost only, no device turnaround).

Real devices add their own turnaround: the Inspire hand is expected at 10–30 full tactile sweeps/s, a
RealMan state query at a few ms. These numbers bound what the drivers themselves cost.
"""

import time

import numpy as np

from lerobot_unitachand.bench.report import emit


def add_parser(subparsers) -> None:
    parser = subparsers.add_parser("drivers", help="Inspire / RealMan drivers against their loopback emulators")
    parser.add_argument("--json", action="store_true", help="one JSON object instead of a table")
    parser.add_argument("--seconds", type=float, default=1.0, help="time per measurement")
    parser.set_defaults(func=run)


def _row(name: str, durations_s: list[float]) -> dict:
    d = np.asarray(durations_s)
    return {"measure": name, "n": int(d.size), "per_s": float(d.size / d.sum()),
            "p50_ms": float(np.percentile(d, 50) * 1e3), "p95_ms": float(np.percentile(d, 95) * 1e3)}


def _time_calls(call, seconds: float) -> list[float]:
    durations, end = [], time.perf_counter() + seconds
    while time.perf_counter() < end:
        start = time.perf_counter()
        call()
        durations.append(time.perf_counter() - start)
    return durations


def _hand_rows(seconds: float) -> list[dict]:
    from lerobot_unitachand.drivers.inspire_modbus import InspireHand
    from lerobot_unitachand.emulators.inspire_server import InspireEmulator

    with InspireEmulator() as emulator, InspireHand(*emulator.address) as hand:
        emulator.set_tactile(np.random.default_rng(0).integers(0, 4096, 1062))
        q = hand.get_angles()
        return [_row("hand: full tactile sweep (11 FC03)", _time_calls(hand.read_tactile, seconds)),
                _row("hand: set_angles + ACK (FC16)", _time_calls(lambda: hand.set_angles(q), seconds)),
                _row("hand: status (2 FC03)", _time_calls(hand.status, seconds))]


def _arm_rows(seconds: float) -> list[dict]:
    from lerobot_unitachand.drivers.realman import RealManArm
    from lerobot_unitachand.emulators.realman_server import RealManEmulator

    with RealManEmulator(push_port=_free_udp_port()) as emulator, RealManArm(*emulator.address) as arm:
        targets = iter(np.tile([[0.1, 0, 0, 0, 0, 0], [0.0] * 6], (100_000, 1)))
        rows = [_row("arm: get_current_arm_state (TCP)", _time_calls(arm.query_state, seconds)),
                _row("arm: movej command + ack (non-blocking)",
                     _time_calls(lambda: arm.move_joints(next(targets), speed=1.0, block=False), seconds))]
        arm.stop()
        emulator.received.clear()
        arm.start_servo()
        end = time.perf_counter() + seconds
        while time.perf_counter() < end:
            arm.servo(arm.state().q)
            time.sleep(0.005)
        arm.stop_servo()
        arrivals = [t for t, message in emulator.received if message["command"] == "movej_canfd"]
        rows.append(_row(f"arm: movej_canfd stream interval at the controller ({arm.servo_period_s * 1e3:g} ms "
                         "period)", np.diff(arrivals).tolist()))
        return rows


def _free_udp_port() -> int:
    import socket

    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def run(args) -> int:
    rows = _hand_rows(args.seconds) + _arm_rows(args.seconds)
    emit("drivers", rows, args.json, {"note": "loopback emulators; per_s = calls per second, p50/p95 per call"})
    return 0
