"""Input checks for tactile frames: one place, so every entry point rejects bad data the same way."""

import numpy as np


def check_tactile(raw, n: int, value_range: tuple[float, float], field: str) -> np.ndarray:
    """Return ``raw`` as float64 (..., n) or raise a ValueError/TypeError naming what is wrong."""
    if hasattr(raw, "detach"):  # torch tensor
        raw = raw.detach().cpu().numpy()
    array = np.asarray(raw)
    if array.dtype.kind not in "fiu":
        raise TypeError(f"{field}: expected a numeric array, got dtype {array.dtype}")
    if array.ndim == 0 or array.shape[-1] != n:
        raise ValueError(f"{field}: expected shape (..., {n}), got {array.shape}")
    array = array.astype(np.float64, copy=False)
    if not np.isfinite(array).all():
        bad = np.argwhere(~np.isfinite(array))[0]
        raise ValueError(f"{field}: contains NaN or inf (first at index {tuple(int(i) for i in bad)})")
    lo, hi = value_range
    if array.size and (array.min() < lo or array.max() > hi):
        raise ValueError(f"{field}: values must lie in [{lo:g}, {hi:g}], got range [{array.min():g}, {array.max():g}]")
    return array
