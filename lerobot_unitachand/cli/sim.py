"""``unitachand sim paired``: simulate the paired glove/Inspire dataset (paper-sized by default).

Demonstrations are staged one by one in ``<out>.stage/`` as they finish; the LeRobot dataset at ``<out>``
appears only when every one is done and written. Rerunning the same command after an interruption resumes
from the staged demonstrations; ``--restart`` discards them and starts clean; a stage left by a different
command (other seed, size or rate) is refused rather than mixed in.
"""

import json
import logging
import shutil
import time
from pathlib import Path

log = logging.getLogger(__name__)


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("sim", help="simulate datasets with the built-in simulator")
    sub = p.add_subparsers(dest="sim", required=True)
    paired = sub.add_parser("paired", help="paired glove + Inspire demonstrations (LeRobot dataset)")
    paired.add_argument("--trajectories", type=int, default=688, help="number of demonstrations (paper: 688)")
    paired.add_argument("--fps", type=int, default=40, help="frame rate (paper: 40 Hz)")
    paired.add_argument("--seed", type=int, default=0)
    paired.add_argument("--out", required=True, help="dataset folder to create")
    paired.add_argument("--repo-id", default="local/unitachand_paired", help="LeRobot repo id recorded in the dataset")
    paired.add_argument("--workers", type=int, default=1, help="processes (same result for any number)")
    paired.add_argument("--restart", action="store_true", help="discard demonstrations staged by an interrupted run")
    paired.set_defaults(func=run_paired)


def run_paired(args) -> int:
    from lerobot_unitachand.datasets.stage import EpisodeStage
    from lerobot_unitachand.datasets.writer import write_dataset
    from lerobot_unitachand.sim.objects import load_object_library
    from lerobot_unitachand.sim.paired import generate, plan, sessions
    from lerobot_unitachand.tactile.canonical import get_projector

    out = Path(args.out)
    if out.exists():
        raise SystemExit(f"--out {out} already exists; choose another folder or delete it")
    if args.fps < 1 or args.workers < 1:
        raise SystemExit(f"--fps and --workers must be >= 1, got {args.fps} and {args.workers}")
    stage_dir = out.with_name(out.name + ".stage")
    request = {"trajectories": args.trajectories, "fps": args.fps, "seed": args.seed}
    _prepare_stage(stage_dir, request, args.restart)
    library = load_object_library()
    specs = plan(args.trajectories, args.seed, library, fps=args.fps)
    start = time.perf_counter()
    try:
        frames = generate(specs, stage_dir, args.workers)
    except KeyboardInterrupt:
        staged = len(EpisodeStage(stage_dir))
        print(f"interrupted: {staged} of {len(specs)} demonstrations are staged in {stage_dir}; rerun the same command to resume")
        return 130
    simulated = time.perf_counter() - start
    if frames:
        print(f"simulated {frames} frames in {simulated:.1f} s ({frames / simulated:.0f} paired frames/s, {args.workers} worker(s))")
    stage = EpisodeStage(stage_dir)
    meta = {"generator": {"command": "unitachand sim paired", **request, "object_set": "paired"},
            "demonstrations": len(specs)}
    write_dataset(sessions(stage, specs, library), out, args.repo_id, "paired", args.fps, get_projector(), extra_meta=meta)
    shutil.rmtree(stage_dir)
    print(f"wrote {out} ({len(specs)} demonstrations) in {time.perf_counter() - start:.1f} s")
    return 0


def _prepare_stage(stage_dir: Path, request: dict, restart: bool) -> None:
    marker = stage_dir / "request.json"
    if stage_dir.exists() and restart:
        log.info("--restart: discarding %s", stage_dir)
        shutil.rmtree(stage_dir)
    if stage_dir.exists():
        staged = json.loads(marker.read_text()) if marker.exists() else None
        if staged != request:
            raise SystemExit(f"{stage_dir} holds demonstrations of a different run ({staged}); pass --restart to discard them")
        return
    stage_dir.mkdir(parents=True)
    marker.write_text(json.dumps(request))
