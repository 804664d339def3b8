"""``unitachand experiment``: a tiny but complete table-2 run through the CLI, its files, its cache, bad input.

Every stage is the real one (simulated paired data, alignment, demonstrations, stock lerobot-train and
lerobot-eval); only the sizes are tiny, so the numbers say nothing about the methods, only that each cell
was trained and evaluated and reported correctly.
"""

import json
import subprocess
import sys

import pytest

from lerobot_unitachand.experiments.tables import TABLES

TINY = ["--trials", "2", "--set", "paired_trajectories=24", "--set", "align_epochs=2", "--set", "demos.compliant=5",
        "--set", "demos.classification=10", "--set", "steps=3"]


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "lerobot_unitachand.cli.main", *map(str, args)], capture_output=True,
                          text=True, timeout=1200)


@pytest.fixture(scope="module")
def table2_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("exp") / "table2"
    result = _cli("experiment", "table2", "--out", out, *TINY, "--json")
    assert result.returncode == 0, result.stderr[-3000:]
    return out, result


def test_every_cell_is_trained_evaluated_and_reported(table2_run):
    out, result = table2_run
    printed = json.loads(result.stdout[result.stdout.index("{"):])
    saved = json.loads((out / "results.json").read_text())
    assert printed["rows"] == saved["rows"]
    expected = {(c.row, c.method, e.label) for c in TABLES["table2"] for e in c.evaluations}
    assert {(r["row"], r["method"], r["evaluation"]) for r in saved["rows"]} == expected and len(expected) == 9
    for row in saved["rows"]:
        assert row["trials"] == 2 and row["seeds"] == 1
        assert row["rate"] in (0.0, 50.0, 100.0)  # 2 trials
        low, high = row["ci95"]
        assert 0 <= low <= row["rate"] <= high <= 100 and high - low > 10  # Wilson: never a point at 2 trials
    uni = next(r for r in saved["rows"] if r["method"] == "UniTacHand" and r["evaluation"] == "robot test set")
    assert uni["paper"] == 38.6
    for record in saved["records"]:  # each trial is one lerobot-eval episode
        assert all(len(s) == 2 for s in record["results"].values())
    assert {"paired data", "alignment", "alignment diagnostics", "demonstrations", "policy training",
            "policy evaluation", "total"} <= set(saved["timings_s"])
    assert saved["settings"]["steps"]["compliant"] == 3 and saved["settings"]["paired_trajectories"] == 24


def test_run_folder_holds_every_artefact(table2_run):
    out, _ = table2_run
    md = (out / "results.md").read_text()
    assert "| ObjectClassification | robot test set | UniTacHand |" in md and "38.6" in md
    assert (out / "results.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (out / "align" / "encoder" / "model.safetensors").is_file()
    diagnostics = json.loads((out / "align" / "eval" / "diagnostics.json").read_text())
    assert diagnostics["encoder"].endswith("encoder")
    for cell in TABLES["table2"]:
        model = out / "policies" / "table2" / f"{cell.config}_seed0" / "checkpoints" / "last" / "pretrained_model"
        assert (model / "model.safetensors").is_file() and (model / "config.json").is_file()
    assert (out / "data" / "compliant_human_5" / "meta" / "info.json").is_file()


def test_rerun_reuses_the_cache_and_other_sizes_are_refused(table2_run):
    out, _ = table2_run
    before = json.loads((out / "results.json").read_text())
    again = _cli("experiment", "table2", "--out", out, *TINY)
    assert again.returncode == 0, again.stderr[-3000:]
    after = json.loads((out / "results.json").read_text())
    assert after["records"] == before["records"]
    assert "policy training" not in after["timings_s"] and "alignment" not in after["timings_s"]  # nothing re-ran
    changed = _cli("experiment", "table2", "--out", out, *TINY, "--set", "steps=4")
    assert changed.returncode != 0 and "other sizes" in changed.stderr and "steps" in changed.stderr


@pytest.mark.parametrize("args, message", [
    (["--set", "nope=3"], "FIELD=VALUE with FIELD among"),
    (["--set", "steps.juggling=3"], "steps has no task 'juggling'"),
    (["--set", "trials=many"], "expected a value of type int"),
    (["--trials", "0"], "--trials must be >= 1"),
])
def test_bad_sizes_fail_clearly(tmp_path, args, message):
    result = _cli("experiment", "table1", "--out", tmp_path / "x", *args)
    assert result.returncode != 0 and message in result.stderr
    assert not (tmp_path / "x").exists()
