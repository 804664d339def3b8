import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from safetensors.torch import load_file

from align_cli import cli

BIN = Path(sys.executable).parent
RECIPE = ["--epochs", "1", "--batch_size", "64", "--num_threads", "1"]


def _train_cmd(dataset, out):
    return ["-m", "lerobot_unitachand.cli.main", "align", "train", "--dataset", str(dataset), "--output_dir", str(out), *RECIPE]


def _train_losses(run):
    return [r["total"] for r in map(json.loads, (run / "log.jsonl").read_text().splitlines()) if r["split"] == "train"]


def test_single_process_under_accelerate_launch(paired_dataset, tmp_path):
    subprocess.run([str(BIN / "accelerate"), "launch", "--num_processes", "1", "--cpu", *_train_cmd(paired_dataset, tmp_path / "acc")],
                   check=True, capture_output=True, timeout=300)
    assert cli("align", "train", "--dataset", paired_dataset, "--output_dir", tmp_path / "plain", *RECIPE)[0] == 0
    a, b = (load_file(str(tmp_path / r / "encoder" / "model.safetensors")) for r in ("acc", "plain"))
    assert all(a[k].equal(b[k]) for k in a), "accelerate launch with one process must be the plain path"


@pytest.mark.slow
def test_two_cpu_processes_follow_the_single_process_run(paired_dataset, tmp_path):
    """DDP over gloo (torchrun, what ``accelerate launch`` runs per GPU): same global batch and augmentation,
    InfoNCE over the gathered batch, so the losses track the one-process run up to float round-off."""
    env = {**os.environ, "ACCELERATE_USE_CPU": "1"}
    subprocess.run([str(BIN / "torchrun"), "--nproc_per_node", "2", *_train_cmd(paired_dataset, tmp_path / "ddp")],
                   check=True, capture_output=True, timeout=300, env=env)
    assert cli("align", "train", "--dataset", paired_dataset, "--output_dir", tmp_path / "one", *RECIPE)[0] == 0
    ddp, one = _train_losses(tmp_path / "ddp"), _train_losses(tmp_path / "one")
    assert len(ddp) == len(one) == 11
    assert all(abs(a - b) < 1e-3 * abs(b) for a, b in zip(ddp, one)), (ddp, one)


def test_bench_align_reports_throughput_and_latency():
    code, stdout = cli("bench", "align", "--json", "--threads", "1", "--steps", "1", "--calls", "3", "--batch-size", "64")
    assert code == 0
    report = json.loads(stdout)
    assert [r["measure"][:3] for r in report["results"]] == ["tra", "E_H", "E_R"]
    assert all(r["threads"] == 1 and r["median_ms"] > 0 for r in report["results"])
