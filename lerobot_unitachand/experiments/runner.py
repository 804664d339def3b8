"""Run the paper's experiments end to end with the project's and LeRobot's own command-line tools.

Stages, each cached in the run folder (rerunning skips what is complete, so an interrupted run resumes):
paired data (``unitachand sim paired``) -> alignment (``unitachand align train``) -> demonstrations
(``unitachand demos``; the one-shot mix via ``unitachand dataset mix``) -> policies (stock ``lerobot-train``
with the ready configs of ``policies/configs/``) -> evaluation (stock ``lerobot-eval`` on the task
environments). Training and evaluation run ``workers`` jobs at a time, one CPU thread each, inside
long-lived worker processes that call the tools' own ``main()`` with the job's command line: the same code
path as the console scripts, without paying LeRobot's ~5 s import for every one of dozens of jobs.
"""

import dataclasses
import json
import logging
import os
import shutil
import subprocess
import sys
import time
import multiprocessing as mp
from pathlib import Path

from tqdm import tqdm

from lerobot_unitachand.experiments.sizes import Sizes
from lerobot_unitachand.experiments.tables import Cell, needs_encoder
from lerobot_unitachand.paths import REPO_DIR

log = logging.getLogger(__name__)
BIN = Path(sys.executable).parent
CONFIGS = REPO_DIR / "policies" / "configs"


class StageError(RuntimeError):
    pass


ENV = {"HF_HUB_OFFLINE": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "TOKENIZERS_PARALLELISM": "false"}
TOOLS = {"lerobot-train": "lerobot.scripts.lerobot_train", "lerobot-eval": "lerobot.scripts.lerobot_eval"}


def _failure(tool: str, code, log_file: Path) -> StageError:
    return StageError(f"{tool} failed (exit {code}); log {log_file}:\n{log_file.read_text()[-3000:]}")


def _run(args: list, log_file: Path) -> None:
    """Run a tool as a subprocess, its output (progress bars included) to the terminal and to ``log_file``;
    a failure raises with the log's tail."""
    log_file.parent.mkdir(parents=True, exist_ok=True)
    args = [str(a) for a in args]
    print(f"[experiment] {' '.join([Path(args[0]).name, *args[1:]])}  (log: {log_file})", file=sys.stderr, flush=True)
    with open(log_file, "wb") as out, subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                                       env={**os.environ, **ENV}) as process:
        while chunk := process.stdout.read1(4096):
            out.write(chunk)
            sys.stderr.buffer.write(chunk)
            sys.stderr.flush()
    if process.returncode != 0:
        raise _failure(Path(args[0]).name, process.returncode, log_file)


def _init_tool_worker() -> None:
    os.environ.update(ENV)
    import torch

    torch.set_num_threads(1)


def _tool_job(tool: str, args: list[str], log_file: str) -> str | None:
    """In a worker process: run ``tool``'s ``main()`` on ``args`` with stdout/stderr in ``log_file``.

    Returns None on success, else the error (exceptions do not cross the process boundary reliably)."""
    import importlib
    import traceback

    Path(log_file).parent.mkdir(parents=True, exist_ok=True)
    saved = os.dup(1), os.dup(2)
    argv = sys.argv
    with open(log_file, "w") as out:
        os.dup2(out.fileno(), 1)
        os.dup2(out.fileno(), 2)
        try:
            sys.argv = [tool, *args]
            importlib.import_module(TOOLS[tool]).main()
            return None
        except BaseException as error:  # noqa: BLE001 - SystemExit from argument errors included
            traceback.print_exc()
            return repr(error)
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            sys.argv = argv
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)


def _produce(path: Path, make, keep_partial: bool = False) -> None:
    """Make ``path`` through ``<path>.partial`` (``make(partial)`` runs the tool), renamed when complete, so a
    crash or Ctrl-C never leaves a folder the cache would take for finished. ``keep_partial``: the tool resumes
    an interrupted folder by itself (``sim paired``), so it is kept for the next run."""
    partial = path.with_name(path.name + ".partial")
    if partial.exists() and not keep_partial:
        shutil.rmtree(partial)
    make(partial)
    partial.rename(path)


class Runner:
    def __init__(self, out: Path, sizes: Sizes):
        self.out, self.sizes = Path(out), sizes
        self.data, self.logs = self.out / "data", self.out / "logs"
        self.timings: dict[str, float] = {}
        self._claim_folder()

    def _claim_folder(self) -> None:
        """Record the sizes in ``<out>/sizes.json``; refuse a folder cached with other sizes (it would mix runs)."""
        mine = {k: v for k, v in dataclasses.asdict(self.sizes).items() if k != "workers"}
        stamp = self.out / "sizes.json"
        if stamp.exists():
            theirs = json.loads(stamp.read_text())
            changed = {k: (theirs.get(k), v) for k, v in mine.items() if theirs.get(k) != v}
            if changed:
                raise StageError(f"{self.out} holds a run with other sizes ({', '.join(f'{k}: {a} -> {b}' for k, (a, b) in changed.items())}); "
                                 "use another --out, or delete the folder to start over")
        self.out.mkdir(parents=True, exist_ok=True)
        stamp.write_text(json.dumps(mine, indent=2) + "\n")

    def _stage(self, name: str, fn):
        start = time.perf_counter()
        result = fn()
        self.timings[name] = self.timings.get(name, 0.0) + time.perf_counter() - start
        return result

    # -- data -------------------------------------------------------------------------------------------
    def encoder(self) -> Path:
        """Paired data and the aligned encoders (``<out>/align/encoder``)."""
        s, paired, run = self.sizes, self.data / "paired", self.out / "align"
        if not paired.exists():
            self._stage("paired data", lambda: _produce(paired, lambda to: _run(
                [BIN / "unitachand", "sim", "paired", "--trajectories", s.paired_trajectories, "--seed", s.seed,
                 "--workers", s.workers, "--out", to], self.logs / "paired.log"), keep_partial=True))
        encoder = run / "encoder"
        if not (encoder / "model.safetensors").exists():
            shutil.rmtree(run, ignore_errors=True)
            self._stage("alignment", lambda: _run([BIN / "unitachand", "align", "train", "--dataset", paired, "--output_dir", run,
                                                   "--epochs", s.align_epochs, "--batch_size", s.align_batch, "--lr", s.align_lr,
                                                   "--seed", s.seed], self.logs / "align.log"))
        return encoder

    def alignment_diagnostics(self) -> Path:
        """``unitachand align eval`` of the trained encoder on the paired validation split (tables + figures)."""
        folder = self.out / "align" / "eval"
        if not (folder / "diagnostics.json").exists():
            self._stage("alignment diagnostics", lambda: _run([BIN / "unitachand", "align", "eval", self.out / "align", "--dataset",
                                                               self.data / "paired", "--out", folder], self.logs / "align_eval.log"))
        return folder

    def demos(self, task: str, domain: str, episodes: int) -> Path:
        path = self.data / f"{task}_{domain}_{episodes}"
        if not path.exists():
            args = [BIN / "unitachand", "demos", "--task", task, "--domain", domain, "--episodes", episodes,
                    "--seed", self.sizes.seed + (0 if domain == "human" else 1), "--repo-id", f"local/{path.name}"]
            if task == "oneshot":
                args += ["--image-size", self.sizes.image_size]
            if task == "softhard":
                args += ["--objects", "seen"]  # the paper's human demonstrations use the seen objects
            self._stage("demonstrations", lambda: _produce(path, lambda to: _run([*args, "--out", to],
                                                                                 self.logs / f"demos_{path.name}.log")))
        return path

    def training_data(self, cell: Cell) -> Path:
        s = self.sizes
        if cell.data == "human":
            return self.demos(cell.task, "human", s.demos[cell.task])
        robot = self.demos(cell.task, "robot", s.robot_demos)
        if cell.data == "robot":
            return robot
        human = self.demos(cell.task, "human", s.demos[cell.task])
        mixed = self.data / f"{cell.task}_mixed"
        if not mixed.exists():
            self._stage("co-training mix", lambda: _produce(mixed, lambda to: _run(
                [BIN / "unitachand", "dataset", "mix", "--human", human, "--robot", robot, "--robot-episodes", s.robot_demos,
                 "--robot-weight", s.robot_weight, "--repo-id", f"local/{mixed.name}", "--out", to], self.logs / "mix.log")))
        return mixed

    # -- policies ---------------------------------------------------------------------------------------
    def _policy_dir(self, cell: Cell, seed: int) -> Path:
        return self.out / "policies" / cell.table / f"{cell.config}_seed{seed}"

    def checkpoint(self, cell: Cell, seed: int) -> Path:
        return self._policy_dir(cell, seed) / "checkpoints" / "last" / "pretrained_model"

    def train_job(self, cell: Cell, seed: int, data: Path, encoder: Path | None) -> tuple | None:
        """The ``lerobot-train`` job of a cell and seed, or None when its checkpoint exists."""
        run = self._policy_dir(cell, seed)
        if (self.checkpoint(cell, seed) / "model.safetensors").exists():
            return None
        shutil.rmtree(run, ignore_errors=True)  # an interrupted run: lerobot-train refuses an existing output_dir
        s = self.sizes
        steps = s.steps[cell.task]
        args = [f"--config_path={CONFIGS / (cell.config + '.json')}", f"--dataset.repo_id=local/{data.name}", f"--dataset.root={data}",
                f"--output_dir={run}", f"--steps={steps}", f"--batch_size={s.batch[cell.task]}", f"--seed={seed}", "--num_workers=0",
                "--policy.device=cpu", f"--save_freq={steps}", f"--log_freq={max(steps // 10, 1)}"]
        if encoder is not None:
            args.append(f"--policy.encoder_path={encoder}")
        if cell.task == "oneshot":
            args += [f"--policy.optimizer_lr={s.oneshot_lr}", f"--policy.optimizer_lr_backbone={s.oneshot_lr_backbone}"]
        return "lerobot-train", args, str(self.logs / "train" / f"{cell.table}_{run.name}.log")

    def _eval_dir(self, cell: Cell, seed: int, k: int) -> Path:
        run = self._policy_dir(cell, seed)
        return run.with_name(f"{run.name}_eval{k}")

    def eval_jobs(self, cell: Cell, seed: int) -> list[tuple]:
        """The ``lerobot-eval`` jobs of a cell and seed not yet done."""
        jobs = []
        for k, evaluation in enumerate(cell.evaluations):
            folder = self._eval_dir(cell, seed, k)
            if (folder / "eval_info.json").exists():
                continue
            shutil.rmtree(folder, ignore_errors=True)
            options = [f"--env.{name}={value}" for name, value in evaluation.options]
            if cell.task == "oneshot":
                options.append(f"--env.image_size={self.sizes.image_size}")
            jobs.append(("lerobot-eval", [f"--policy.path={self.checkpoint(cell, seed)}", "--policy.device=cpu",
                                          f"--env.type={evaluation.env_type}", f"--env.domain={evaluation.domain}", *options,
                                          f"--eval.n_episodes={self.sizes.trials}", "--eval.batch_size=1", "--eval.use_async_envs=false",
                                          f"--seed={10_000 + 1000 * seed + k}", f"--output_dir={folder}"],
                         str(self.logs / "eval" / f"{cell.table}_{folder.name}.log")))
        return jobs

    def _pool_run(self, stage: str, jobs: list[tuple], progress: bool) -> None:
        """Run tool jobs ``workers`` at a time; any failure raises after the others finish."""
        jobs = [j for j in jobs if j is not None]
        if not jobs:
            return
        start = time.perf_counter()
        failures = []
        with mp.get_context("spawn").Pool(self.sizes.workers, _init_tool_worker) as pool:
            pending = [(job, pool.apply_async(_tool_job, job)) for job in jobs]
            for job, result in tqdm(pending, desc=stage, unit="job", disable=not progress):
                if (error := result.get()) is not None:
                    failures.append(_failure(job[0], error, Path(job[2])))
        self.timings[stage] = self.timings.get(stage, 0.0) + time.perf_counter() - start
        if failures:
            raise failures[0]

    def run_cells(self, cells: tuple[Cell, ...], progress: bool = True) -> list[dict]:
        """Train and evaluate every cell for every seed; returns one record per (cell, seed)."""
        encoder = None
        if any(needs_encoder(c) for c in cells):
            encoder = self.encoder()
            self.alignment_diagnostics()
        data = {c.key: self.training_data(c) for c in cells}
        runs = [(c, seed) for c in cells for seed in range(self.sizes.seeds)]
        self._pool_run("policy training", [self.train_job(c, s, data[c.key], encoder if needs_encoder(c) else None) for c, s in runs], progress)
        self._pool_run("policy evaluation", [job for c, s in runs for job in self.eval_jobs(c, s)], progress)
        return [{"table": c.table, "row": c.row, "method": c.method, "config": c.config, "seed": s,
                 "results": {e.label: _successes(json.loads((self._eval_dir(c, s, k) / "eval_info.json").read_text()))
                             for k, e in enumerate(c.evaluations)}} for c, s in runs]


def _successes(info: dict) -> list[bool]:
    """The per-episode successes in a lerobot-eval ``eval_info.json`` (0.6.1 layout: ``per_task[].metrics``)."""
    found = [bool(s) for task in info.get("per_task", []) for s in task["metrics"]["successes"]]
    if not found:
        raise StageError(f"eval_info.json without per-episode successes (keys {sorted(info)})")
    return found
