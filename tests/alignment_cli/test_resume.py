import json
import os
import signal

from safetensors.torch import load_file

import lerobot_unitachand.alignment.train as train_module
from align_cli import cli

RECIPE = ["--epochs", "2", "--batch_size", "64", "--num_threads", "1"]  # 11 steps per epoch on the fixture


def _train_steps(run):
    return [r["step"] for r in map(json.loads, (run / "log.jsonl").read_text().splitlines()) if r["split"] == "train"]


def test_ctrl_c_then_resume_continues_from_the_same_step(paired_dataset, tmp_path, monkeypatch, capsys):
    assert cli("align", "train", "--dataset", paired_dataset, "--output_dir", tmp_path / "reference", *RECIPE)[0] == 0

    original = train_module._Run.train_step

    def interrupted_at_6(self, step):
        out = original(self, step)
        if step == 5:
            os.kill(os.getpid(), signal.SIGINT)  # the user's Ctrl-C, during the 6th step
        return out

    monkeypatch.setattr(train_module._Run, "train_step", interrupted_at_6)
    run = tmp_path / "run"
    assert cli("align", "train", "--dataset", paired_dataset, "--output_dir", run, *RECIPE)[0] == 130
    assert "interrupted: checkpoint 000006 saved" in capsys.readouterr().err
    assert _train_steps(run) == list(range(1, 7)) and not (run / "encoder").exists()
    monkeypatch.undo()

    assert cli("align", "train", "--dataset", paired_dataset, "--output_dir", run, "--resume", *RECIPE)[0] == 0
    assert _train_steps(run) == list(range(1, 23))
    resumed, reference = (load_file(str(r / "encoder" / "model.safetensors")) for r in (run, tmp_path / "reference"))
    assert all(resumed[k].equal(reference[k]) for k in reference), "resumed run diverged from the uninterrupted one"


def test_resume_with_more_epochs_extends_the_run(paired_dataset, tmp_path):
    run = tmp_path / "run"
    assert cli("align", "train", "--dataset", paired_dataset, "--output_dir", run, "--epochs", "1", *RECIPE[2:])[0] == 0
    assert cli("align", "train", "--dataset", paired_dataset, "--output_dir", run, "--resume", *RECIPE)[0] == 0
    assert _train_steps(run) == list(range(1, 23))
    assert json.loads((run / "encoder" / "config.json").read_text())["config"]["epochs"] == 2
