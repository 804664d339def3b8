"""``unitachand demo``: the README's main job, end to end on the built-in simulator.

Today: project sample glove and Inspire frames (the same objects pressed onto both hands) onto the
canonical hand's UV map and write the renders. Later stages (paired data, alignment, policies, evaluation)
join as they land.
"""

import time
from argparse import Namespace
from pathlib import Path


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("demo", help="end-to-end demo on the built-in simulator (writes figures under --out)")
    p.add_argument("--out", default="outputs/demo", help="output folder")
    p.set_defaults(func=run)


def run(args) -> int:
    from lerobot_unitachand.cli import render

    out = Path(args.out)
    start = time.perf_counter()
    print("[demo] stage 1/1: projecting sample glove and Inspire frames onto the canonical UV map")
    render.run(Namespace(out=str(out / "projection"), frames=None, resolution=512))
    print(f"[demo] done in {time.perf_counter() - start:.1f} s; figures in {out}")
    return 0
