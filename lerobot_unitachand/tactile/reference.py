"""The paper's per-frame projection path, kept as a reference for the cached operators.

Per frame: (robot only) retarget the canonical hand's pose θ to the robot's keypoints, pose both hands,
carry every taxel to the posed canonical hand, then rasterise all sensor quads, smooth (5×5 Gaussian,
σ = 0.5) and mask. The rasteriser here is an independent implementation (OpenCV polygon fill on a
supersampled tile, area-averaged down) of what :mod:`uv_raster` builds into sparse matrices, so agreement
between the two paths checks both the geometry and the operators. It is orders of magnitude slower.
"""

import cv2
import numpy as np

from lerobot_unitachand.tactile.canonical import TactileProjector
from lerobot_unitachand.tactile.pose_retarget import PoseRetargeter

SUPERSAMPLE = 4
_SHIFT = 8  # OpenCV fixed-point bits for sub-pixel polygon vertices


def rasterize(quads_uv: np.ndarray, values: np.ndarray, resolution: int, size: int = 5, sigma: float = 0.5) -> np.ndarray:
    """Quads (N,4,2) with values (N,) -> smoothed, masked (R,R) map (coverage-weighted mean per texel)."""
    acc = np.zeros((resolution, resolution))
    cover = np.zeros((resolution, resolution))
    s = SUPERSAMPLE
    for quad, value in zip(quads_uv, values):
        px = np.stack([quad[:, 0] * resolution, (1.0 - quad[:, 1]) * resolution], 1)
        lo = np.clip(np.floor(px.min(0)).astype(int), 0, resolution - 1)
        hi = np.clip(np.ceil(px.max(0)).astype(int), lo + 1, resolution)
        tile = np.zeros(((hi[1] - lo[1]) * s, (hi[0] - lo[0]) * s), dtype=np.uint8)
        pts = np.round((px - lo) * s * (1 << _SHIFT) - (1 << (_SHIFT - 1))).astype(np.int32)
        cv2.fillPoly(tile, [pts], 1, lineType=cv2.LINE_8, shift=_SHIFT)
        frac = tile.reshape(hi[1] - lo[1], s, hi[0] - lo[0], s).mean((1, 3))
        if not frac.any():  # smaller than the sample spacing: credit the texel under the centroid
            c = np.clip(px.mean(0).astype(int), 0, resolution - 1)
            frac = np.zeros_like(frac)
            frac[min(c[1] - lo[1], frac.shape[0] - 1), min(c[0] - lo[0], frac.shape[1] - 1)] = 1e-3
        acc[lo[1]:hi[1], lo[0]:hi[0]] += frac * value
        cover[lo[1]:hi[1], lo[0]:hi[0]] += frac
    mask = cover > 0
    filled = np.where(mask, acc / np.where(mask, cover, 1.0), 0.0)
    smooth = cv2.GaussianBlur(filled, (size, size), sigma, borderType=cv2.BORDER_CONSTANT)
    return (smooth * mask).astype(np.float32)


class ReferenceProjector:
    """Per-frame projection for one stream (the robot side warm-starts its pose retargeting)."""

    def __init__(self, projector: TactileProjector):
        self.projector = projector
        self.retargeter = PoseRetargeter(projector.hand, projector.betas)

    def glove_map(self, raw, resolution: int) -> np.ndarray:
        x = self.projector.normalize("glove", raw)
        return rasterize(self.projector.space.quads["glove"], x, resolution, *self._blur())

    def inspire_map(self, raw, q6, resolution: int) -> np.ndarray:
        x = self.projector.normalize("inspire", raw)
        theta = self.retargeter.retarget(self.projector.robot.keypoints(np.asarray(q6)))
        return rasterize(self.projector.inspire_quads(q6, theta), x, resolution, *self._blur())

    def _blur(self):
        uv = self.projector.config.uv
        return uv.gaussian_size, uv.gaussian_sigma
