import json

import matplotlib.image as mpimg
import pytest
import torch

from lerobot_unitachand.alignment import load_encoder, save_encoder
from lerobot_unitachand.alignment.paired_data import paired_tensors
from lerobot_unitachand.tactile.canonical import get_projector


def assert_png(path, min_side=200):
    image = mpimg.imread(path)
    assert min(image.shape[:2]) >= min_side, (path, image.shape)
    assert image[..., :3].std() > 0.02, f"{path} looks blank"


def test_train_writes_the_run_folder(trained_run):
    assert (trained_run / "encoder" / "config.json").is_file() and (trained_run / "encoder" / "model.safetensors").is_file()
    meta = json.loads((trained_run / "encoder" / "config.json").read_text())["layouts_meta"]["projection"]
    assert meta["fingerprint"] == get_projector().metadata()["fingerprint"]
    assert_png(trained_run / "loss_curves.png")
    val = [json.loads(line) for line in (trained_run / "log.jsonl").read_text().splitlines()]
    assert [r["epoch"] + 1 for r in val if r["split"] == "val"] == [5, 10, 15, 20]


def test_alignment_beats_chance_and_uv_direct(evaluation):
    """Measured on this fixture (seeds 0-2): top-1 0.13-0.20 per direction against chance 0.017 and UV-Direct
    0.05; top-5 0.33-0.46; positive minus negative cosine 0.57-0.64. We demand about half of the worst."""
    _, report = evaluation
    ours, direct, chance = report["unitachand"], report["uv_direct"], report["split"]["chance_top1"]
    assert report["split"]["objects_seen_in_training"] == 0
    for key in ("h2r_top1", "r2h_top1"):
        assert ours[key] > 4 * chance, (key, ours[key], chance)
    assert min(ours["h2r_top5"], ours["r2h_top5"]) > 0.2, ours
    assert ours["h2r_top1"] + ours["r2h_top1"] > 1.5 * (direct["h2r_top1"] + direct["r2h_top1"]), (ours, direct)
    assert ours["pos_cos_mean"] - ours["neg_cos_mean"] > 0.3, ours


def test_eval_writes_json_and_figures(evaluation):
    out, report = evaluation
    assert json.loads((out / "diagnostics.json").read_text())["unitachand"] == report["unitachand"]
    for name in ("similarity_heatmap", "tsne", "latent_grid_a", "latent_grid_b", "loss_curves"):
        assert_png(out / f"{name}.png")
    ours = report["unitachand"]
    assert set(ours["reconstruction"]) == {"human", "robot", "robot_from_human", "human_from_robot"}
    assert set(ours["reconstruction"]["robot_from_human"]) == {"thumb", "index", "middle", "ring", "pinky", "palm", "all"}
    assert 0 <= ours["domain_acc"] <= 1
    lin = ours["linearity"]
    assert lin["pairs"] > 0 and lin["latent_mean"] < lin["random_pair"], lin
    assert "| h2r_top1 |" in (out / "diagnostics.md").read_text()


def test_encoder_round_trip_is_bit_exact(trained_run, paired_dataset, tmp_path):
    data = paired_tensors(paired_dataset, get_projector())
    frames = data.take(torch.arange(64), ["glove", "human_pose", "robot", "robot_pose"])

    def outputs(model):
        with torch.no_grad():
            return (model.forward_human(frames["glove"], frames["human_pose"]).z,
                    model.forward_robot(frames["robot"], frames["robot_pose"]).z)

    encoder = load_encoder(trained_run / "encoder")
    save_encoder(encoder.model, encoder.config, tmp_path / "copy", encoder.layouts_meta)
    again = load_encoder(tmp_path / "copy")
    last = load_encoder(trained_run / "checkpoints" / "last" / "pretrained_model")
    reference = outputs(encoder.model)
    for other in (again, last):
        assert all(torch.equal(a, b) for a, b in zip(reference, outputs(other.model)))
    assert (tmp_path / "copy" / "model.safetensors").read_bytes() == (trained_run / "encoder" / "model.safetensors").read_bytes()


@pytest.mark.parametrize("given", ["run", "encoder", "checkpoint"])
def test_eval_accepts_run_encoder_or_checkpoint_folders(trained_run, given):
    from lerobot_unitachand.alignment.workflow import resolve_encoder

    path = {"run": trained_run, "encoder": trained_run / "encoder",
            "checkpoint": trained_run / "checkpoints" / "000110" / "pretrained_model"}[given]
    assert (resolve_encoder(path) / "model.safetensors").is_file()
