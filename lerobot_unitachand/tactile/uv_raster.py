"""Rasterising sensor rectangles into a UV map, as sparse linear operators.

A UV map of resolution R is an R×R image; texel (row, col) covers u ∈ [col/R, (col+1)/R) and
v ∈ [1-(row+1)/R, 1-row/R) (row 0 is the top, v = 1), flattened row-major to index ``row*R + col``.

Every sensor (glove rectangle or robot taxel) becomes a quad in UV. Its coverage of each texel is measured
by supersampling (``SUPERSAMPLE``² points per texel, even-odd rule), so a quad smaller than a texel still
counts. A texel's value is the coverage-weighted mean of the quads touching it; the sensing mask is the
set of touched texels. The Gaussian post-processing of the paper (5×5, σ = 0.5 texel) is another sparse
operator, so raw → smoothed, masked map is a single sparse matrix.
"""

import numpy as np
import scipy.sparse as sp

SUPERSAMPLE = 4


def uv_islands(faces: np.ndarray, uv_faces: np.ndarray, n_uv: int) -> tuple[np.ndarray, dict[int, dict[int, int]]]:
    """Connected UV islands; returns (island id per uv index, vertex -> {island: uv index})."""
    rows = np.concatenate([uv_faces[:, 0], uv_faces[:, 1], uv_faces[:, 2]])
    cols = np.concatenate([uv_faces[:, 1], uv_faces[:, 2], uv_faces[:, 0]])
    graph = sp.coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(n_uv, n_uv))
    _, island = sp.csgraph.connected_components(graph, directed=False)
    corners: dict[int, dict[int, int]] = {}
    for v, t in zip(faces.ravel(), uv_faces.ravel()):
        corners.setdefault(int(v), {})[int(island[t])] = int(t)
    return island, corners


def quad_uv(vertex_ids, uv: np.ndarray, vertex_uvs: dict[int, dict[int, int]], label: str) -> np.ndarray:
    """UV corners (4,2) of a quad given by vertex ids, taken from one island that holds all four."""
    shared = set.intersection(*(set(vertex_uvs.get(int(v), {})) for v in vertex_ids))
    if not shared:
        raise ValueError(f"{label}: corners {list(vertex_ids)} do not lie in one UV island (the quad crosses a seam)")
    island = min(shared)
    return np.array([uv[vertex_uvs[int(v)][island]] for v in vertex_ids])


def _inside(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Even-odd point-in-polygon test for (P,2) points and a (K,2) polygon."""
    x, y = points[:, 0], points[:, 1]
    inside = np.zeros(len(points), dtype=bool)
    for (x0, y0), (x1, y1) in zip(polygon, np.roll(polygon, -1, axis=0)):
        crosses = (y0 > y) != (y1 > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            x_at = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
        inside ^= crosses & (x < x_at)
    return inside


def quad_coverage(quads_uv: np.ndarray, resolution: int) -> sp.csr_matrix:
    """(T, N) fraction of each texel covered by each of N quads (quads_uv: (N,4,2) in UV)."""
    rows, cols, vals = [], [], []
    s = SUPERSAMPLE
    offsets = (np.arange(s) + 0.5) / s
    for n, quad in enumerate(quads_uv):
        px = np.stack([quad[:, 0] * resolution, (1.0 - quad[:, 1]) * resolution], 1)  # texel coordinates (x=col, y=row)
        lo = np.clip(np.floor(px.min(0)).astype(int), 0, resolution - 1)
        hi = np.clip(np.ceil(px.max(0)).astype(int), 1, resolution)
        tx, ty = np.meshgrid(np.arange(lo[0], hi[0]), np.arange(lo[1], hi[1]))
        sx = (tx[..., None, None] + offsets[None, None, None, :]).repeat(s, -2)
        sy = (ty[..., None, None] + offsets[None, None, :, None]).repeat(s, -1)
        hit = _inside(np.stack([sx.ravel(), sy.ravel()], 1), px).reshape(*tx.shape, s * s).mean(-1)
        texel = (ty * resolution + tx)[hit > 0]
        if len(texel) == 0:  # smaller than a sample spacing: credit the texel under its centroid
            cx, cy = np.clip(px.mean(0).astype(int), 0, resolution - 1)
            texel, cover = np.array([cy * resolution + cx]), np.array([max(_area(px), 1e-3)])
        else:
            cover = hit[hit > 0]
        rows.append(texel)
        cols.append(np.full(len(texel), n))
        vals.append(cover)
    t = resolution * resolution
    return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(t, len(quads_uv)))


def _area(polygon: np.ndarray) -> float:
    x, y = polygon[:, 0], polygon[:, 1]
    return 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def mean_operator(coverage: sp.csr_matrix) -> tuple[sp.csr_matrix, np.ndarray]:
    """Texel value = coverage-weighted mean of the quads touching it; returns (operator (T,N), mask (T,))."""
    total = np.asarray(coverage.sum(1)).ravel()
    mask = total > 0
    scale = np.where(mask, 1.0 / np.where(mask, total, 1.0), 0.0)
    return sp.diags(scale) @ coverage, mask


def gaussian_operator(resolution: int, size: int = 5, sigma: float = 0.5) -> sp.csr_matrix:
    """(T,T) normalised size×size Gaussian blur with zero padding, as a sparse matrix."""
    if size % 2 != 1 or size < 1:
        raise ValueError(f"gaussian size: expected an odd positive integer, got {size}")
    if sigma <= 0:
        raise ValueError(f"gaussian sigma: expected > 0, got {sigma}")
    half = size // 2
    k = np.exp(-(np.arange(-half, half + 1) ** 2) / (2 * sigma**2))
    k /= k.sum()
    one_d = sp.diags([np.full(resolution - abs(d), k[d + half]) for d in range(-half, half + 1)], list(range(-half, half + 1)))
    return sp.kron(one_d, one_d, format="csr")  # separable: rows ⊗ columns
