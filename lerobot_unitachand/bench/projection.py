"""``unitachand bench projection``: projection throughput per domain, and cached operator vs per-frame path."""

import time

import numpy as np

from lerobot_unitachand.bench.report import emit


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("projection", help="frames/s of the UV projection (compact, 64², 256², 1024²; batch 1 and 256)")
    p.add_argument("--json", action="store_true")
    p.add_argument("--min-seconds", type=float, default=0.5, help="time each case at least this long")
    p.add_argument("--reference-frames", type=int, default=3, help="frames timed on the slow per-frame reference path")
    p.set_defaults(func=run)


def _rate(fn, batch: int, min_seconds: float) -> float:
    fn()  # warm-up (operator build and caches)
    frames, start = 0, time.perf_counter()
    while (elapsed := time.perf_counter() - start) < min_seconds or frames == 0:
        fn()
        frames += batch
    return frames / elapsed


def run(args) -> int:
    from lerobot_unitachand.tactile.canonical import get_projector
    from lerobot_unitachand.tactile.reference import ReferenceProjector

    projector = get_projector()
    rng = np.random.default_rng(0)
    sizes = {"glove": projector.glove_layout.n_sensors, "inspire": projector.inspire_layout.n_taxels}
    rows = []
    for domain, n in sizes.items():
        for batch in (1, 256):
            x = rng.uniform(0, 4095, (batch, n))
            rows.append({"domain": domain, "output": f"compact ({projector.compact_dim})", "batch": batch,
                         "frames_per_s": _rate(lambda: projector.compact(domain, x), batch, args.min_seconds)})
            for res in (64, 256, 1024):
                rows.append({"domain": domain, "output": f"map {res}²", "batch": batch,
                             "frames_per_s": _rate(lambda: projector.map(domain, x, res), batch, args.min_seconds)})
    reference = ReferenceProjector(projector)
    ratios = {}
    for domain, n in sizes.items():
        frames = rng.uniform(0, 4095, (args.reference_frames, n))
        q = rng.uniform(0, 1, (args.reference_frames, 6)) * projector.robot.q_limits[:, 1]
        start = time.perf_counter()
        for k in range(args.reference_frames):
            if domain == "glove":
                reference.glove_map(frames[k], 1024)
            else:
                reference.inspire_map(frames[k], q[k], 1024)
        ref_fps = args.reference_frames / (time.perf_counter() - start)
        cached = next(r["frames_per_s"] for r in rows if r["domain"] == domain and r["output"] == "map 1024²" and r["batch"] == 1)
        rows.append({"domain": domain, "output": "map 1024² (per-frame reference path)", "batch": 1, "frames_per_s": ref_fps})
        ratios[f"{domain}_cached_over_reference_1024"] = cached / ref_fps
    emit("projection", rows, args.json, ratios)
    return 0
