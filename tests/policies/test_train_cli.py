"""Stock lerobot-train on UniTacHand datasets, then the checkpoint reloaded the way lerobot-eval loads it."""

import json

import pytest
import torch
from safetensors.torch import load_file

from lerobot_cli import checkpoint, run, train
from policy_data import load_checkpoint, observation


def test_act_cotrains_on_human_data_plus_one_robot_episode(task_data, encoder_dir, tmp_path):
    out = tmp_path / "act"
    train(task_data["mixed"], out, "--policy.type=unitachand_act", "--policy.tactile_representation=unitachand",
          f"--policy.encoder_path={encoder_dir}")
    ckpt = checkpoint(out)
    config = json.loads((ckpt / "config.json").read_text())
    assert {k: v["shape"] for k, v in config["input_features"].items()} == {
        "observation.images.front": [3, 64, 64], "observation.state": [6], "observation.tactile": [32]}
    steps = json.loads((ckpt / "policy_preprocessor.json").read_text())["steps"]
    encoder_step = next(s for s in steps if s.get("registry_name") == "unitachand_tactile_encoder")
    saved = {k.removeprefix("aligner."): v for k, v in load_file(ckpt / encoder_step["state_file"]).items()}
    trained = load_file(encoder_dir / "model.safetensors")
    assert saved.keys() == trained.keys() and all(torch.equal(saved[k], trained[k]) for k in saved)  # frozen, bit-exact

    policy, pre, post = load_checkpoint(ckpt)
    human, robot = observation(task_data["mixed"], 0), observation(task_data["mixed"], -1)
    assert int(human["observation.domain"]) == 0 and int(robot["observation.domain"]) == 1
    robot_only = {k: v for k, v in robot.items() if not k.startswith(("observation.glove", "observation.domain"))}
    for obs in (human, robot, robot_only):
        policy.reset()
        action = post(policy.select_action(pre(obs)))
        assert action.shape == (1, 6) and torch.isfinite(action).all()


def test_task_policy_trains_on_human_data_and_acts_on_robot_frames(task_data, tmp_path):
    """SoftHardPickPlace-style zero-shot transfer: PatchMatch on glove data in training, on taxels at deployment."""
    out = tmp_path / "gumbel"
    train(task_data["human"], out, "--policy.type=unitachand_gumbel_mlp", "--policy.tactile_representation=patchmatch",
          "--policy.hidden_dim=32")
    policy, pre, post = load_checkpoint(checkpoint(out))
    assert policy.config.input_features["observation.tactile"].shape == (137,)
    action = post(policy.select_action(pre(observation(task_data["robot"], 0))))
    assert action.shape == (1, 6) and torch.isfinite(action).all()


@pytest.mark.slow
def test_act_resumes_and_fine_tunes_from_its_checkpoint(task_data, tmp_path):
    out = tmp_path / "act_uv"
    train(task_data["mixed"], out, "--policy.type=unitachand_act", "--policy.tactile_representation=uv")
    run("lerobot-train", f"--config_path={checkpoint(out) / 'train_config.json'}", "--resume=true", "--steps=4")
    assert json.loads((checkpoint(out).parent / "training_state" / "training_step.json").read_text())["step"] == 4
    run("lerobot-train", f"--policy.path={checkpoint(out)}", "--policy.push_to_hub=false", "--policy.device=cpu",
        f"--dataset.repo_id=local/robot", f"--dataset.root={task_data['robot']}", f"--output_dir={tmp_path / 'ft'}",
        "--steps=2", "--batch_size=2", "--num_workers=0", "--wandb.enable=false")
    assert (checkpoint(tmp_path / "ft") / "model.safetensors").is_file()
