"""PNG figures of the alignment: loss curves, similarity heatmaps (App. B.3), t-SNE of the latents (Fig. 3),
the reconstruction/linearity grid (App. C, Figs. 10–11), ablation curves and the paired-data budget curve.

Every function takes plain arrays/records and a path, so the CLI, the ablations and the tests share them.
"""

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DPI = 110


def read_log(path: str | Path) -> list[dict]:
    """The trainer's ``log.jsonl`` records."""
    return [json.loads(line) for line in Path(path).read_text().splitlines() if line.strip()]


def _save(fig, path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=DPI, bbox_inches="tight")
    plt.close(fig)
    return path


def _epoch_means(records: list[dict], key: str) -> tuple[np.ndarray, np.ndarray]:
    """Per-epoch mean of a training term (steps are too noisy to read)."""
    by_epoch: dict[int, list[float]] = {}
    for r in records:
        if r["split"] == "train" and key in r:
            by_epoch.setdefault(r["epoch"], []).append(r[key])
    epochs = np.array(sorted(by_epoch))
    return epochs + 1, np.array([np.mean(by_epoch[e]) for e in epochs])


def _val(records: list[dict], key: str) -> tuple[np.ndarray, np.ndarray]:
    rows = [r for r in records if r["split"] == "val" and key in r]
    return np.array([r["epoch"] + 1 for r in rows]), np.array([r[key] for r in rows])


def loss_curves(records: list[dict], path: str | Path) -> Path:
    """Training (per-epoch mean, augmented batches) vs validation losses, and validation retrieval."""
    terms = [t for t in ("total", "contrastive", "recon", "adversarial") if any(t in r for r in records)]
    fig, axes = plt.subplots(1, len(terms) + 1, figsize=(4 * (len(terms) + 1), 3.4))
    for ax, term in zip(axes, terms):
        ax.plot(*_epoch_means(records, term), label="train")
        ax.plot(*_val(records, term), label="validation")
        ax.set(title=term, xlabel="epoch")
        ax.legend()
    ax = axes[-1]
    for key in ("h2r_top1", "r2h_top1", "h2r_top5", "r2h_top5"):
        ax.plot(*_val(records, key), label=key)
    ax.set(title="validation retrieval (±window)", xlabel="epoch", ylim=(0, 1))
    ax.legend()
    return _save(fig, path)


def similarity_heatmaps(panels: dict[str, np.ndarray], path: str | Path, title: str = "") -> Path:
    """Cosine-similarity matrices of one paired trajectory, x = human frames, y = robot frames."""
    fig, axes = plt.subplots(1, len(panels), figsize=(3.8 * len(panels), 3.6), squeeze=False)
    for ax, (name, sim) in zip(axes[0], panels.items()):
        im = ax.imshow(np.asarray(sim), origin="lower", cmap="viridis", vmin=-1, vmax=1)
        ax.set(title=name, xlabel="human frame")
    axes[0, 0].set_ylabel("robot frame")
    fig.colorbar(im, ax=axes[0].tolist(), shrink=0.8, label="cosine similarity")
    fig.suptitle(title)
    return _save(fig, path)


def tsne_plot(z_h: np.ndarray, z_r: np.ndarray, object_id: np.ndarray, path: str | Path, seed: int = 0,
              max_frames: int = 1500) -> Path:
    """t-SNE of human and robot latents together: colour = object, marker = domain. A shared space shows
    objects as clusters that mix both markers."""
    from sklearn.manifold import TSNE

    rng = np.random.default_rng(seed)
    keep = np.sort(rng.permutation(len(z_h))[:max_frames])
    points = np.concatenate([z_h[keep], z_r[keep]])
    points = points / np.linalg.norm(points, axis=1, keepdims=True).clip(1e-12)  # the contrastive loss is cosine
    xy = TSNE(n_components=2, perplexity=min(30.0, (len(points) - 1) / 3), init="pca", random_state=seed).fit_transform(points)
    objects = np.unique(object_id[keep])
    colours = plt.get_cmap("tab20")(np.arange(len(objects)) % 20)
    fig, ax = plt.subplots(figsize=(6, 5.4))
    n = len(keep)
    for k, obj in enumerate(objects):
        sel = object_id[keep] == obj
        ax.scatter(xy[:n][sel, 0], xy[:n][sel, 1], s=9, marker="o", color=colours[k], alpha=0.7)
        ax.scatter(xy[n:][sel, 0], xy[n:][sel, 1], s=12, marker="^", color=colours[k], alpha=0.7)
    ax.scatter([], [], marker="o", color="grey", label="human (E_H)")
    ax.scatter([], [], marker="^", color="grey", label="robot (E_R)")
    ax.legend(loc="best")
    ax.set(title=f"t-SNE of validation latents ({len(objects)} unseen objects by colour)", xticks=[], yticks=[])
    return _save(fig, path)


def latent_grid(rows: list[list[np.ndarray]], path: str | Path, title: str = "") -> Path:
    """The 3×3 grid of App. C: rows (sample 1, sample 2, average), columns (human input, robot truth,
    reconstruction from the human latent); images with NaN where no cell."""
    cols = ["human UV (input)", "robot UV (truth)", "D_R(E_H(·)) (reconstruction)"]
    names = ["sample 1", "sample 2", "average (latent mean in col. 3)"]
    fig, axes = plt.subplots(3, 3, figsize=(9, 9))
    cmap = plt.get_cmap("magma").with_extremes(bad="#dddddd")
    vmax = max(0.05, max(float(np.nanmax(row[k])) for row in rows for k in (0, 1)))  # the inputs' and truths' peak
    for i, row in enumerate(rows):
        for j, image in enumerate(row):
            ax = axes[i, j]
            im = ax.imshow(np.clip(image, 0, 1), cmap=cmap, vmin=0, vmax=vmax)
            ax.set(xticks=[], yticks=[])
            if i == 0:
                ax.set_title(cols[j], fontsize=10)
            if j == 0:
                ax.set_ylabel(names[i], fontsize=10)
    fig.colorbar(im, ax=axes.ravel().tolist(), shrink=0.6, label="normalised pressure (grey: no cell in this domain)")
    fig.suptitle(title)
    return _save(fig, path)


def validation_curves(runs: dict[str, list[dict]], path: str | Path, keys: tuple[str, ...] = ("total", "contrastive", "h2r_top1")) -> Path:
    """One panel per validation metric, one line per run (ablations)."""
    fig, axes = plt.subplots(1, len(keys), figsize=(4.6 * len(keys), 3.8))
    for ax, key in zip(axes, keys):
        for name, records in runs.items():
            ax.plot(*_val(records, key), label=name)
        ax.set(title=f"validation {key}", xlabel="epoch")
    axes[0].legend(fontsize=8)
    return _save(fig, path)


def budget_curve(rows: list[dict], path: str | Path) -> Path:
    """Retrieval and cross-domain reconstruction vs minutes of paired training data, UV-Direct dashed."""
    minutes = [r["minutes_used"] for r in rows]
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.8))
    for key in ("h2r_top1", "r2h_top1", "h2r_top5", "r2h_top5"):
        a.plot(minutes, [r[key] for r in rows], marker="o", label=key)
    a.axhline(rows[0]["uv_direct_h2r_top1"], color="grey", ls="--", label="UV-Direct h2r_top1")
    a.set(title="validation retrieval", xlabel="minutes of paired data (40 Hz)", ylim=(0, 1))
    a.legend(fontsize=8)
    b.plot(minutes, [r["cross_recon"] for r in rows], marker="o", label="D_R(E_H(·))")
    b.axhline(rows[0]["uv_direct_cross_recon"], color="grey", ls="--", label="UV-Direct (human map)")
    b.set(title="cross-domain reconstruction MSE", xlabel="minutes of paired data (40 Hz)")
    b.legend(fontsize=8)
    return _save(fig, path)


def evaluation_figures(model, enc, to_image, out: str | Path, records: list[dict] | None = None, seed: int = 0,
                       tsne_frames: int = 1500) -> list[Path]:
    """The figures of ``unitachand align eval``: heatmap, t-SNE, two latent grids, loss curves (if a log)."""
    import torch

    from lerobot_unitachand.alignment.diagnostics import peak_pairs, trajectory_similarity

    out = Path(out)
    trajectory, sim, direct = trajectory_similarity(enc)
    paths = [similarity_heatmaps({"UniTacHand (z_H vs z_R)": sim.numpy(), "UV-Direct (compact UV)": direct.numpy()},
                                 out / "similarity_heatmap.png", f"validation trajectory {trajectory}")]
    paths.append(tsne_plot(enc.z_h.numpy(), enc.z_r.numpy(), enc.object_id.numpy(), out / "tsne.png", seed, tsne_frames))
    if "robot_from_human" in enc.recon and model.cfg.recon_target == "uv":
        masked = {d: np.where(enc.masks[d].numpy(), 0.0, np.nan) for d in ("human", "robot")}
        for label, (i, j) in zip("ab", peak_pairs(enc, 2)):
            with torch.no_grad():
                from_mean = model.decode("robot", (enc.z_h[i] + enc.z_h[j]) / 2).numpy()
            h, r, rec = enc.uv_h.numpy(), enc.uv_r.numpy(), enc.recon["robot_from_human"].numpy()
            rows = [[h[k] + masked["human"], r[k] + masked["robot"], rec[k] + masked["robot"]] for k in (i, j)]
            rows.append([(h[i] + h[j]) / 2 + masked["human"], (r[i] + r[j]) / 2 + masked["robot"], from_mean + masked["robot"]])
            paths.append(latent_grid([[to_image(v) for v in row] for row in rows], out / f"latent_grid_{label}.png",
                                     f"sample {label.upper()}: validation frames {int(enc.idx[i])} and {int(enc.idx[j])}"))
    if records:
        paths.append(loss_curves(records, out / "loss_curves.png"))
    return paths
