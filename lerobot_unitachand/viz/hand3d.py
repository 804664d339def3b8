"""Shaded 3D views of triangle meshes with per-face colours (matplotlib, no display needed)."""

import matplotlib.pyplot as plt
import numpy as np
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

LIGHT = np.array([0.3, -0.4, 1.0]) / np.linalg.norm([0.3, -0.4, 1.0])
VIEWS = {"palmar": (90, -90), "side": (0, 0), "oblique": (35, -60)}


def face_colors(values: np.ndarray, cmap: str = "inferno", vmax: float = 1.0, base=(0.78, 0.72, 0.66), threshold: float = 0.04) -> np.ndarray:
    """Skin colour below ``threshold`` (sensor noise, baselines), a colour map above (values per face, 0..vmax)."""
    colors = np.tile(np.array(base + (1.0,)), (len(values), 1))
    hot = values > threshold
    colors[hot] = plt.get_cmap(cmap)(0.25 + 0.75 * np.clip(values[hot] / vmax, 0, 1))
    return colors


def draw_mesh(ax, vertices: np.ndarray, faces: np.ndarray, colors: np.ndarray, view: str = "oblique", extent: float = 0.12,
              extra_polygons: np.ndarray | None = None, extra_colors: np.ndarray | None = None) -> None:
    """Draw triangles (and optional extra quads, e.g. taxels) as ONE collection so depth sorting covers both."""
    polygons = list(vertices[faces])
    colors = colors.copy()
    if extra_polygons is not None:
        polygons += list(extra_polygons)
        colors = np.concatenate([colors, extra_colors])
    normal = np.array([np.cross(p[1] - p[0], p[2] - p[0]) for p in polygons])
    normal /= np.linalg.norm(normal, axis=1, keepdims=True) + 1e-12
    colors[:, :3] *= (0.35 + 0.65 * np.abs(normal @ LIGHT))[:, None]
    ax.add_collection3d(Poly3DCollection(polygons, facecolors=colors, edgecolors="none"))
    centre = vertices.mean(0)
    for setter, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre):
        setter(c - extent, c + extent)
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(*VIEWS[view])
    ax.set_axis_off()
