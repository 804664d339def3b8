"""``unitachand bench drivers``: driver ↔ emulator speed on loopback (host cost only, no device turnaround).

Real devices add their own turnaround: the Inspire hand is expected at 10–30 full tactile sweeps/s, a
RealMan state query at a few ms. These numbers bound what the drivers themselves cost.

The last row is the sustained stock ``lerobot-record`` loop with ``realman_inspire`` (1086 state values),
the glove teleoperator and one 640×480 ``unitachand_sim`` camera at 40 Hz, video encoded while recording:
frames per second of episode, and the loop interval read back from the camera frames' own indices (one
camera period per frame when nothing is skipped or repeated).
"""

import tempfile
import time
from pathlib import Path

import numpy as np

from lerobot_unitachand.bench.report import emit


def add_parser(subparsers) -> None:
    parser = subparsers.add_parser("drivers", help="Inspire / RealMan drivers against their loopback emulators")
    parser.add_argument("--json", action="store_true", help="one JSON object instead of a table")
    parser.add_argument("--seconds", type=float, default=1.0, help="time per measurement")
    parser.add_argument("--record-seconds", type=float, default=10.0,
                        help="length of the lerobot-record episode with one 640x480 camera (0: skip it)")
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


RECORD_FPS = 40


def _record_rows(seconds: float) -> tuple[list[dict], dict]:
    import av

    from lerobot_robot_unitachand.loopback import Loopback, run_lerobot
    from lerobot_robot_unitachand.sim_camera import frame_index
    from lerobot_unitachand.emulators.scene import scene

    with tempfile.TemporaryDirectory() as tmp, Loopback(scene(["ball"])) as rig:
        root = Path(tmp) / "bench"
        result = run_lerobot("record", [
            *rig.robot_flags(), *rig.teleop_flags(),
            f"--robot.cameras={{front: {{type: unitachand_sim, width: 640, height: 480, fps: {RECORD_FPS}}}}}",
            "--dataset.repo_id=local/bench", f"--dataset.root={root}", "--dataset.single_task=bench",
            f"--dataset.fps={RECORD_FPS}", "--dataset.num_episodes=1", f"--dataset.episode_time_s={seconds}",
            "--dataset.reset_time_s=0", "--dataset.video=true", "--dataset.streaming_encoding=true",
            "--dataset.encoder_threads=1", "--dataset.push_to_hub=false", "--play_sounds=false"], Path(tmp))
        if result.returncode:
            raise RuntimeError(f"lerobot-record failed: {result.stderr[-2000:]}")
        with av.open(str(next(root.glob("videos/observation.images.front/*/*.mp4")))) as video:
            indices = np.array([frame_index(f.to_ndarray(format="rgb24")) for f in video.decode(video=0)])
    steps = np.diff(indices) % 2**16  # camera periods between consecutive recorded frames
    slow = sum("Record loop is running slower" in line for line in result.stderr.splitlines())
    row = _row(f"lerobot-record at {RECORD_FPS} Hz, 1 camera 640x480 (frames/s of episode; loop interval)",
               (steps / RECORD_FPS).tolist())
    row.update(n=len(indices), per_s=len(indices) / seconds)
    return [row], {"record_camera_frames_skipped": int(np.maximum(steps - 1, 0).sum()),
                   "record_camera_frames_repeated": int((steps == 0).sum()), "record_slow_loop_warnings": slow}


def _free_udp_port() -> int:
    import socket

    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def run(args) -> int:
    rows = _hand_rows(args.seconds) + _arm_rows(args.seconds)
    extra = {"note": "loopback emulators; per_s = calls per second, p50/p95 per call"}
    if args.record_seconds > 0:
        record_rows, record_extra = _record_rows(args.record_seconds)
        rows += record_rows
        extra.update(record_extra)
    emit("drivers", rows, args.json, extra)
    return 0
