"""Bad input through the CLI: exit code 2 and one ``error:`` line on stderr, never a traceback."""

import json
import shutil

import pytest

import lerobot_unitachand.alignment.train as train_module
from align_cli import cli


def _broken_copy(src, dst, edit):
    shutil.copytree(src, dst)
    edit(dst)
    return dst


def _drop_robot_domain(root):
    info = json.loads((root / "meta" / "info.json").read_text())
    del info["features"]["observation.inspire.raw"]
    (root / "meta" / "info.json").write_text(json.dumps(info))


def _edit_meta(change):
    def edit(root):
        path = root / "meta" / "unitachand.json"
        meta = json.loads(path.read_text())
        change(meta)
        path.write_text(json.dumps(meta))
    return edit


DATASETS = {
    "missing domain": (_drop_robot_domain, "lacks the keys ['observation.inspire.raw']"),
    "other projection": (_edit_meta(lambda m: m["projection"].update(compact_dim=999, fingerprint="0" * 16)),
                         "dataset projection differs from the projector's in ['compact_dim'"),
    "empty validation split": (_edit_meta(lambda m: m["split"].update(val=[], train=m["split"]["train"] + m["split"]["val"])),
                               "the val split is empty"),
}


def _assert_clean_failure(code, capsys, expected):
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if "error:" in line]
    assert code == 2 and len(lines) == 1 and expected in lines[0], err[-2000:]
    assert "Traceback" not in err


@pytest.mark.parametrize("case", list(DATASETS))
def test_bad_datasets_fail_clearly(case, paired_dataset, tmp_path, capsys):
    edit, expected = DATASETS[case]
    broken = _broken_copy(paired_dataset, tmp_path / "data", edit)
    code, _ = cli("align", "train", "--dataset", broken, "--output_dir", tmp_path / "run", "--epochs", "1")
    _assert_clean_failure(code, capsys, expected)


@pytest.mark.parametrize("args, expected", [
    (["--epochs", "abc"], "Couldn't parse 'abc' into an int"),
    (["--aug.p_noise", "2"], "AugConfig.p_noise must be a probability in [0, 1], got 2.0"),
    (["--model.tactile_stream", "uv_cnn"], "PairedTensors.uvmap_human is missing"),
])
def test_bad_recipes_fail_clearly(args, expected, paired_dataset, tmp_path, capsys):
    code, _ = cli("align", "train", "--dataset", paired_dataset, "--output_dir", tmp_path / "run", *args)
    _assert_clean_failure(code, capsys, expected)


def test_missing_dataset_and_existing_run_fail_clearly(trained_run, paired_dataset, tmp_path, capsys):
    code, _ = cli("align", "train", "--dataset", tmp_path / "nowhere", "--output_dir", tmp_path / "run")
    _assert_clean_failure(code, capsys, "is not a LeRobot dataset")
    code, _ = cli("align", "train", "--dataset", paired_dataset, "--output_dir", trained_run)
    _assert_clean_failure(code, capsys, "already holds a run; pass resume=True")
    code, _ = cli("align", "eval", tmp_path, "--dataset", paired_dataset, "--out", tmp_path / "eval")
    _assert_clean_failure(code, capsys, "is neither an encoder folder nor a training run")


def test_nan_batch_fails_clearly(paired_dataset, tmp_path, monkeypatch, capsys):
    original = train_module.alignment_losses

    def poisoned(*args, **kwargs):
        terms = original(*args, **kwargs)
        terms["total"] = terms["total"] * float("nan")
        return terms

    monkeypatch.setattr(train_module, "alignment_losses", poisoned)
    code, _ = cli("align", "train", "--dataset", paired_dataset, "--output_dir", tmp_path / "run", "--epochs", "1",
                  "--batch_size", "64")
    _assert_clean_failure(code, capsys, "non-finite loss (total) at epoch 0, step 0")


def test_encoder_of_other_layouts_or_dimensions_fails_clearly(trained_run, paired_dataset, tmp_path, capsys):
    def tampered(name, change):
        folder = tmp_path / name
        shutil.copytree(trained_run / "encoder", folder)
        config = json.loads((folder / "config.json").read_text())
        change(config)
        (folder / "config.json").write_text(json.dumps(config))
        return folder

    other_layouts = tampered("layouts", lambda c: c["layouts_meta"]["projection"].update(fingerprint="0" * 16))
    code, _ = cli("align", "eval", other_layouts, "--dataset", paired_dataset, "--out", tmp_path / "e1")
    _assert_clean_failure(code, capsys, "does not fit dataset")
    other_dims = tampered("dims", lambda c: c["config"]["model"].update(decoder_hidden=[128, 128]))
    code, _ = cli("align", "eval", other_dims, "--dataset", paired_dataset, "--out", tmp_path / "e2")
    _assert_clean_failure(code, capsys, "does not match its config.json")
