import json

from align_cli import cli
from test_train_eval import assert_png

TINY = ["--epochs", "1", "--batch_size", "64", "--lr", "1e-3", "--num_threads", "1"]
RUNS = "full,no_aug,no_decoder,robot_decoder,budget_0.1min"


def test_ablate_on_a_tiny_budget_writes_tables_and_figures(paired_dataset, tmp_path):
    out = tmp_path / "ablate"
    args = ["align", "ablate", "--dataset", paired_dataset, "--out", out, "--only", RUNS, "--budget_minutes", "0.1,10", *TINY]
    code, stdout = cli(*args)
    assert code == 0
    report = json.loads((out / "ablations.json").read_text())
    assert [r["run"] for r in report["variants"]] == ["full", "no_aug", "robot_decoder", "no_decoder"]
    assert report["variants"][3]["cross_recon"] is None  # no decoder, no reconstruction
    assert [c["claim"][:15] for c in report["claims"]] == ["Fig. heatmaps: "]
    (budget,) = report["budget"]  # budget_10min was not asked for
    assert budget["frames_requested"] == 240 and 240 <= budget["frames_used"] < 240 + 60 and not budget["capped"]
    table = (out / "ablations.md").read_text()
    assert "| w/o Aug | no_aug |" in table and "# Paired-data budget" in table
    for name in ("ablation_curves", "ablation_heatmaps", "budget_curve"):
        assert_png(out / f"{name}.png")

    stamp = (out / "runs" / "full" / "encoder" / "model.safetensors").stat().st_mtime_ns
    assert cli(*args)[0] == 0  # finished runs are reused, not retrained
    assert (out / "runs" / "full" / "encoder" / "model.safetensors").stat().st_mtime_ns == stamp


def test_ablate_refuses_unknown_runs(paired_dataset, tmp_path, capsys):
    code, _ = cli("align", "ablate", "--dataset", paired_dataset, "--out", tmp_path, "--only", "fulll")
    assert code == 2 and "--only: unknown runs ['fulll']" in capsys.readouterr().err
