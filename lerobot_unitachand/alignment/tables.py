"""Markdown tables of diagnostics (printed by the CLI, saved next to the JSON)."""

import math


def fmt(value) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "–"
    if isinstance(value, float):
        return f"{value:.4g}" if abs(value) < 1000 else f"{value:,.0f}"
    return str(value)


def markdown_table(rows: list[dict]) -> str:
    """Rows with the same keys -> a markdown table, columns in the first row's key order."""
    if not rows:
        return ""
    keys = list(rows[0])
    lines = ["| " + " | ".join(keys) + " |", "|" + "|".join("---" for _ in keys) + "|"]
    lines += ["| " + " | ".join(fmt(r.get(k)) for k in keys) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def comparison_rows(diag: dict) -> list[dict]:
    """UniTacHand vs UV-Direct on the metrics both have (from ``diagnostics.diagnostics``)."""
    ours, direct = diag["unitachand"], diag["uv_direct"]
    rows = [{"metric": k, "UniTacHand": ours[k], "UV-Direct": direct[k]}
            for k in ("h2r_top1", "h2r_top5", "r2h_top1", "r2h_top5", "pos_cos_mean", "neg_cos_mean")]
    rows.append({"metric": "chance_top1", "UniTacHand": diag["split"]["chance_top1"], "UV-Direct": diag["split"]["chance_top1"]})
    rows.append({"metric": "domain_acc", "UniTacHand": ours["domain_acc"], "UV-Direct": None})
    return rows


def reconstruction_rows(diag: dict) -> list[dict]:
    """Per-region MSE of every reconstruction, then the baselines (UV-Direct: the human map as the robot's)."""
    named = {f"UniTacHand {k}": v for k, v in diag["unitachand"]["reconstruction"].items()}
    named |= {f"UV-Direct {k}": v for k, v in diag["uv_direct"].get("reconstruction", {}).items()}
    named |= {f"baseline {k}": v for k, v in diag["baselines"].items()}
    return [{"reconstruction": name, **errors} for name, errors in named.items()]


def report_markdown(diag: dict) -> str:
    """The eval report: retrieval/similarity, reconstruction per region, latent linearity."""
    parts = [markdown_table(comparison_rows(diag)), "\n", markdown_table(reconstruction_rows(diag))]
    if diag["unitachand"]["linearity"]:
        parts += ["\n", markdown_table([{"linearity (MSE vs mean of the two robot maps)": k, "value": v}
                                        for k, v in diag["unitachand"]["linearity"].items()])]
    return "".join(parts)
