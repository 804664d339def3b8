"""``unitachand demo``: the README's main job, end to end on the built-in simulator.

1. project sample glove and Inspire frames (the same objects pressed onto both hands) onto the canonical
   hand's UV map and write the renders;
2. regenerate the paper's tables on the simulator with the experiment runner: paired data -> alignment
   (+ its diagnostics and figures) -> human and one-shot robot demonstrations -> stock ``lerobot-train``
   -> stock ``lerobot-eval`` -> results table, JSON and figure.

Reduced sizes by default (they are printed; about 15 minutes on 2 cores), ``--full`` for the paper's. The
run folder is a cache: a rerun (or a run after Ctrl-C) continues from what is complete.
"""

import dataclasses
import time
from argparse import Namespace
from pathlib import Path

from lerobot_unitachand.cli.experiment import add_size_options, run_tables, sizes_from

DEMO_TABLES = "table2,table3"


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("demo", help="end-to-end demo on the built-in simulator (writes results and figures under --out)")
    p.add_argument("--out", default="outputs/demo", help="output folder")
    p.add_argument("--tables", default=DEMO_TABLES, help=f"comma-separated tables to regenerate (default {DEMO_TABLES}; 'all')")
    add_size_options(p)
    p.set_defaults(func=run)


def run(args) -> int:
    from lerobot_unitachand.cli import render

    out = Path(args.out)
    sizes = sizes_from(args)
    start = time.perf_counter()
    print("[demo] stage 1/2: projecting sample glove and Inspire frames onto the canonical UV map")
    render.run(Namespace(out=str(out / "projection"), frames=None, resolution=512))
    print(f"[demo] stage 2/2: the paper's {args.tables} on the simulator, {'paper' if args.full else 'reduced'} sizes:")
    for name, value in dataclasses.asdict(sizes).items():
        print(f"         {name}: {value}")
    run_tables(out / "experiments", args.tables, sizes, args.json)
    print(f"[demo] done in {time.perf_counter() - start:.0f} s; results in {out / 'experiments'}, "
          f"renders in {out / 'projection'}")
    return 0
