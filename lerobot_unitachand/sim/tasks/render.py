"""A small headless renderer: flat-shaded convex shapes seen by a fixed pinhole camera, drawn with OpenCV.

Enough for a policy to see what the one-shot task needs (which bottle, where the hand is, the spots and the
basket) and for ``lerobot-eval`` videos of every task. Shapes are drawn far to near (painter's algorithm)
after the table-top items; every shape is convex (a projected convex hull), so no depth buffer is needed.
"""

from dataclasses import dataclass

import cv2
import numpy as np

from lerobot_unitachand.sim.tasks.settings import CAMERA, SCENE, Camera


@dataclass(frozen=True)
class Shape:
    """A convex solid or flat polygon: its world points (the silhouette is their projected hull)."""

    points: np.ndarray  # (N, 3) world
    color: tuple[float, float, float]
    on_table: bool = False  # drawn first, in the given order (table, areas, markers)


def rectangle_points(centre, half_size) -> np.ndarray:
    """Corners (4, 3) of an axis-aligned rectangle on the table top."""
    (cx, cy), (hx, hy) = centre, half_size
    return np.array([[cx - hx, cy - hy, 0.0], [cx + hx, cy - hy, 0.0], [cx + hx, cy + hy, 0.0],
                     [cx - hx, cy + hy, 0.0]])


def disc_points(centre, radius: float, n: int = 24) -> np.ndarray:
    """A disc on the table top as an ``n``-gon."""
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return np.c_[centre[0] + radius * np.cos(a), centre[1] + radius * np.sin(a), np.zeros(n)]


def segment_points(a: np.ndarray, b: np.ndarray, width: float) -> np.ndarray:
    """A thick segment (an arm link) as the 8 corners of a square prism around it."""
    axis = (b - a) / max(np.linalg.norm(b - a), 1e-9)
    side = np.cross(axis, [0.0, 0.0, 1.0])
    side = side / np.linalg.norm(side) if np.linalg.norm(side) > 1e-6 else np.array([0.0, 1.0, 0.0])
    up = np.cross(side, axis)
    offsets = [width / 2 * (s * side + u * up) for s in (-1, 1) for u in (-1, 1)]
    return np.array([p + o for p in (a, b) for o in offsets])


class Renderer:
    """``render(shapes) -> (size, size, 3) uint8`` from the fixed camera."""

    def __init__(self, size: int, camera: Camera = CAMERA):
        self.size, self.scale = size, camera.supersample
        full = size * camera.supersample
        position, target = np.asarray(camera.position), np.asarray(camera.target)
        forward = (target - position) / np.linalg.norm(target - position)
        right = np.cross(forward, [0.0, 0.0, 1.0])
        right /= np.linalg.norm(right)
        self.rot = np.stack([right, np.cross(forward, right), forward])  # world -> camera (x right, y down, z ahead)
        self.position = position
        self.focal = full / 2 / np.tan(np.radians(camera.fov_deg) / 2)
        self.centre = full / 2
        self.background = np.array(SCENE.floor_color) * 255

    def project(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(N,3) world -> pixel coordinates (N,2) of the supersampled image, depth (N,)."""
        cam = (np.asarray(points) - self.position) @ self.rot.T
        depth = np.maximum(cam[:, 2], 1e-3)
        return self.focal * cam[:, :2] / depth[:, None] + self.centre, depth

    def render(self, shapes: list[Shape]) -> np.ndarray:
        full = self.size * self.scale
        image = np.empty((full, full, 3), dtype=np.uint8)
        image[:] = self.background.astype(np.uint8)
        projected = [(s, *self.project(s.points)) for s in shapes]
        flat = [p for p in projected if p[0].on_table]
        solid = sorted((p for p in projected if not p[0].on_table), key=lambda p: -p[2].mean())
        for shape, uv, _ in flat + solid:
            hull_uv = cv2.convexHull(np.round(uv * 16).astype(np.int32))
            cv2.fillConvexPoly(image, hull_uv, tuple(int(255 * c) for c in shape.color), lineType=cv2.LINE_AA, shift=4)
        return cv2.resize(image, (self.size, self.size), interpolation=cv2.INTER_AREA)
