import pytest
import torch

from lerobot_unitachand.alignment import AugConfig, PairAugmenter
from lerobot_unitachand.alignment.data import FINGERS

from align_synthetic import make_paired, synthetic_maps

FIELDS = ["glove", "human_pose", "robot", "robot_pose", "uv_human", "uv_robot"]
NO_CORRUPTION = dict(p_noise=0.0, p_dropout=0.0)


def _batch(density=0.3, n=256):
    data = make_paired(noise=0.0, density=density)
    return data, data.take(torch.arange(n), FIELDS)


def _assert_physical(b):
    """The synthetic physics still links the two domains after augmentation."""
    m = synthetic_maps()
    torch.testing.assert_close(b["robot"], b["glove"] @ m["w"])
    torch.testing.assert_close(b["uv_human"], b["glove"] @ m["a_h"])
    torch.testing.assert_close(b["uv_robot"], b["robot"] @ m["a_r"])
    torch.testing.assert_close(b["robot_pose"], b["human_pose"] @ m["b"])


def test_whole_frame_interpolation_keeps_pairs_consistent():
    data, batch = _batch()
    _assert_physical(batch)
    aug = PairAugmenter(AugConfig(p_interp_full=1.0, p_interp_fingers=0.0, **NO_CORRUPTION), data.structure)
    mixed = aug.interpolate(batch, torch.Generator().manual_seed(1))
    assert not torch.equal(mixed["glove"], batch["glove"])
    _assert_physical(mixed)
    # every new frame lies on a segment between two originals: glove = λ g_i + (1-λ) g_j, uv with the same λ
    assert mixed["glove"].min() >= 0 and mixed["glove"].max() <= 1


def test_finger_subset_touches_only_the_chosen_fingers_in_every_modality():
    data, batch = _batch(density=1.0)
    s = data.structure
    aug = PairAugmenter(AugConfig(p_interp_full=0.0, p_interp_fingers=1.0, **NO_CORRUPTION), s)
    mixed = aug.interpolate(batch, torch.Generator().manual_seed(2))
    _assert_physical(mixed)
    key = {"glove": "glove", "human_pose": "human_pose", "robot": "robot", "robot_pose": "robot_pose", "uv_human": "uv", "uv_robot": "uv"}
    touched = {}
    for name in FIELDS:
        changed = mixed[name] != batch[name]
        in_fingers = torch.zeros(changed.shape[1], dtype=torch.bool)
        for f in FINGERS:
            in_fingers[s.finger_groups[f][key[name]]] = True
        assert not changed[:, ~in_fingers].any(), f"{name}: indices outside every finger group changed"
        touched[name] = torch.stack([changed[:, s.finger_groups[f][key[name]]].any(1) for f in FINGERS], 1)
    for name in FIELDS[1:]:
        assert torch.equal(touched[name], touched["glove"]), f"{name} interpolated other fingers than the glove"
    per_sample = touched["glove"].sum(1)
    assert (per_sample >= 1).float().mean() > 0.5 and (per_sample < 5).any()


def test_probability_zero_is_identity_and_mixes_are_per_sample():
    data, batch = _batch()
    none = PairAugmenter(AugConfig(p_interp_full=0.0, p_interp_fingers=0.0, **NO_CORRUPTION), data.structure)
    targets, inputs = none(batch)
    assert all(torch.equal(targets[k], batch[k]) and torch.equal(inputs[k], batch[k]) for k in FIELDS)
    half = PairAugmenter(AugConfig(p_interp_full=0.5, p_interp_fingers=0.0, **NO_CORRUPTION), data.structure)
    unchanged = (half.interpolate(batch, torch.Generator().manual_seed(3))["glove"] == batch["glove"]).all(1).float().mean()
    assert 0.35 < unchanged < 0.7  # ~half untouched (plus the few samples mixed with themselves)


def test_noise_and_dropout_hit_the_encoder_inputs_only():
    data, batch = _batch(density=1.0, n=512)
    aug = PairAugmenter(AugConfig(p_interp_full=0.0, p_interp_fingers=0.0, p_dropout=0.0), data.structure)
    targets, inputs = aug(batch, torch.Generator().manual_seed(4))
    assert all(torch.equal(targets[k], batch[k]) for k in FIELDS)
    assert all(torch.equal(inputs[k], batch[k]) for k in ("human_pose", "robot_pose", "uv_human", "uv_robot"))
    assert (inputs["robot"] - batch["robot"]).std().item() == pytest.approx(0.03, rel=0.05)
    drop = PairAugmenter(AugConfig(p_interp_full=0.0, p_interp_fingers=0.0, p_noise=0.0, dropout_rate=0.01), data.structure)
    _, inputs = drop(batch, torch.Generator().manual_seed(5))
    dead = (inputs["robot"] == 0) & (batch["robot"] != 0)
    assert dead.float().mean().item() == pytest.approx(0.01, rel=0.2)
    assert torch.equal(inputs["robot"][~dead], batch["robot"][~dead])


def test_uv_images_interpolate_with_the_tactile_lambda():
    data = make_paired(noise=0.0, density=1.0, uvmap_size=20)
    names = FIELDS + ["uvmap_human", "uvmap_robot"]
    batch = data.take(torch.arange(128), names)
    aug = PairAugmenter(AugConfig(p_interp_full=0.5, p_interp_fingers=0.5, **NO_CORRUPTION), data.structure, uvmap_size=20)
    mixed = aug.interpolate(batch, torch.Generator().manual_seed(6))
    up = lambda uv: torch.nn.functional.interpolate(uv.view(-1, 1, 10, 10), size=20).squeeze(1)  # noqa: E731
    torch.testing.assert_close(mixed["uvmap_human"], up(mixed["uv_human"]))
    torch.testing.assert_close(mixed["uvmap_robot"], up(mixed["uv_robot"]))


def test_finger_interpolation_needs_finger_groups(structure):
    structure.finger_groups = {}
    with pytest.raises(ValueError, match="finger_groups"):
        PairAugmenter(AugConfig(), structure)
    with pytest.raises(ValueError, match="p_interp_full \\+ p_interp_fingers"):
        AugConfig(p_interp_full=0.7, p_interp_fingers=0.7)
