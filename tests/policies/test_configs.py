"""Every ready config in policies/configs parses as a lerobot-train config, with the dataset given on the CLI."""

from pathlib import Path

import draccus
import pytest
from lerobot.configs.train import TrainPipelineConfig

import lerobot_policy_unitachand  # noqa: F401

CONFIGS = sorted((Path(__file__).parents[2] / "policies" / "configs").glob("*.json"))
BASELINES = {"oneshot_r_visual_only": "none", "oneshot_r_visual_tactile": "raw", "oneshot_patchmatch": "patchmatch",
             "oneshot_uv_direct": "uv", "oneshot_unitachand": "unitachand"}


def test_every_paper_policy_and_baseline_has_a_config():
    names = {p.stem for p in CONFIGS}
    assert set(BASELINES) <= names
    for task in ("softhard", "locating", "compliant", "classification"):
        assert {f"{task}_patchmatch", f"{task}_uv_direct"} <= names


@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: p.stem)
def test_config_parses_with_dataset_overrides(path, tmp_path):
    with draccus.config_type("json"):
        cfg = draccus.parse(TrainPipelineConfig, str(path), args=[f"--dataset.root={tmp_path}", "--policy.device=cpu"])
    assert cfg.policy.type.startswith("unitachand_") and cfg.policy.push_to_hub is False
    assert str(cfg.dataset.root) == str(tmp_path) and cfg.batch_size > 0
    if path.stem in BASELINES:
        assert cfg.policy.tactile_representation == BASELINES[path.stem]
