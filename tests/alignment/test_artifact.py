import json

import pytest
import torch

import lerobot_unitachand.alignment.artifact as artifact
from lerobot_unitachand.alignment import AlignConfig, ModelConfig, UniTacHandAligner, load_encoder, push_encoder_to_hub, save_encoder

META = {"glove_layout": {"name": "glove_137", "sha256": "ab12"}, "uv": {"resolution": 64, "dim": 100}, "beta": [0.1, -0.25]}


def _model(structure, **kw):
    torch.manual_seed(0)
    cfg = AlignConfig(model=ModelConfig(**kw))
    return UniTacHandAligner(cfg.model, structure), cfg


@pytest.mark.parametrize("kw", [{}, {"tactile_stream": "uv_cnn", "uv_image_size": 16, "variational": True, "decoders": "robot"}])
def test_round_trip_is_bit_exact(structure, tmp_path, kw):
    model, cfg = _model(structure, **kw)
    save_encoder(model, cfg, tmp_path, META)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["config.json", "model.safetensors"]
    stored = json.loads((tmp_path / "config.json").read_text())
    assert stored["layouts_meta"] == META and stored["structure"] == structure.to_dict()
    enc = load_encoder(tmp_path, expected_layouts_meta=META)
    assert enc.config == cfg and enc.layouts_meta == META and not enc.model.training
    a, b = model.state_dict(), enc.model.state_dict()
    assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)
    model.eval()
    tactile = torch.rand(3, 16, 16) if cfg.model.tactile_stream == "uv_cnn" else torch.rand(3, 137)
    pose = torch.randn(3, 60)
    assert torch.equal(model.forward_human(tactile, pose).z, enc.model.forward_human(tactile, pose).z)


def test_mismatched_metadata_names_the_field(structure, tmp_path):
    model, cfg = _model(structure)
    save_encoder(model, cfg, tmp_path, META)
    other = json.loads(json.dumps(META))
    other["uv"]["resolution"] = 128
    with pytest.raises(ValueError, match=r"layouts_meta\['uv'\]\['resolution'\]: encoder has 64, expected 128"):
        load_encoder(tmp_path, expected_layouts_meta=other)
    with pytest.raises(ValueError, match=r"layouts_meta\['extra'\]: missing from the encoder"):
        load_encoder(tmp_path, expected_layouts_meta={**META, "extra": 1})
    load_encoder(tmp_path, expected_layouts_meta={**META, "beta": (0.1, -0.25)})  # tuples compare as JSON lists


def test_bad_folders_and_metadata(structure, tmp_path):
    model, cfg = _model(structure)
    with pytest.raises(TypeError, match="layouts_meta must be JSON-serialisable"):
        save_encoder(model, cfg, tmp_path, {"operator": torch.zeros(2)})
    with pytest.raises(ValueError, match="cfg.model differs"):
        save_encoder(model, AlignConfig(model=ModelConfig(latent_dim=16)), tmp_path, META)
    with pytest.raises(FileNotFoundError, match="not an encoder folder"):
        load_encoder(tmp_path / "missing")


def test_push_uploads_the_folder_through_hfapi(structure, tmp_path, monkeypatch):
    calls = []

    class FakeApi:
        def __init__(self, token=None):
            calls.append(("init", token))

        def create_repo(self, repo_id, **kw):
            calls.append(("create_repo", repo_id, kw["repo_type"], kw["exist_ok"]))

        def upload_folder(self, folder_path, repo_id, **kw):
            calls.append(("upload_folder", folder_path, repo_id, kw["repo_type"]))
            return "commit-info"

    monkeypatch.setattr(artifact, "HfApi", FakeApi)
    model, cfg = _model(structure)
    save_encoder(model, cfg, tmp_path / "enc", META)
    assert push_encoder_to_hub(tmp_path / "enc", "lab/unitachand-encoder", token="t") == "commit-info"
    assert calls == [("init", "t"), ("create_repo", "lab/unitachand-encoder", "model", True),
                     ("upload_folder", str(tmp_path / "enc"), "lab/unitachand-encoder", "model")]
    calls.clear()
    with pytest.raises(FileNotFoundError):
        push_encoder_to_hub(tmp_path, "lab/x")
    assert calls == [], "nothing may be uploaded from a folder that is not an encoder"
