"""Tactile projection onto the canonical hand's UV map, and the compact UV vector.

Both domains reduce to *quads in UV*: a glove sensor's rectangle (its four annotated corner vertices), an
Inspire taxel's rectangle (its four corners carried through the fitted canonical hand). Because sensors move
rigidly with their hand segments, those quads do not change from frame to frame, so each domain's whole
per-frame pipeline — fill quads (coverage-weighted mean), Gaussian 5×5 σ=0.5, mask — is one sparse matrix
built once per (layout, hand, resolution) and cached on disk. :mod:`lerobot_unitachand.tactile.reference`
keeps the paper's per-frame path for comparison.

**Compact UV vector** (the decoders' target; the paper's 391-dim "UV feature space"): the UV square is cut
into ``compact_grid × compact_grid`` cells; at ``compact_resolution`` the cells touched by the union of both
domains' masks M_H ∪ M_R are kept, in row-major cell order. A cell's value is the mean of the UV map over
its union-mask texels. So D = number of grid cells the two layouts' sensing areas touch; it changes only
with the layouts, the hand's UV atlas and the two grid settings, which are recorded with every dataset
and encoder. ``compact_mask(domain)`` marks the cells a domain's own mask touches.
"""

import hashlib
import logging
from dataclasses import asdict, dataclass
from functools import cached_property

import numpy as np
import scipy.sparse as sp

from lerobot_unitachand.paths import cache_dir
from lerobot_unitachand.tactile import uv_raster

log = logging.getLogger(__name__)
DOMAINS = ("glove", "inspire")


@dataclass(frozen=True)
class UVSettings:
    resolution: int = 1024  # UV map resolution (the paper's 1024 × 1024)
    compact_resolution: int = 256  # resolution at which the compact cells are defined
    compact_grid: int = 32  # cells per side of the compact grid
    gaussian_size: int = 5
    gaussian_sigma: float = 0.5  # in texels

    def __post_init__(self):
        for name in ("resolution", "compact_resolution", "compact_grid"):
            if not isinstance(getattr(self, name), int) or getattr(self, name) < 1:
                raise ValueError(f"uv.{name}: expected a positive integer, got {getattr(self, name)!r}")
        if self.compact_grid > self.compact_resolution:
            raise ValueError(f"uv.compact_grid ({self.compact_grid}) cannot exceed uv.compact_resolution ({self.compact_resolution})")

    def to_dict(self) -> dict:
        return asdict(self)


@dataclass
class DomainOperator:
    """Normalised raw frame (N,) -> smoothed, masked UV map (R, R): ``map = matrix @ x``."""

    resolution: int
    matrix: sp.csr_matrix  # (R*R, N)
    mask: np.ndarray  # (R, R) bool: texels under any sensor

    def apply(self, x: np.ndarray) -> np.ndarray:
        """(B, N) or (N,) in [0,1] -> (B, R, R) or (R, R) float32.

        One sparse mat-vec per frame, written straight into its output row: a single (T,N)@(N,B) product
        is faster to compute but leaves texel-major output whose transpose costs more than the product.
        """
        x = np.asarray(x, dtype=np.float32)
        batch = np.atleast_2d(x)
        out = np.empty((len(batch), self.resolution * self.resolution), dtype=np.float32)
        for row, frame in zip(out, batch):
            row[:] = self.matrix @ frame
        out = out.reshape(-1, self.resolution, self.resolution)
        return out[0] if x.ndim == 1 else out


def build_operator(quads_uv: np.ndarray, resolution: int, settings: UVSettings) -> DomainOperator:
    """Quads (N,4,2) -> operator; cached on disk by content (quads, resolution, blur)."""
    key = hashlib.sha256(np.ascontiguousarray(quads_uv, dtype=np.float64).tobytes()
                         + repr((resolution, settings.gaussian_size, settings.gaussian_sigma, uv_raster.SUPERSAMPLE)).encode()).hexdigest()[:20]
    path = cache_dir() / f"uvop-{key}.npz"
    if path.exists():
        with np.load(path) as data:
            matrix = sp.csr_matrix((data["data"], data["indices"], data["indptr"]), shape=tuple(data["shape"]))
            return DomainOperator(resolution, matrix, data["mask"].reshape(resolution, resolution))
    log.info("building a %d² projection operator for %d sensors (cached afterwards)", resolution, len(quads_uv))
    mean, mask = uv_raster.mean_operator(uv_raster.quad_coverage(quads_uv, resolution))
    blur = uv_raster.gaussian_operator(resolution, settings.gaussian_size, settings.gaussian_sigma)
    matrix = (sp.diags(mask.astype(np.float64)) @ blur @ mean).tocsr().astype(np.float32)
    matrix.eliminate_zeros()
    tmp = path.with_suffix(".tmp.npz")
    np.savez(tmp, data=matrix.data, indices=matrix.indices, indptr=matrix.indptr, shape=matrix.shape, mask=mask)
    tmp.replace(path)  # atomic: a crash never leaves a half-written cache entry
    return DomainOperator(resolution, matrix, mask.reshape(resolution, resolution))


class CompactCells:
    """The compact UV vector's cells and the (D, N) operators of both domains (see module docstring)."""

    def __init__(self, operators: dict[str, DomainOperator], settings: UVSettings):
        res, grid = settings.compact_resolution, settings.compact_grid
        rows, cols = np.divmod(np.arange(res * res), res)
        cell_of_texel = (rows * grid // res) * grid + (cols * grid // res)
        union = np.logical_or.reduce([op.mask.ravel() for op in operators.values()])
        self.cells = np.unique(cell_of_texel[union])  # (D,) kept cell ids, row-major
        index = np.full(grid * grid, -1)
        index[self.cells] = np.arange(len(self.cells))
        texels = np.flatnonzero(union)
        counts = np.bincount(index[cell_of_texel[texels]], minlength=len(self.cells))
        self.average = sp.csr_matrix((1.0 / counts[index[cell_of_texel[texels]]], (index[cell_of_texel[texels]], texels)),
                                     shape=(len(self.cells), res * res))
        self.grid = grid
        # each cell depends on a handful of sensors: sparse (D, N) operators, ~100x fewer MACs than dense
        self.matrices = {d: (self.average @ op.matrix).tocsr().astype(np.float32) for d, op in operators.items()}
        self.masks = {d: np.asarray(self.average @ op.mask.ravel().astype(np.float64)).ravel() > 0 for d, op in operators.items()}

    @property
    def dim(self) -> int:
        return len(self.cells)

    def apply(self, domain: str, x: np.ndarray) -> np.ndarray:
        """(..., N) -> (..., D) float32."""
        x = np.asarray(x, dtype=np.float32)
        flat = x.reshape(-1, x.shape[-1])
        return np.ascontiguousarray((self.matrices[domain] @ flat.T).T).reshape(*x.shape[:-1], self.dim)

    def to_image(self, vector: np.ndarray) -> np.ndarray:
        """(..., D) -> (..., grid, grid) image of the compact cells (NaN where no cell), for plots."""
        vector = np.asarray(vector, dtype=np.float32)
        image = np.full(vector.shape[:-1] + (self.grid * self.grid,), np.nan, dtype=np.float32)
        image[..., self.cells] = vector
        return image.reshape(*vector.shape[:-1], self.grid, self.grid)


class UVSpace:
    """Projection of both domains for one (hand, layouts, shape fit, settings).

    ``quads`` maps each domain to its sensors' UV quads (N,4,2); use :func:`default_uv_space` for the
    shipped configuration.
    """

    def __init__(self, quads: dict[str, np.ndarray], settings: UVSettings = UVSettings()):
        self.quads = quads
        self.settings = settings
        self._operators: dict[tuple[str, int], DomainOperator] = {}

    def operator(self, domain: str, resolution: int | None = None) -> DomainOperator:
        if domain not in self.quads:
            raise ValueError(f"domain: expected one of {list(self.quads)}, got {domain!r}")
        resolution = resolution or self.settings.resolution
        if (domain, resolution) not in self._operators:
            self._operators[domain, resolution] = build_operator(self.quads[domain], resolution, self.settings)
        return self._operators[domain, resolution]

    def map(self, domain: str, x_normalised: np.ndarray, resolution: int | None = None) -> np.ndarray:
        return self.operator(domain, resolution).apply(x_normalised)

    def mask(self, domain: str, resolution: int | None = None) -> np.ndarray:
        return self.operator(domain, resolution).mask

    @cached_property
    def compact_cells(self) -> CompactCells:
        res = self.settings.compact_resolution
        return CompactCells({d: self.operator(d, res) for d in self.quads}, self.settings)

    def compact(self, domain: str, x_normalised: np.ndarray) -> np.ndarray:
        if domain not in self.quads:
            raise ValueError(f"domain: expected one of {list(self.quads)}, got {domain!r}")
        return self.compact_cells.apply(domain, x_normalised)
