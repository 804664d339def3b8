"""Cross-domain retrieval in the shared embedding: how often a human frame finds its robot partner.

A retrieved frame counts as correct when it lies in the query's trajectory within ±``window`` frames of the
paired frame: neighbouring frames at 40 Hz are near-identical, so exact-index retrieval would understate the
alignment. Similarities are computed in query chunks so validation sets of any size fit in memory.
"""

import torch
import torch.nn.functional as F


def frame_positions(trajectory: torch.Tensor) -> torch.Tensor:
    """Position of each frame within its trajectory, in the given order."""
    order = torch.argsort(trajectory, stable=True)
    counts = torch.unique_consecutive(trajectory[order], return_counts=True)[1]
    starts = torch.repeat_interleave(torch.cumsum(counts, 0) - counts, counts)
    pos = torch.empty_like(trajectory)
    pos[order] = torch.arange(len(trajectory), device=trajectory.device) - starts
    return pos


@torch.no_grad()
def retrieval_metrics(
    z_h: torch.Tensor,
    z_r: torch.Tensor,
    trajectory: torch.Tensor,
    position: torch.Tensor | None = None,
    window: int = 2,
    chunk: int = 1024,
) -> dict[str, float]:
    """H→R and R→H top-1/top-5 accuracy and cosine-similarity statistics of positives (the paired frames)
    and negatives (every pair outside the ±``window`` match zone). Row i of ``z_h`` and ``z_r`` is a pair;
    ``position`` is the frame index within the trajectory (default: order of appearance); frames may come
    in any order."""
    if not (len(z_h) == len(z_r) == len(trajectory)):
        raise ValueError(f"retrieval_metrics: z_h {tuple(z_h.shape)}, z_r {tuple(z_r.shape)} and trajectory "
                         f"{tuple(trajectory.shape)} must have the same length")
    position = frame_positions(trajectory) if position is None else position
    # one time code per frame: trajectories sit more than `window` apart, so a match is |Δcode| <= window
    # (float32 is exact: dense trajectory ranks keep codes far below 2**24)
    rank = torch.unique(trajectory, return_inverse=True)[1]
    code = (rank * (int(position.max()) + 2 * window + 2) + position).float()
    if len(code.unique()) != len(code):
        raise ValueError("retrieval_metrics: (trajectory, position) must be unique per frame")
    z_h, z_r = F.normalize(z_h.float(), dim=1), F.normalize(z_r.float(), dim=1)
    k = min(5, len(z_h))
    hits = {"h2r_top1": 0, "h2r_top5": 0, "r2h_top1": 0, "r2h_top5": 0}
    for start in range(0, len(z_h), chunk):
        rows = slice(start, start + chunk)
        for name, queries, keys in (("h2r", z_h, z_r), ("r2h", z_r, z_h)):
            ok = (code[(queries[rows] @ keys.T).topk(k, dim=1).indices] - code[rows, None]).abs() <= window
            hits[f"{name}_top1"] += int(ok[:, 0].sum())
            hits[f"{name}_top5"] += int(ok.any(1).sum())
    # negatives = all N² pairs minus the match zone; the all-pairs sums need no N×N matrix:
    # Σ s_ij = (Σ z_h)·(Σ z_r) and Σ s_ij² = <Z_hᵀZ_h, Z_rᵀZ_r> (Frobenius)
    h, r = z_h.double(), z_r.double()
    i, j = _match_pairs(code, window)
    zone = (h[i] * r[j]).sum(1)
    n = len(z_h)
    neg_n = max(n * n - len(zone), 1)
    neg_mean = float(h.sum(0) @ r.sum(0) - zone.sum()) / neg_n
    neg_var = float(((h.T @ h) * (r.T @ r)).sum() - zone.square().sum()) / neg_n - neg_mean**2
    pos = (z_h * z_r).sum(1)
    metrics = {name: count / n for name, count in hits.items()}
    metrics.update(
        pos_cos_mean=float(pos.mean()),
        pos_cos_std=float(pos.std()) if n > 1 else 0.0,
        neg_cos_mean=neg_mean,
        neg_cos_std=max(neg_var, 0.0) ** 0.5,
    )
    return metrics


def _match_pairs(code: torch.Tensor, window: int) -> tuple[torch.Tensor, torch.Tensor]:
    """All ordered pairs (i, j) with |code_i - code_j| <= window: neighbours within ``window`` places in
    code order (codes are distinct integers)."""
    order = torch.argsort(code)
    sorted_code = code[order]
    firsts, seconds = [order], [order]
    for d in range(1, window + 1):
        near = (sorted_code[d:] - sorted_code[:-d]) <= window
        a, b = order[:-d][near], order[d:][near]
        firsts += [a, b]
        seconds += [b, a]
    return torch.cat(firsts), torch.cat(seconds)
