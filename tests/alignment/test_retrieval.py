import pytest
import torch

from lerobot_unitachand.alignment import retrieval_metrics
from lerobot_unitachand.alignment.retrieval import frame_positions


def test_frame_positions_follow_order_within_each_trajectory():
    traj = torch.tensor([3, 1, 3, 3, 1, 7])
    assert frame_positions(traj).tolist() == [0, 0, 1, 2, 1, 0]


def test_identical_orthogonal_embeddings_are_perfect():
    z = torch.eye(12)
    m = retrieval_metrics(z, z, torch.arange(12), window=0)
    assert m["h2r_top1"] == m["r2h_top1"] == m["h2r_top5"] == 1.0
    assert m["pos_cos_mean"] == pytest.approx(1.0) and m["neg_cos_mean"] == pytest.approx(0.0)


@pytest.mark.parametrize(("window", "expected"), [(0, 0.0), (1, 1.0)])
def test_a_neighbouring_frame_counts_within_the_window(window, expected):
    traj = torch.arange(4).repeat_interleave(6)  # 4 trajectories of 6 frames
    z_h = torch.randn(24, 32, generator=torch.Generator().manual_seed(0))
    swap = torch.arange(24) ^ 1  # frames 0↔1, 2↔3, ...: each partner sits one frame away
    m = retrieval_metrics(z_h, z_h[swap], traj, window=window, chunk=5)
    assert m["h2r_top1"] == expected and m["r2h_top1"] == expected


def test_another_trajectory_never_counts():
    z = torch.randn(10, 8, generator=torch.Generator().manual_seed(1))
    traj = torch.arange(10)
    m = retrieval_metrics(z, z[torch.roll(torch.arange(10), 1)], traj, position=torch.zeros(10, dtype=torch.long), window=5)
    assert m["h2r_top1"] == 0.0


def test_length_mismatch_is_refused():
    with pytest.raises(ValueError, match="same length"):
        retrieval_metrics(torch.randn(4, 2), torch.randn(5, 2), torch.arange(4))


def test_statistics_match_a_dense_computation():
    g = torch.Generator().manual_seed(2)
    traj = torch.tensor([9, 4, 4, 17, 9, 4, 9, 9, 17, 4, 4, 9, 17, 17, 9])  # shuffled, sparse ids
    z_h, z_r = torch.randn(15, 6, generator=g), torch.randn(15, 6, generator=g)
    pos = frame_positions(traj)
    m = retrieval_metrics(z_h, z_r, traj, window=1, chunk=4)
    sim = torch.nn.functional.normalize(z_h, dim=1) @ torch.nn.functional.normalize(z_r, dim=1).T
    match = (traj[:, None] == traj[None]) & ((pos[:, None] - pos[None]).abs() <= 1)
    assert m["neg_cos_mean"] == pytest.approx(sim[~match].mean().item(), abs=1e-6)
    assert m["neg_cos_std"] == pytest.approx(sim[~match].std(unbiased=False).item(), abs=1e-5)
    assert m["pos_cos_mean"] == pytest.approx(sim.diag().mean().item(), abs=1e-6)
    for name, s in (("h2r", sim), ("r2h", sim.T)):
        top = s.topk(5, dim=1).indices
        assert m[f"{name}_top1"] == pytest.approx(match.gather(1, top[:, :1]).float().mean().item())
        assert m[f"{name}_top5"] == pytest.approx(match.gather(1, top).any(1).float().mean().item())
