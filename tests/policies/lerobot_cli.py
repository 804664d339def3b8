"""Run the stock lerobot-* CLIs as subprocesses, offline, on CPU, with the flags every test needs."""

import os
import subprocess
import sys
from pathlib import Path

BIN = Path(sys.executable).parent
TRAIN_FLAGS = ["--steps=3", "--batch_size=2", "--num_workers=0", "--policy.device=cpu", "--wandb.enable=false",
               "--policy.push_to_hub=false", "--save_freq=3", "--log_freq=1"]


def run(tool: str, *args, expect_ok: bool = True, timeout: int = 300) -> subprocess.CompletedProcess:
    env = {**os.environ, "HF_HUB_OFFLINE": "1", "OMP_NUM_THREADS": "1"}
    result = subprocess.run([str(BIN / tool), *map(str, args)], capture_output=True, text=True, timeout=timeout, env=env)
    if expect_ok:
        assert result.returncode == 0, f"{tool} failed ({result.returncode}):\n{result.stderr[-4000:]}"
    return result


def train(dataset: Path, output_dir: Path, *policy_args, expect_ok: bool = True) -> subprocess.CompletedProcess:
    """``lerobot-train`` for 3 steps of batch 2 on ``dataset``; the checkpoint is ``checkpoint(output_dir)``."""
    return run("lerobot-train", f"--dataset.repo_id=local/{dataset.name}", f"--dataset.root={dataset}",
               f"--output_dir={output_dir}", *TRAIN_FLAGS, *policy_args, expect_ok=expect_ok)


def checkpoint(output_dir: Path) -> Path:
    return output_dir / "checkpoints" / "last" / "pretrained_model"
