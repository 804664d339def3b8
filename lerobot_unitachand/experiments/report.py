"""Results of an experiment run: success rates with 95 % intervals, beside the paper's numbers.

A cell's rate pools its trials over training seeds. The 95 % interval is the wider of two: the Wilson score
interval of the pooled trials (never empty, also at 0/N or N/N, where a bootstrap collapses to a point) and a
two-level bootstrap (resample seeds, then trials within each seed; 2000 draws, percentiles 2.5 and 97.5),
which widens it when training seeds disagree.
"""

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from lerobot_unitachand.experiments.tables import TABLES  # noqa: E402

BOOTSTRAP = 2000


def wilson(successes: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """The Wilson score interval of a binomial proportion, as fractions."""
    p = successes / n
    centre, half = p + z * z / (2 * n), z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return max((centre - half) / (1 + z * z / n), 0.0), min((centre + half) / (1 + z * z / n), 1.0)


def interval(per_seed: list[list[bool]], rng: np.random.Generator) -> tuple[float, float, float]:
    """(rate, low, high) in % from the successes of each seed."""
    seeds = [np.asarray(s, dtype=float) for s in per_seed if len(s)]
    pooled = np.concatenate(seeds)
    draws = []
    for _ in range(BOOTSTRAP):
        picked = [seeds[i] for i in rng.integers(len(seeds), size=len(seeds))]
        draws.append(np.concatenate([s[rng.integers(len(s), size=len(s))] for s in picked]).mean())
    low, high = np.percentile(draws, [2.5, 97.5])
    w_low, w_high = wilson(int(pooled.sum()), len(pooled))
    return 100 * float(pooled.mean()), 100 * float(min(low, w_low)), 100 * float(max(high, w_high))


def summarise(records: list[dict], seed: int = 0) -> list[dict]:
    """One row per (table, row, method, evaluation)."""
    rng = np.random.default_rng(seed)
    rows, order = {}, {}
    for r in records:
        for label, successes in r["results"].items():
            key = (r["table"], r["row"], r["method"], label)
            rows.setdefault(key, []).append(successes)
            order.setdefault(key, len(order))
    out = []
    for key in sorted(rows, key=order.get):
        table, row, method, label = key
        cell = next(c for c in TABLES[table] if c.row == row and c.method == method)
        rate, low, high = interval(rows[key], rng)
        out.append({"table": table, "row": row, "method": method, "evaluation": label, "rate": rate, "ci95": [low, high],
                    "trials": sum(len(s) for s in rows[key]), "seeds": len(rows[key]),
                    "paper": cell.paper.get(label, cell.paper.get("*"))})
    return out


def markdown(rows: list[dict]) -> str:
    lines = []
    for table in dict.fromkeys(r["table"] for r in rows):
        lines += [f"### {table}", "", "| task | evaluation | method | ours (%) | 95% CI | paper (%) |", "|---|---|---|---|---|---|"]
        for r in (r for r in rows if r["table"] == table):
            paper = "–" if r["paper"] is None else f"{r['paper']:.1f}"
            lines.append(f"| {r['row']} | {r['evaluation']} | {r['method']} | {r['rate']:.1f} | {r['ci95'][0]:.0f}–{r['ci95'][1]:.0f} | {paper} |")
        lines.append("")
    return "\n".join(lines)


def figure(rows: list[dict], path: Path) -> Path:
    """Grouped bars per table row and evaluation: ours with the interval, the paper's value as a dot."""
    groups = list(dict.fromkeys((r["table"], r["row"], r["evaluation"]) for r in rows))
    methods = list(dict.fromkeys(r["method"] for r in rows))
    fig, ax = plt.subplots(figsize=(max(8, 1.6 * len(groups)), 4.5))
    width = 0.8 / len(methods)
    labelled = set()
    for r in rows:
        g, m = groups.index((r["table"], r["row"], r["evaluation"])), methods.index(r["method"])
        x = g + (m - (len(methods) - 1) / 2) * width
        err = [[r["rate"] - r["ci95"][0]], [r["ci95"][1] - r["rate"]]]
        ax.bar(x, r["rate"], width, color=f"C{m}", yerr=err, capsize=2, label=None if r["method"] in labelled else r["method"])
        labelled.add(r["method"])
        if r["paper"] is not None:
            ax.plot(x, r["paper"], "k_", markersize=12)
    ax.set_xticks(range(len(groups)))
    ax.set_xticklabels([f"{t}\n{r}\n{e}" for t, r, e in groups], fontsize=7)
    ax.set_ylabel("success / accuracy (%)  — black dash: paper")
    ax.set_ylim(0, 105)
    ax.legend(fontsize=8, ncol=len(methods))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def write(out: Path, records: list[dict], timings: dict, settings: dict) -> dict:
    rows = summarise(records)
    out.mkdir(parents=True, exist_ok=True)
    result = {"rows": rows, "records": records, "timings_s": timings, "settings": settings}
    (out / "results.json").write_text(json.dumps(result, indent=2) + "\n")
    (out / "results.md").write_text(markdown(rows) + "\n")
    figure(rows, out / "results.png")
    return result
