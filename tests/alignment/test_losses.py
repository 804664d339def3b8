import math

import pytest
import torch

from lerobot_unitachand.alignment import LossConfig, ModelConfig, UniTacHandAligner, alignment_losses, info_nce
from lerobot_unitachand.alignment.losses import domain_adversarial, gaussian_kl, masked_mse


def test_info_nce_matches_hand_computation():
    z_h = torch.tensor([[1.0, 0.0], [0.0, 2.0], [1.0, 1.0]])
    z_r = torch.tensor([[2.0, 0.0], [1.0, 1.0], [0.0, 3.0]])
    tau = 0.1
    unit = lambda v: [x / math.hypot(*v) for x in v]  # noqa: E731
    s = [[sum(a * b for a, b in zip(unit(h), unit(r))) / tau for r in z_r.tolist()] for h in z_h.tolist()]
    h2r = sum(-s[i][i] + math.log(sum(math.exp(v) for v in s[i])) for i in range(3)) / 3
    r2h = sum(-s[i][i] + math.log(sum(math.exp(s[j][i]) for j in range(3))) for i in range(3)) / 3
    assert info_nce(z_h, z_r, tau).item() == pytest.approx(h2r + r2h, rel=1e-6)


def test_info_nce_is_cosine_and_symmetric():
    z_h, z_r = torch.randn(6, 4), torch.randn(6, 4)
    assert info_nce(z_h, z_r, 0.1) == pytest.approx(info_nce(3 * z_h, 0.5 * z_r, 0.1).item())
    assert info_nce(z_h, z_r, 0.1) == pytest.approx(info_nce(z_r, z_h, 0.1).item())


def test_masked_mse_ignores_cells_outside_the_mask():
    target = torch.zeros(2, 4)
    pred = torch.tensor([[1.0, 0.0, 100.0, 0.0], [0.0, 1.0, -50.0, 0.0]])
    mask = torch.tensor([True, True, False, True])
    assert masked_mse(pred, target, mask).item() == pytest.approx(2 / 6)


def test_domain_labels_human_0_robot_1():
    confident = {"human": torch.full((3,), -20.0), "robot": torch.full((3,), 20.0)}
    assert domain_adversarial(confident).item() < 1e-6
    swapped = {"human": confident["robot"], "robot": confident["human"]}
    assert domain_adversarial(swapped).item() == pytest.approx(40.0, rel=1e-4)


def test_kl_of_standard_normal_is_zero():
    assert gaussian_kl(torch.zeros(4, 8), torch.zeros(4, 8)).item() == 0.0


@pytest.mark.parametrize(("model_kw", "terms"), [
    ({}, {"contrastive", "recon_human", "recon_robot", "recon", "adversarial", "total"}),
    ({"decoders": "robot"}, {"contrastive", "recon_robot", "recon", "adversarial", "total"}),
    ({"decoders": "none", "variational": True}, {"contrastive", "adversarial", "kl", "total"}),
])
def test_total_is_the_weighted_sum(structure, model_kw, terms):
    model = UniTacHandAligner(ModelConfig(**model_kw), structure)
    batch = {"glove": torch.rand(8, 137), "robot": torch.rand(8, 1062), "human_pose": torch.randn(8, 60),
             "robot_pose": torch.randn(8, 6), "uv_human": torch.rand(8, 100), "uv_robot": torch.rand(8, 100)}
    masks = {"human": torch.ones(100, dtype=torch.bool), "robot": torch.arange(100) < 50}
    cfg = LossConfig(rec_weight=2.0, adv_weight=0.5, kl_weight=0.1)
    with torch.no_grad():
        out = alignment_losses(model, model(batch), batch, masks, cfg)
    assert set(out) == terms
    expected = out["contrastive"] + 2.0 * out.get("recon", 0) + 0.5 * out["adversarial"] + 0.1 * out.get("kl", 0)
    assert out["total"].item() == pytest.approx(expected.item())
