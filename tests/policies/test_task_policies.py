"""Every policy type trains a step and acts, built from a dataset the way lerobot-train builds it."""

import pytest
import torch
from lerobot.configs import PreTrainedConfig
from lerobot.datasets import LeRobotDataset
from lerobot.datasets.factory import resolve_delta_timestamps
from lerobot.policies.factory import make_policy, make_pre_post_processors

import lerobot_policy_unitachand  # noqa: F401
from policy_data import write_task_dataset


@pytest.fixture(scope="module")
def onehot_data(paired_dataset, tmp_path_factory):
    return write_task_dataset(tmp_path_factory.mktemp("onehot") / "classes", paired_dataset, "human", n=3, action_dim=10, onehot=True)


def build(policy_type: str, root, **fields):
    cfg = PreTrainedConfig.get_choice_class(policy_type)(device="cpu", **fields)
    ds = LeRobotDataset(f"local/{root.name}", root=root)
    ds = LeRobotDataset(f"local/{root.name}", root=root, delta_timestamps=resolve_delta_timestamps(cfg, ds.meta))
    policy = make_policy(cfg, ds_meta=ds.meta)
    pre, post = make_pre_post_processors(cfg, dataset_stats=ds.meta.stats)
    batch = next(iter(torch.utils.data.DataLoader(ds, batch_size=4, shuffle=True, generator=torch.Generator().manual_seed(0))))
    return policy, pre, post, batch


def train_step(policy, batch) -> dict:
    policy.train()
    loss, info = policy.forward(batch)
    loss.backward()
    grads = [p.grad for p in policy.parameters() if p.requires_grad]
    assert torch.isfinite(loss) and grads and all(g is not None and torch.isfinite(g).all() for g in grads)
    return info


@pytest.mark.parametrize("policy_type, fields, chunk", [
    ("unitachand_multihead_mlp", {"tactile_representation": "uv"}, 64),
    ("unitachand_encoder_mlp", {"tactile_representation": "patchmatch"}, 1),
    ("unitachand_gumbel_mlp", {"tactile_representation": "raw", "raw_domain": "glove", "hidden_dim": 32}, 16),
])
def test_regression_policies_train_and_act(task_data, policy_type, fields, chunk):
    policy, pre, post, batch = build(policy_type, task_data["human"], **fields)
    assert batch["action"].shape[1] == chunk
    train_step(policy, pre(batch))
    policy.reset()
    assert post(policy.select_action(pre(batch))).shape == (4, 6)
    assert policy.predict_action_chunk(pre(batch)).shape == (4, chunk, 6)


def test_classifier_learns_the_one_hot_class_and_returns_probabilities(onehot_data):
    policy, pre, post, batch = build("unitachand_classifier", onehot_data, tactile_representation="patchmatch")
    info = train_step(policy, pre(batch))
    assert set(info) == {"ce_loss", "accuracy"}
    probs = post(policy.select_action(pre(batch)))
    assert probs.shape == (4, 10) and torch.allclose(probs.sum(-1), torch.ones(4))


def test_act_with_trainable_encoder_and_temporal_ensembling(task_data, encoder_dir):
    policy, pre, post, batch = build("unitachand_act", task_data["mixed"], tactile_representation="unitachand",
                                     encoder_path=str(encoder_dir), encoder_trainable=True, n_action_steps=1,
                                     temporal_ensemble_coeff=0.01)
    batch = pre(batch)
    assert batch["observation.tactile"].shape == (4, policy.tactile_latent.packed_dim)
    train_step(policy, batch)
    assert any(p.grad is not None and p.grad.abs().sum() > 0 for p in policy.tactile_latent.parameters())
    policy.reset()
    for _ in range(3):
        assert post(policy.select_action(batch)).shape == (4, 6)
