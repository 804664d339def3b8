"""The paper's ablations (App. B) and a paired-data budget curve, trained on one dataset and its split.

Each variant is a draccus override of the paper's recipe (:data:`VARIANTS`); the same base overrides (e.g.
``--epochs``) apply to all. Budget runs train the full recipe on the first demonstrations of one seeded
shuffle of the training split (whole demonstrations, nested subsets) until the frame budget is reached,
for as many optimiser steps as the full-data run, so that only the amount of data differs (validation and
checkpoint cadence scale with the epochs, keeping as many validations as the full run).

Runs live in ``<out>/runs/<name>/`` (``workflow`` layout). A finished run (``encoder/`` present, same config)
is reused and an interrupted one resumes, so a long sweep can be stopped and restarted, or split across
processes with disjoint ``only`` lists and collected by a last call with all of them.
"""

import json
import math
from dataclasses import dataclass
from pathlib import Path

import draccus
import torch

from lerobot_unitachand.alignment.artifact import first_difference, load_encoder
from lerobot_unitachand.alignment.checkpoint import LAST
from lerobot_unitachand.alignment.config import AlignConfig
from lerobot_unitachand.alignment.data import PairedTensors
from lerobot_unitachand.alignment.diagnostics import EncodedSplit, diagnostics, encode, trajectory_similarity
from lerobot_unitachand.alignment.figures import budget_curve, read_log, similarity_heatmaps, validation_curves
from lerobot_unitachand.alignment.tables import markdown_table
from lerobot_unitachand.alignment.train import LOG_NAME, RESUMABLE_CHANGES
from lerobot_unitachand.alignment.variants import BUDGET_MINUTES, FPS, VARIANTS, budget_name
from lerobot_unitachand.alignment.workflow import ENCODER_DIR, run_training

HEATMAP_RUNS = {"full": "Ours", "no_decoder": "w/o UV decoder", "no_aug": "w/o augmentation"}


@dataclass
class RunResult:
    name: str
    cfg: AlignConfig
    records: list[dict]
    diag: dict
    enc: EncodedSplit


def budget_subset(data: PairedTensors, frames: int, seed: int = 0) -> tuple[PairedTensors, int]:
    """All validation frames + the first training demonstrations of a seeded shuffle until ``frames``
    training frames are reached; also returns the number of demonstrations taken."""
    train_traj = data.trajectory[~data.is_val].unique()
    order = train_traj[torch.randperm(len(train_traj), generator=torch.Generator().manual_seed(seed))]
    sizes = torch.stack([(data.trajectory == t).sum() for t in order])
    n_demos = int((torch.cumsum(sizes, 0) < frames).sum()) + 1
    keep = data.is_val | torch.isin(data.trajectory, order[:n_demos])
    return data.subset(keep.nonzero().squeeze(1)), min(n_demos, len(order))


def run_or_reuse(cfg: AlignConfig, data: PairedTensors, out: Path) -> Path:
    """Train ``cfg`` into ``out`` unless a finished run with the same config is there; resume a partial one."""
    encoder = out / ENCODER_DIR
    if encoder.is_dir():
        stored, wanted = load_encoder(encoder).config, cfg
        a, b = draccus.encode(stored), draccus.encode(wanted)
        for name in set(RESUMABLE_CHANGES) - {"epochs"}:  # device, threads, cadence may differ
            a.pop(name), b.pop(name)
        if not first_difference(a, b, "config"):
            return encoder
    run_training(cfg, data, out, resume=(out / "checkpoints" / LAST).exists())
    return encoder


def evaluate_run(name: str, cfg: AlignConfig, data: PairedTensors, out: Path, seed: int) -> RunResult:
    encoder = run_or_reuse(cfg, data, out)
    model = load_encoder(encoder).model
    enc = encode(model, data)
    return RunResult(name, cfg, read_log(out / LOG_NAME), diagnostics(model, data, cfg.retrieval_window, seed, enc), enc)


def summary(run: RunResult) -> dict:
    """One table row: final/best/early validation loss and the diagnostics."""
    val = [r for r in run.records if r["split"] == "val"]
    best = min(val, key=lambda r: r["total"])
    early = min(val, key=lambda r: abs(r["epoch"] + 1 - max(1, run.cfg.epochs // 10)))
    u, recon = run.diag["unitachand"], run.diag["unitachand"]["reconstruction"]
    return {
        "run": run.name, "val_total": val[-1]["total"], "val_total_best": best["total"], "best_epoch": best["epoch"] + 1,
        "val_total_early": early["total"], "val_contrastive": val[-1]["contrastive"],
        "h2r_top1": u["h2r_top1"], "r2h_top1": u["r2h_top1"], "h2r_top5": u["h2r_top5"], "r2h_top5": u["r2h_top5"],
        "pos_cos": u["pos_cos_mean"], "neg_cos": u["neg_cos_mean"], "domain_acc": u["domain_acc"],
        "recon_robot": recon.get("robot", {}).get("all"), "cross_recon": recon.get("robot_from_human", {}).get("all"),
        "linearity": (u["linearity"] or {}).get("latent_mean"), "recon_space": run.cfg.model.recon_target,
    }


def paper_claims(rows: dict[str, dict]) -> list[dict]:
    """The orderings the paper reports (App. B), checked on our numbers, for the runs present."""
    loss = {name: r["val_total"] for name, r in rows.items()}
    top1 = {name: (r["h2r_top1"] + r["r2h_top1"]) / 2 for name, r in rows.items()}
    claims = []

    def claim(text: str, needed: tuple[str, ...], holds) -> None:
        if all(n in rows for n in needed):
            claims.append({"claim": text, "holds": bool(holds())})

    claim("Fig. ablation_aug: final val loss full < w/o Linear Aug < w/o Aug", ("full", "no_linear_aug", "no_aug"),
          lambda: loss["full"] < loss["no_linear_aug"] < loss["no_aug"])
    claim("Fig. ablation: full beats ContrastiveVAE and w/o Aug (final val loss)", ("full", "contrastive_vae", "no_aug"),
          lambda: loss["full"] < min(loss["contrastive_vae"], loss["no_aug"]))
    decoders = ("full", "human_decoder", "robot_decoder", "raw_decoder")
    claim("Fig. decoders: Raw Tactile decoder has the highest final val loss", decoders,
          lambda: max(decoders, key=loss.get) == "raw_decoder")
    claim("Fig. decoders: dual decoder lowest val loss early (epoch ≈ 10 % of training)", decoders[:3],
          lambda: min(decoders[:3], key=lambda n: rows[n]["val_total_early"]) == "full")
    claim("Fig. decoders: dual decoder overfits (final > best by > 5 %), single decoders do not", decoders[:3],
          lambda: rows["full"]["val_total"] > 1.05 * rows["full"]["val_total_best"]
          and all(rows[n]["val_total"] <= 1.05 * rows[n]["val_total_best"] for n in decoders[1:3]))
    claim("Fig. heatmaps: retrieval full > w/o UV decoder > w/o Aug", ("full", "no_decoder", "no_aug"),
          lambda: top1["full"] > top1["no_decoder"] > top1["no_aug"])
    return claims


def ablate(data: PairedTensors, out: str | Path, overrides: list[str], only: list[str] | None = None,
           budget_minutes: tuple[float, ...] = BUDGET_MINUTES, seed: int = 0) -> dict:
    """Train/evaluate the variants and budget runs, write tables and figures to ``out``; returns the JSON."""
    out = Path(out)
    names = list(VARIANTS) if only is None else [n for n in VARIANTS if n in only]
    results = {name: evaluate_run(name, draccus.parse(AlignConfig, args=[*overrides, *VARIANTS[name][1]]),
                                  data, out / "runs" / name, seed) for name in names}
    rows = {name: {"label": VARIANTS[name][0], **summary(r)} for name, r in results.items()}
    report = {"variants": list(rows.values()), "claims": paper_claims(rows),
              "uv_direct": _uv_direct(next(iter(results.values())).diag) if results else None}
    if results:
        validation_curves({VARIANTS[n][0]: r.records for n, r in results.items()}, out / "ablation_curves.png")
        _heatmaps(results, out / "ablation_heatmaps.png")
    budgets = [m for m in budget_minutes if only is None or budget_name(m) in only]
    if budgets:
        report["budget"] = _budget_sweep(data, out, overrides, budgets, seed)
    _write(out, report)
    return report


def _budget_sweep(data: PairedTensors, out: Path, overrides: list[str], minutes: list[float], seed: int) -> list[dict]:
    base = draccus.parse(AlignConfig, args=overrides)
    n_train = int((~data.is_val).sum())
    full_steps = base.epochs * math.ceil(n_train / min(base.batch_size, n_train))
    rows = []
    for m in minutes:
        subset, demos = budget_subset(data, int(round(m * 60 * FPS)), seed)
        used = int((~subset.is_val).sum())
        steps = math.ceil(used / min(base.batch_size, used))
        epochs = math.ceil(full_steps / steps)
        every = {k: max(1, round(getattr(base, k) * epochs / base.epochs)) for k in ("val_every", "checkpoint_every")}
        cfg = draccus.parse(AlignConfig, args=[*overrides, f"--epochs={epochs}", *(f"--{k}={v}" for k, v in every.items())])
        folder = "full" if used == n_train else budget_name(m)  # all the data: the full run itself
        run = evaluate_run(budget_name(m), cfg, subset, out / "runs" / folder, seed)
        u, d = run.diag["unitachand"], run.diag["uv_direct"]
        rows.append({"minutes": m, "frames_requested": int(round(m * 60 * FPS)), "frames_used": used,
                     "minutes_used": used / FPS / 60, "demonstrations": demos, "capped": used < m * 60 * FPS,
                     "epochs": epochs, "steps": epochs * steps,
                     **{k: u[k] for k in ("h2r_top1", "r2h_top1", "h2r_top5", "r2h_top5", "domain_acc")},
                     "cross_recon": u["reconstruction"].get("robot_from_human", {}).get("all"),
                     "uv_direct_h2r_top1": d["h2r_top1"],
                     "uv_direct_cross_recon": d.get("reconstruction", {}).get("robot_from_human", {}).get("all")})
    budget_curve(rows, out / "budget_curve.png")
    return rows


def _uv_direct(diag: dict) -> dict:
    d = diag["uv_direct"]
    return {k: d[k] for k in ("h2r_top1", "r2h_top1", "h2r_top5", "r2h_top5", "pos_cos_mean", "neg_cos_mean")} | {
        "cross_recon": d.get("reconstruction", {}).get("robot_from_human", {}).get("all"),
        "chance_top1": diag["split"]["chance_top1"]}


def _heatmaps(results: dict[str, RunResult], path: Path) -> None:
    """App. B.3's comparison on one validation trajectory, with UV-Direct for reference."""
    present = [n for n in HEATMAP_RUNS if n in results]
    if not present:
        return
    panels, trajectory = {}, None
    for name in present:
        trajectory, sim, direct = trajectory_similarity(results[name].enc, trajectory)
        panels[HEATMAP_RUNS[name]] = sim.numpy()
    panels["UV-Direct"] = direct.numpy()
    similarity_heatmaps(panels, path, f"validation trajectory {trajectory}")


def _write(out: Path, report: dict) -> None:
    out.mkdir(parents=True, exist_ok=True)
    (out / "ablations.json").write_text(json.dumps(report, indent=2) + "\n")
    parts = ["# Alignment ablations\n", markdown_table(report["variants"])]
    if report["uv_direct"]:
        parts += ["\nUV-Direct on the same validation frames:\n", markdown_table([report["uv_direct"]])]
    if report["claims"]:
        parts += ["\nThe paper's orderings on these runs:\n", markdown_table(report["claims"])]
    if report.get("budget"):
        parts += ["\n# Paired-data budget\n", markdown_table(report["budget"])]
    (out / "ablations.md").write_text("".join(parts))
