"""UV-map figures: both domains side by side, their masks, and pressure on the posed hands."""

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from lerobot_unitachand.viz.hand3d import draw_mesh, face_colors

EXTENT = (0.0, 1.0, 0.0, 1.0)  # imshow extent: u right, v up


def _show_map(ax, image, title, cmap="inferno", vmax=1.0):
    ax.imshow(image, cmap=cmap, vmin=0.0, vmax=vmax, extent=EXTENT, interpolation="nearest")
    ax.axvline(0.5, color="white", lw=0.5, alpha=0.5)
    ax.set_title(title, fontsize=9)
    ax.set_xlabel("u (palmar | dorsal)", fontsize=7)
    ax.tick_params(labelsize=6)


def sample_map(uv_map: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """Nearest-texel values of an (R,R) map at UV points (...,2)."""
    res = uv_map.shape[0]
    col = np.clip((uv[..., 0] * res).astype(int), 0, res - 1)
    row = np.clip(((1.0 - uv[..., 1]) * res).astype(int), 0, res - 1)
    return uv_map[row, col]


def save_maps(path: Path, glove_map: np.ndarray, robot_map: np.ndarray, title: str = "") -> Path:
    fig, axes = plt.subplots(1, 2, figsize=(10, 5.2))
    _show_map(axes[0], glove_map, f"glove → UV ({glove_map.shape[0]}²)")
    _show_map(axes[1], robot_map, f"Inspire → UV ({robot_map.shape[0]}²)")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def save_masks(path: Path, glove_mask: np.ndarray, robot_mask: np.ndarray, compact_image: np.ndarray) -> Path:
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.6))
    _show_map(axes[0], glove_mask.astype(float), f"M_H glove mask ({glove_mask.mean():.1%} of texels)", cmap="Blues")
    _show_map(axes[1], robot_mask.astype(float), f"M_R Inspire mask ({robot_mask.mean():.1%})", cmap="Reds")
    cells = np.nan_to_num(compact_image, nan=0.0)
    _show_map(axes[2], cells, f"compact cells: D = {int((compact_image > 0).sum())}", cmap="Greens", vmax=3.0)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def save_hands(path: Path, hand, human_vertices: np.ndarray, glove_map: np.ndarray, robot_vertices: np.ndarray,
               robot_map: np.ndarray, robot_mesh, taxel_corners: np.ndarray, taxel_values: np.ndarray, title: str = "") -> Path:
    """Row 1: the canonical hand coloured by each domain's UV map (sampled at every face's UV centre);
    row 2: the Inspire hand with its taxels coloured by their normalised reading."""
    face_uv = hand.uv[hand.uv_faces].mean(1)
    fig = plt.figure(figsize=(12, 8))
    panels = ((human_vertices, glove_map, "canonical hand ← glove"), (robot_vertices, robot_map, "canonical hand (β*) ← Inspire"))
    for k, (vertices, uv_map, label) in enumerate(panels):
        for j, view in enumerate(("palmar", "oblique")):
            ax = fig.add_subplot(2, 4, 1 + 2 * k + j, projection="3d")
            draw_mesh(ax, vertices, hand.faces, face_colors(sample_map(uv_map, face_uv)), view)
            ax.set_title(f"{label} ({view})", fontsize=8)
    mesh_v, mesh_f = np.asarray(robot_mesh.vertices), np.asarray(robot_mesh.faces)
    for j, view in enumerate(("palmar", "oblique", "side")):
        ax = fig.add_subplot(2, 4, 5 + j, projection="3d")
        draw_mesh(ax, mesh_v, mesh_f, face_colors(np.zeros(len(mesh_f))), view, extent=0.13,
                  extra_polygons=taxel_corners, extra_colors=face_colors(taxel_values, base=(0.45, 0.45, 0.5)))
        ax.set_title(f"Inspire taxels ({view})", fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def save_atlas(path: Path, hand) -> Path:
    """The hand's UV atlas: every face in UV, coloured by chart, with chart names."""
    from matplotlib.collections import PolyCollection

    fig, ax = plt.subplots(figsize=(9, 9))
    corners = hand.uv[hand.uv_faces]
    colors = plt.get_cmap("tab20")(np.maximum(hand.face_chart, 0) % 20)
    ax.add_collection(PolyCollection(corners, facecolors=colors, edgecolors="k", linewidths=0.1))
    for chart, name in enumerate(hand.chart_names):
        centre = corners[hand.face_chart == chart].reshape(-1, 2).mean(0)
        ax.text(*centre, name.replace("_", "\n"), fontsize=5, ha="center", va="center")
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.set_aspect("equal")
    ax.set_title(f"UV atlas of {hand.hand_id}: palmar half | dorsal half", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
