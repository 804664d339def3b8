"""UV projection of both domains: operators, masks, compact vector, reference per-frame path."""

import numpy as np
import pytest

from lerobot_unitachand.hand import atlas
from lerobot_unitachand.tactile.canonical import get_projector
from lerobot_unitachand.tactile.projection import UVSettings, build_operator
from lerobot_unitachand.tactile.reference import ReferenceProjector


@pytest.fixture(scope="module")
def projector():
    return get_projector()


def _chart_box(name, res):
    u0, v0, u1, v1 = atlas.CHARTS[name]
    return int(u0 * res), int((1 - v1) * res), int(np.ceil(u1 * res)), int(np.ceil((1 - v0) * res))


def _inside(image, box, margin=2):
    c0, r0, c1, r1 = box
    inner = np.zeros_like(image, dtype=bool)
    inner[max(r0 - margin, 0):r1 + margin, max(c0 - margin, 0):c1 + margin] = True
    return image[~inner].max() == 0 and image[inner].max() > 0


def test_one_glove_sensor_lights_only_its_chart(projector):
    layout = projector.glove_layout
    index = next(i for i, s in enumerate(layout.sensors) if s.name == "index_proximal_1_0")
    raw = np.zeros(137)
    raw[index] = 4095
    uv = projector.map("glove", raw, 128)
    assert uv.shape == (128, 128) and uv.dtype == np.float32
    assert uv.max() == pytest.approx(1.0, abs=0.05) and uv.min() == 0.0
    assert _inside(uv, _chart_box("index_proximal_palmar", 128))


def test_one_inspire_patch_lands_on_the_matching_canonical_segment(projector):
    layout = projector.inspire_layout
    raw = np.zeros(1062)
    raw[layout.patch("index_pad").slice] = 4095
    uv = projector.map("inspire", raw, 128)
    assert _inside(uv, _chart_box("index_proximal_palmar", 128))
    raw = np.zeros(1062)
    raw[layout.patch("palm").slice] = 4095
    assert _inside(projector.map("inspire", raw, 128), _chart_box("palm", 128))


def test_projection_is_linear_masked_and_in_unit_range(projector):
    rng = np.random.default_rng(0)
    for domain, n, (lo, hi) in (("glove", 137, (120, 3720)), ("inspire", 1062, (0, 4095))):
        a, b = rng.uniform(lo, hi, n), rng.uniform(lo, hi, n)  # inside the calibration: no clipping
        ua, ub, uab = (projector.map(domain, x, 64) for x in (a, b, (a + b) / 2))
        np.testing.assert_allclose(uab, (ua + ub) / 2, atol=1e-5)
        mask = projector.space.mask(domain, 64)
        assert (ua[~mask] == 0).all() and ua.min() >= 0 and ua.max() <= 1 + 1e-6
        full = projector.map(domain, np.full(n, 4095.0), 64)
        assert full[mask].min() > 0.2  # smoothing pulls borders down but every masked texel reads


def test_batched_maps_equal_single_frames(projector):
    x = np.random.default_rng(1).uniform(0, 4095, (3, 1062))
    batch = projector.map("inspire", x, 64)
    assert batch.shape == (3, 64, 64)
    np.testing.assert_array_equal(batch[1], projector.map("inspire", x[1], 64))


def test_compact_dimension_follows_from_masks_and_grid(projector):
    settings = projector.config.uv
    res, grid = settings.compact_resolution, settings.compact_grid
    union = projector.space.mask("glove", res) | projector.space.mask("inspire", res)
    rows, cols = np.nonzero(union)
    cells = np.unique((rows * grid // res) * grid + cols * grid // res)
    assert projector.compact_dim == len(cells)
    assert 300 <= projector.compact_dim <= 600  # the paper's D is 391
    for domain, n in (("glove", 137), ("inspire", 1062)):
        v = projector.compact(domain, np.full((2, n), 4095.0))
        assert v.shape == (2, projector.compact_dim)
        mask = projector.compact_mask(domain)
        assert (v[:, ~mask] == 0).all() and (v[:, mask] > 0).all()
    # the compact value is the mean of the map over the cell's union-mask texels
    raw = np.random.default_rng(2).uniform(0, 4095, 137)
    full_map = projector.map("glove", raw, res)
    cell = cells[len(cells) // 2]
    r, c = divmod(cell, grid)
    block = (rows * grid // res == r) & (cols * grid // res == c)
    expected = full_map[rows[block], cols[block]].mean()
    assert projector.compact("glove", raw)[len(cells) // 2] == pytest.approx(expected, rel=1e-4)


def test_operator_cache_round_trips(projector, tmp_path, monkeypatch):
    monkeypatch.setenv("UNITACHAND_CACHE_DIR", str(tmp_path))
    quads = projector.space.quads["glove"]
    built = build_operator(quads, 32, UVSettings())
    assert len(list(tmp_path.glob("uvop-*.npz"))) == 1
    loaded = build_operator(quads, 32, UVSettings())
    assert (built.matrix != loaded.matrix).nnz == 0 and (built.mask == loaded.mask).all()


def test_reference_path_agrees_with_cached_operators(projector):
    """Cached operator vs the paper's per-frame path (retarget, project, rasterise) on sample frames.

    Glove sensors sit on vertices, so both paths place them identically and differ only by rasterisation
    (texels on quad borders): measured mean |Δ| ≈ 0.002. Inspire: at the reference pose they coincide up
    to rasterisation; in other poses the canonical hand's skinning moves the taxel footprints a little."""
    reference = ReferenceProjector(projector)
    rng = np.random.default_rng(3)
    glove = rng.uniform(0, 4095, 137)
    diff = np.abs(reference.glove_map(glove, 256) - projector.map("glove", glove, 256))
    assert diff.mean() < 0.005 and np.quantile(diff, 0.99) < 0.2
    taxels = rng.uniform(0, 4095, 1062)
    q_ref = np.asarray(projector.shape_fit.q_ref)
    diff = np.abs(reference.inspire_map(taxels, q_ref, 256) - projector.map("inspire", taxels, 256))
    assert diff.mean() < 0.005
    q = np.array([0.6, 0.6, 0.6, 0.6, 0.3, 0.6])  # half-closed grasp
    smooth = np.clip(rng.normal(0.5, 0.1, 1062), 0, 1) * 4095
    cached, per_frame = projector.map("inspire", smooth, 128), reference.inspire_map(smooth, q, 128)
    overlap = (cached > 0) & (per_frame > 0)
    assert overlap.sum() / max((cached > 0).sum(), 1) > 0.6
    assert np.corrcoef(cached.ravel(), per_frame.ravel())[0, 1] > 0.7


def test_metadata_fingerprint_tracks_content(projector):
    meta = projector.metadata()
    assert meta["compact_dim"] == projector.compact_dim and meta["hand_id"] == "openhand-v1"
    assert meta["n_glove"] == 137 and meta["n_inspire"] == 1062
    assert len(meta["fingerprint"]) == 16
