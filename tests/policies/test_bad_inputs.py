"""Datasets, encoders and images a config cannot use fail before training starts, naming what is wrong."""

import re

import numpy as np
import pytest
import torch
from lerobot.configs import FeatureType, PolicyFeature, PreTrainedConfig
from lerobot.datasets import LeRobotDataset
from lerobot.policies.factory import get_policy_class, make_policy, make_pre_post_processors

import lerobot_policy_unitachand  # noqa: F401
from lerobot_cli import checkpoint, train
from lerobot_unitachand.datasets.convert import default_name_map
from lerobot_unitachand.datasets.reader import read_columns
from lerobot_unitachand.tactile.canonical import get_projector


def plain_dataset(root, state_names: list[str], values) -> LeRobotDataset:
    """A stock LeRobot dataset (no UniTacHand metadata), as lerobot-record writes one."""
    features = {"observation.state": {"dtype": "float32", "shape": (len(state_names),), "names": state_names},
                "action": {"dtype": "float32", "shape": (2,), "names": ["a0", "a1"]}}
    ds = LeRobotDataset.create("local/plain", 10, features, root=root, use_videos=False)
    for episode in range(2):
        for t in range(6):
            ds.add_frame({"observation.state": values(episode * 6 + t), "action": np.full(2, 0.1 * t, np.float32), "task": "t"})
        ds.save_episode()
    ds.finalize()
    return ds


def test_lerobot_train_refuses_a_dataset_without_tactile_keys(tmp_path):
    ds = plain_dataset(tmp_path / "plain", ["arm.j0.pos", "arm.j1.pos"], lambda i: np.full(2, i, np.float32))
    result = train(ds.root, tmp_path / "out", "--policy.type=unitachand_gumbel_mlp", expect_ok=False)
    assert result.returncode != 0
    assert "needs tactile readings: one of ['observation.glove.raw', 'observation.inspire.raw'], found none" in result.stderr
    assert "--policy.tactile_source=state" in result.stderr
    assert not checkpoint(tmp_path / "out").exists()


def test_encoder_of_other_layouts_is_refused(task_data, foreign_encoder):
    cfg = PreTrainedConfig.get_choice_class("unitachand_encoder_mlp")(tactile_representation="unitachand",
                                                                      encoder_path=str(foreign_encoder), device="cpu")
    meta = LeRobotDataset("local/robot", root=task_data["robot"]).meta
    with pytest.raises(ValueError, match=r"encoder at .* was trained on projection 'deadbeef', the dataset has '[0-9a-f]+' "
                                         r"\(projection\['compact_dim'\]: encoder has 391, expected \d+\)"):
        make_policy(cfg, ds_meta=meta)


def test_unitachand_without_an_encoder_folder(task_data, tmp_path):
    meta = LeRobotDataset("local/robot", root=task_data["robot"]).meta
    act = PreTrainedConfig.get_choice_class("unitachand_act")
    with pytest.raises(ValueError, match="encoder_path: tactile_representation='unitachand' needs an encoder folder"):
        make_policy(act(tactile_representation="unitachand", device="cpu"), ds_meta=meta)
    with pytest.raises(FileNotFoundError, match="is not an encoder folder"):
        make_policy(act(tactile_representation="unitachand", encoder_path=str(tmp_path), device="cpu"), ds_meta=meta)


def test_missing_pose_and_wrong_domain_are_named(task_data, encoder_dir):
    meta = LeRobotDataset("local/mixed", root=task_data["mixed"]).meta
    raw = PreTrainedConfig.get_choice_class("unitachand_act")(tactile_representation="raw", device="cpu")
    with pytest.raises(ValueError, match=r"raw_domain='inspire' takes data of that domain only, the dataset has \['glove', 'inspire'\]"):
        make_policy(raw, ds_meta=meta)
    del meta.features["observation.inspire.joints"]
    enc = PreTrainedConfig.get_choice_class("unitachand_act")(tactile_representation="unitachand", encoder_path=str(encoder_dir), device="cpu")
    with pytest.raises(ValueError, match=r"needs the keys \['observation.inspire.joints'\] for its \['glove', 'inspire'\] frames"):
        make_policy(enc, ds_meta=meta)


@pytest.mark.parametrize("shape", [(3, 16, 16), (1, 64, 64)])
def test_images_the_backbone_cannot_take(shape):
    cfg = PreTrainedConfig.get_choice_class("unitachand_act")(
        tactile_representation="none", device="cpu",
        input_features={"observation.images.cam": PolicyFeature(FeatureType.VISUAL, shape),
                        "observation.state": PolicyFeature(FeatureType.STATE, (6,))},
        output_features={"action": PolicyFeature(FeatureType.ACTION, (6,))})
    message = f"observation.images.cam: the ResNet-18 backbone takes RGB images of shape (3, H, W) with H, W >= 32, got {shape}"
    with pytest.raises(ValueError, match=re.escape(message)):
        get_policy_class("unitachand_act")(cfg)  # what lerobot-train builds before its first step


def test_stock_recorded_tactile_is_read_from_named_state_entries(tmp_path):
    projector = get_projector()
    names = default_name_map("robot", projector)
    state_names = ["arm.j0.pos", *names["observation.inspire.raw"], *names["observation.inspire.joints"], "arm.j1.pos"]
    rng = np.random.default_rng(0)
    ds = plain_dataset(tmp_path / "recorded", state_names,
                       lambda i: np.concatenate([[0.1 * i], rng.uniform(0, 4095, 1062), rng.uniform(0, 1, 6), [-0.1 * i]]).astype(np.float32))
    cfg = PreTrainedConfig.get_choice_class("unitachand_encoder_mlp")(tactile_representation="uv", tactile_source="state",
                                                                      use_state=True, device="cpu")
    policy = make_policy(cfg, ds_meta=ds.meta)
    assert cfg.state_indices == [0, 1069] and policy.config.state_dim == 2
    pre, _ = make_pre_post_processors(cfg, dataset_stats=ds.meta.stats)
    state = torch.as_tensor(read_columns(ds.root, ["observation.state"])["observation.state"][:3])
    out = pre({"observation.state": state})
    assert torch.allclose(out["observation.tactile"], torch.as_tensor(projector.compact("inspire", state[:, 1:1063]), dtype=torch.float32))
    policy.reset()
    assert policy.select_action(out).shape == (3, 2)

    with pytest.raises(ValueError, match="needs tactile readings.*found none"):
        make_policy(PreTrainedConfig.get_choice_class("unitachand_encoder_mlp")(device="cpu"), ds_meta=ds.meta)
