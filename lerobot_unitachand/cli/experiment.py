"""``unitachand experiment {table1,table2,table3,all}``: the paper's tables regenerated on the simulator.

Writes ``results.md`` (our numbers with 95 % intervals beside the paper's), ``results.json`` (every trial,
stage timings) and ``results.png`` under ``--out``; every intermediate (datasets, encoders, policies,
evaluations, logs) stays there too, and a rerun reuses what is complete. Sizes default to the reduced demo
sizes; ``--full`` uses the paper's.
"""

import dataclasses
import json
import time
from pathlib import Path


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("experiment", help="regenerate the paper's tables on the simulator (tables 1-3 or all)")
    p.add_argument("table", choices=("table1", "table2", "table3", "all"))
    p.add_argument("--out", required=True, help="run folder (data, models, evaluations, results.md/json/png)")
    add_size_options(p)
    p.set_defaults(func=run)


def add_size_options(p) -> None:
    p.add_argument("--full", action="store_true", help="paper-sized run (688 paired trajectories, 200 alignment epochs, ...)")
    p.add_argument("--trials", type=int, default=None, help="evaluation episodes per cell (default and --full: 20)")
    p.add_argument("--seeds", type=int, default=None, help="training seeds per cell (default 1)")
    p.add_argument("--workers", type=int, default=None, help="parallel jobs (default 2)")
    p.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                   help="override one size, e.g. paired_trajectories=200, align_epochs=100, steps=600 (every task) "
                        "or steps.oneshot=400; repeatable")
    p.add_argument("--json", action="store_true", help="print the results as JSON")


def sizes_from(args):
    from lerobot_unitachand.experiments.sizes import FULL, REDUCED

    for name in ("trials", "seeds", "workers"):
        value = getattr(args, name)
        if value is not None and value < 1:
            raise SystemExit(f"--{name} must be >= 1, got {value}")
    sizes = (FULL if args.full else REDUCED).with_(trials=args.trials, seeds=args.seeds, workers=args.workers)
    try:
        return sizes.overridden(args.set)
    except ValueError as error:
        raise SystemExit(f"--set: {error}") from None


def run_tables(out: Path, tables: str, sizes, as_json: bool) -> dict:
    from lerobot_unitachand.experiments import report
    from lerobot_unitachand.experiments.runner import Runner, StageError
    from lerobot_unitachand.experiments.tables import cells

    start = time.perf_counter()
    try:
        runner = Runner(out, sizes)
        records = runner.run_cells(cells(tables))
    except (StageError, ValueError) as error:
        raise SystemExit(f"error: {error}") from None
    runner.timings["total"] = time.perf_counter() - start
    result = report.write(out, records, runner.timings, dataclasses.asdict(sizes))
    if as_json:
        print(json.dumps({"rows": result["rows"], "timings_s": result["timings_s"]}, indent=2))
    else:
        print(report.markdown(result["rows"]))
        print("stage times (s): " + ", ".join(f"{k} {v:.0f}" for k, v in runner.timings.items()))
        print(f"wrote {out / 'results.md'}, {out / 'results.json'}, {out / 'results.png'}")
    return result


def run(args) -> int:
    run_tables(Path(args.out), args.table, sizes_from(args), args.json)
    return 0
