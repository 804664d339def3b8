import pytest
import torch

from lerobot_unitachand.alignment import ModelConfig, UniTacHandAligner
from lerobot_unitachand.alignment.layers import grad_reverse
from lerobot_unitachand.alignment.streams import PatchCNNStream, RegionMLPStream, UVMapCNNStream, grid_index

B = 5


def test_region_stream_follows_appendix(structure):
    stream = RegionMLPStream(structure.glove_regions, [8, 4], [16, 8, 8], [128], 64)
    widths = {name: [m.out_features for m in branch if isinstance(m, torch.nn.Linear)] for name, branch in stream.branches.items()}
    assert widths["palm"] == [16, 8, 8] and widths["thumb"] == [8, 4] and widths["bend"] == [8, 4]
    assert stream.mix[0].in_features == 6 * 4 + 8
    assert stream(torch.rand(B, 137)).shape == (B, 64)


def test_patch_stream_groups_patches_by_shape(structure):
    cfg = ModelConfig()
    stream = PatchCNNStream(structure.robot_patches, cfg.robot_conv_specs, 4, [128], 64)
    assert {k: g.shape[0] for k, g in stream.groups.items()} == {"3x3": 6, "12x8": 6, "10x8": 4, "8x14": 1}
    # 6 small patches × 1 channel + 11 two-channel maps, each pooled to 4×4
    assert stream.mix[0].in_features == (6 * 1 + 11 * 2) * 16
    assert stream(torch.rand(B, 1062)).shape == (B, 64)


def test_patch_branches_are_independent(structure):
    """A grouped conv must not mix patches: changing one patch changes only its own features."""
    cfg = ModelConfig()
    group = PatchCNNStream(structure.robot_patches, cfg.robot_conv_specs, 4, [128], 64).groups["12x8"]
    for conv in group.convs[::2]:  # positive weights: no ReLU can hide a change
        torch.nn.init.constant_(conv.weight, 1.0)
    x = torch.rand(2, 1062)
    y = x.clone()
    first = structure.robot_patches[1]  # pinky nail, the first 12x8 patch
    y[:, first["offset"]] += 1.0
    changed = (group(x) - group(y)).abs().view(2, 6, -1).sum((0, 2)) > 0
    assert changed.tolist() == [True, False, False, False, False, False]


def test_patch_grids_follow_register_storage(structure):
    palm = structure.robot_patches[-1]
    assert palm["storage"] == "column_major"
    x = torch.zeros(1062)
    for r in range(8):
        for c in range(14):
            x[palm["offset"] + c * 8 + r] = 100 * r + c  # column-major registers
    assert x[grid_index(palm)].view(8, 14).tolist() == [[100 * r + c for c in range(14)] for r in range(8)]
    row_major = structure.robot_patches[1]
    assert torch.equal(grid_index(row_major), torch.arange(row_major["offset"], row_major["offset"] + 96))


def test_unknown_patch_shape_is_refused(structure):
    with pytest.raises(ValueError, match=r"\['8x14'\].*robot_conv_specs"):
        PatchCNNStream(structure.robot_patches, {"3x3": [[1, 2, 1]], "12x8": [[1, 3, 2]], "10x8": [[1, 3, 2]]}, 4, [128], 64)


def test_uv_cnn_stream():
    assert UVMapCNNStream([8, 16, 32], 4, [128], 64)(torch.rand(B, 64, 64)).shape == (B, 64)


def _inputs(size=16):
    return {"glove": torch.rand(B, 137), "robot": torch.rand(B, 1062), "human_pose": torch.randn(B, 60),
            "robot_pose": torch.randn(B, 6), "uvmap_human": torch.rand(B, size, size), "uvmap_robot": torch.rand(B, size, size)}


@pytest.mark.parametrize("stream", ["partitioned", "uv_cnn"])
def test_model_shapes(structure, stream):
    model = UniTacHandAligner(ModelConfig(tactile_stream=stream, uv_image_size=16), structure)
    out = model(_inputs())
    for enc in (out.human, out.robot):
        assert enc.feature.shape == (B, 64) and enc.z.shape == (B, 32) and enc.mu is None
    assert {k: v.shape for k, v in out.recon.items()} == {"human": (B, 100), "robot": (B, 100)}
    assert {k: v.shape for k, v in out.domain_logits.items()} == {"human": (B,), "robot": (B,)}
    assert model.encoder_human.pose[-1].out_features == 32 and [m.out_features for m in model.head if hasattr(m, "out_features")] == [128, 128, 32]
    assert [m.out_features for m in model.classifier if hasattr(m, "out_features")] == [128, 64, 32, 16, 1]
    # cross-domain decoding, as in the latent analysis D_R(E_H(d_H))
    assert model.decode("robot", out.human.z).shape == (B, 100)


@pytest.mark.parametrize(("decoders", "recon_target", "expected"), [
    ("dual", "raw", {"human": 137, "robot": 1062}),
    ("human", "uv", {"human": 100}),
    ("robot", "uv", {"robot": 100}),
    ("none", "uv", {}),
])
def test_decoder_variants(structure, decoders, recon_target, expected):
    model = UniTacHandAligner(ModelConfig(decoders=decoders, recon_target=recon_target), structure)
    out = model(_inputs())
    assert {k: v.shape[1] for k, v in out.recon.items()} == expected


def test_variational_samples_in_training_and_uses_mu_in_eval(structure):
    model = UniTacHandAligner(ModelConfig(variational=True), structure)
    x = _inputs()
    train_out = model.forward_human(x["glove"], x["human_pose"])
    assert train_out.mu.shape == train_out.logvar.shape == (B, 64)
    assert not torch.equal(train_out.feature, train_out.mu)
    model.eval()
    eval_out = model.forward_human(x["glove"], x["human_pose"])
    assert torch.equal(eval_out.feature, eval_out.mu)


def test_grl_flips_and_scales_gradient():
    x = torch.randn(4, 3, requires_grad=True)
    (grad_reverse(x, 0.5) * torch.arange(3.0)).sum().backward()
    assert torch.equal(x.grad, -0.5 * torch.arange(3.0).expand(4, 3))
    assert torch.equal(grad_reverse(x, 0.5), x)


def test_bad_choice_is_refused():
    with pytest.raises(ValueError, match="tactile_stream"):
        ModelConfig(tactile_stream="monolithic")
