"""``unitachand bench sim``: paired frames/s of the simulator and where the time goes."""

import tempfile
import time
from pathlib import Path

from lerobot_unitachand.bench.report import emit


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("sim", help="paired frames/s of the simulator, per-stage time, 1 vs N workers")
    p.add_argument("--json", action="store_true")
    p.add_argument("--demonstrations", type=int, default=40, help="demonstrations simulated per measurement")
    p.add_argument("--workers", type=int, default=2, help="worker processes for the parallel measurement")
    p.set_defaults(func=run)


def run(args) -> int:
    from lerobot_unitachand.sim.episode import PairedSimulator
    from lerobot_unitachand.sim.objects import load_object_library
    from lerobot_unitachand.sim.paired import generate, plan
    from lerobot_unitachand.tactile.canonical import get_projector

    library = load_object_library()
    specs = plan(args.demonstrations, 0, library)
    sim = PairedSimulator(get_projector(), library)
    for spec in specs[:2]:  # warm-up: caches (operators, mesh SDF grids)
        sim.run(spec)
    sim.timings.clear()
    frames, start = 0, time.perf_counter()
    for spec in specs:
        frames += sim.run(spec)["meta"]["n_frames"]
    serial = time.perf_counter() - start
    rows = [{"stage": stage, "ms_per_frame": 1000 * t / frames, "share": t / serial} for stage, t in sim.timings.items()]
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        parallel_frames = generate(specs, Path(tmp) / "stage", workers=args.workers, progress=False)
        parallel = time.perf_counter() - start
    extra = {"paired_frames_per_s_1_worker": frames / serial,
             f"paired_frames_per_s_{args.workers}_workers_incl_startup": parallel_frames / parallel,
             "parallel_speedup": (parallel_frames / parallel) / (frames / serial), "frames": frames}
    emit("sim", rows, args.json, extra)
    return 0
