import json
import os
import signal

import pytest
import torch

import lerobot_unitachand.alignment.train as train_module
from lerobot_unitachand.alignment import NonFiniteLossError, load_encoder
from lerobot_unitachand.alignment.train import train

from align_synthetic import make_paired, tiny_config


def test_training_beats_chance_retrieval(tmp_path):
    """robot = fixed random linear map of glove + noise; 150 trajectories, 38 of them (304 frames) unseen.
    Chance top-1 with a ±2-frame window is ~5/304 = 1.6%; we demand 10× that."""
    data = make_paired(n_traj=150, length=8)
    result = train(tiny_config(epochs=30, lr=1e-3, checkpoint_every=30, val_every=30), data, tmp_path)
    chance = (2 * 2 + 1) / int(data.is_val.sum())
    m = result.val_metrics
    assert m["h2r_top1"] > 10 * chance and m["r2h_top1"] > 10 * chance, m
    assert m["pos_cos_mean"] - m["neg_cos_mean"] > 0.3, m
    assert not result.model.training


def _weights(model):
    return {k: v.clone() for k, v in model.state_dict().items()}


def _interrupt_at(monkeypatch, at_step):
    original = train_module._Run.train_step

    def step(self, step):
        out = original(self, step)
        if step == at_step:
            os.kill(os.getpid(), signal.SIGINT)  # as a user's Ctrl-C
        return out

    monkeypatch.setattr(train_module._Run, "train_step", step)


def test_ctrl_c_checkpoints_and_resume_continues_exactly(tmp_path, monkeypatch):
    data, cfg = make_paired(), tiny_config(epochs=3, checkpoint_every=2)  # 5 steps per epoch
    reference = _weights(train(cfg, data, tmp_path / "reference").model)

    _interrupt_at(monkeypatch, 6)
    with pytest.raises(KeyboardInterrupt):
        train(cfg, data, tmp_path / "run")
    monkeypatch.undo()
    last = tmp_path / "run" / "checkpoints" / "last"
    assert last.resolve().name == "000007"
    assert json.loads((last / "training_state" / "training_step.json").read_text())["step"] == 7

    result = train(cfg, data, tmp_path / "run", resume=True)
    assert result.step == 15
    resumed = _weights(result.model)
    assert all(torch.equal(resumed[k], reference[k]) for k in reference), "resumed run diverged from the uninterrupted one"
    steps = [json.loads(line)["step"] for line in (tmp_path / "run" / "log.jsonl").read_text().splitlines()
             if json.loads(line)["split"] == "train"]
    assert steps == list(range(1, 16))
    assert sorted(p.name for p in (tmp_path / "run" / "checkpoints").iterdir()) == ["000007", "000010", "000015", "last"]
    # every checkpoint's model folder is a loadable encoder
    assert torch.equal(load_encoder(last / "pretrained_model").model.head[0].weight, result.model.head[0].weight)


def test_resume_refuses_a_changed_recipe(tmp_path):
    data = make_paired()
    train(tiny_config(epochs=1), data, tmp_path)
    with pytest.raises(FileExistsError, match="resume=True"):
        train(tiny_config(epochs=1), data, tmp_path)
    with pytest.raises(ValueError, match=r"config\['lr'\]"):
        train(tiny_config(epochs=2, lr=1e-4), data, tmp_path, resume=True)
    more = train(tiny_config(epochs=2), data, tmp_path, resume=True)  # more epochs is allowed
    assert more.step == 10
    with pytest.raises(FileNotFoundError, match="nothing to resume"):
        train(tiny_config(), data, tmp_path / "fresh", resume=True)


def test_nan_loss_stops_with_epoch_step_and_frames(tmp_path, monkeypatch):
    calls = []
    original = train_module.alignment_losses

    def poisoned(*args, **kwargs):
        terms = original(*args, **kwargs)
        calls.append(args[0].training)  # validation calls run in eval mode
        if calls.count(True) == 7 and calls[-1]:
            terms["total"] = terms["total"] * float("nan")
        return terms

    monkeypatch.setattr(train_module, "alignment_losses", poisoned)
    data = make_paired()
    with pytest.raises(NonFiniteLossError, match=r"non-finite loss \(total\) at epoch 1, step 6; the batch's frame indices .*: \[\d+, ") as err:
        train(tiny_config(epochs=3), data, tmp_path)
    assert len(err.value.frame_indices) == 128 and not data.is_val[err.value.frame_indices].any()


def test_log_has_train_and_val_lines(tmp_path):
    train(tiny_config(epochs=2, val_every=1), make_paired(), tmp_path)
    lines = [json.loads(line) for line in (tmp_path / "log.jsonl").read_text().splitlines()]
    val = [line for line in lines if line["split"] == "val"]
    assert [line["step"] for line in val] == [5, 10]
    assert {"contrastive", "recon", "adversarial", "total", "h2r_top1", "r2h_top5", "domain_acc", "pos_cos_mean"} <= set(val[0])


@pytest.mark.parametrize("model_kw", [{"tactile_stream": "uv_cnn"}, {"variational": True, "recon_target": "raw"}])
def test_variants_train(tmp_path, model_kw):
    cfg = tiny_config(epochs=1)
    for key, value in model_kw.items():
        setattr(cfg.model, key, value)
    result = train(cfg, make_paired(uvmap_size=16), tmp_path)
    assert result.step == 5
    assert ("kl" in result.val_metrics) == cfg.model.variational
