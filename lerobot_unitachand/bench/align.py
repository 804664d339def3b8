"""``unitachand bench align``: alignment training throughput (paper recipe, batch 1024) and single-frame
encoder latency E_H / E_R, per CPU thread count.

The inputs are random tensors with the real sensor structure (the shipped layouts and UV projection): the
networks' cost does not depend on the values. A training step is the trainer's own (augmentation, forward,
composite loss, backward, Adam); latency is one frame through the encoder and the shared head to z, as a
policy calls it.
"""

import os
import time

import numpy as np

from lerobot_unitachand.bench.report import emit


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("align", help="alignment training samples/s (batch 1024) and E_H / E_R latency per frame")
    p.add_argument("--json", action="store_true", help="one JSON object instead of a table")
    p.add_argument("--threads", default=None, help="comma-separated torch thread counts (default: 1 and all cores)")
    p.add_argument("--steps", type=int, default=20, help="training steps timed per thread count")
    p.add_argument("--calls", type=int, default=300, help="single-frame encoder calls timed per thread count")
    p.add_argument("--batch-size", type=int, default=1024, help="training batch (paper: 1024)")
    p.set_defaults(func=run)


def _data(n: int):
    import torch

    from lerobot_unitachand.alignment.data import PairedTensors
    from lerobot_unitachand.alignment.paired_data import align_structure
    from lerobot_unitachand.tactile.canonical import get_projector

    projector = get_projector()
    s = align_structure(projector)
    g = torch.Generator().manual_seed(0)
    trajectory = torch.arange(n) // 25
    rand = lambda *shape: torch.rand(*shape, generator=g)  # noqa: E731
    return PairedTensors(
        glove=rand(n, s.glove_dim), human_pose=rand(n, s.human_pose_dim) * 0.1, robot=rand(n, s.robot_dim),
        robot_pose=rand(n, s.robot_pose_dim), uv_human=rand(n, s.uv_dim), uv_robot=rand(n, s.uv_dim),
        uv_mask_human=torch.as_tensor(projector.compact_mask("glove")),
        uv_mask_robot=torch.as_tensor(projector.compact_mask("inspire")),
        trajectory=trajectory, object_id=trajectory % 50, is_val=trajectory % 10 >= 7, structure=s)


def _row(measure: str, threads: int, durations_s: list[float], items: int) -> dict:
    d = np.asarray(durations_s)
    median = float(np.median(d))
    return {"measure": measure, "threads": threads, "median_ms": median * 1e3,
            "p95_ms": float(np.percentile(d, 95) * 1e3), "per_s": items / median}


def _timed(call, n: int, warmup: int) -> list[float]:
    for _ in range(warmup):
        call()
    out = []
    for _ in range(n):
        start = time.perf_counter()
        call()
        out.append(time.perf_counter() - start)
    return out


def run(args) -> int:
    import torch

    from lerobot_unitachand.alignment.config import AlignConfig
    from lerobot_unitachand.alignment.train import _Run

    cores = len(os.sched_getaffinity(0))
    threads = sorted({int(t) for t in args.threads.split(",")} if args.threads else {1, cores})
    data = _data(max(4 * args.batch_size, 4096))
    run_ = _Run(AlignConfig(batch_size=args.batch_size), data)
    model = run_.model
    frame = data.take(torch.arange(1), ["glove", "human_pose", "robot", "robot_pose"])
    default_threads = torch.get_num_threads()
    rows = []
    try:
        for t in threads:
            torch.set_num_threads(t)
            step = iter(range(10**9))
            model.train()
            rows.append(_row(f"train step (batch {run_.batch_size}), samples/s", t,
                             _timed(lambda: run_.train_step(next(step)), args.steps, 3), run_.batch_size))
            model.eval()
            with torch.inference_mode():
                for name, fn, keys in (("E_H", model.forward_human, ("glove", "human_pose")),
                                       ("E_R", model.forward_robot, ("robot", "robot_pose"))):
                    rows.append(_row(f"{name} -> z, 1 frame, calls/s", t,
                                     _timed(lambda: fn(frame[keys[0]], frame[keys[1]]).z, args.calls, 20), 1))
    finally:
        torch.set_num_threads(default_threads)
    emit("align", rows, args.json, {"torch_default_threads": default_threads, "cpu_cores": cores,
                                    "parameters": sum(p.numel() for p in model.parameters())})
    return 0
