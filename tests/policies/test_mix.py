"""``unitachand dataset mix``: one co-training dataset, the mix ratio recorded, incompatible sources refused."""

import json

import numpy as np
import pytest

from lerobot_unitachand.cli.main import main
from lerobot_unitachand.datasets.meta import read_meta
from lerobot_unitachand.datasets.reader import read_columns
from policy_data import write_task_dataset


def test_mixed_dataset_has_per_frame_domain_masks_and_records_the_ratio(task_data):
    root = task_data["mixed"]
    meta = read_meta(root, kind="mixed")
    mix = meta["mix"]
    assert (mix["human_episodes"], mix["robot_episodes"], mix["robot_episodes_available"], mix["robot_weight"]) == (3, 1, 2, 2)
    assert mix["robot_frames"] == 2 * 12 and mix["robot_frame_share"] == pytest.approx(24 / 60)
    assert mix["summary"] in (root / "README.md").read_text()
    assert [e["domain"] for e in meta["episodes"]] == ["human"] * 3 + ["robot"] * 2
    cols = read_columns(root, ["observation.domain", "observation.glove.valid", "observation.inspire.valid",
                               "observation.glove.raw", "observation.inspire.raw"])
    human = cols["observation.domain"].reshape(-1) == 0
    assert human.sum() == 36 and np.array_equal(cols["observation.glove.valid"].reshape(-1), human.astype(np.float32))
    assert not cols["observation.glove.raw"][~human].any() and not cols["observation.inspire.raw"][human].any()
    assert np.array_equal(cols["observation.inspire.valid"].reshape(-1), (~human).astype(np.float32))
    info = json.loads((root / "meta" / "info.json").read_text())
    assert info["features"]["observation.images.front"]["shape"] == [64, 64, 3]


def test_mix_refuses_other_state_spaces_and_missing_episodes(task_data, paired_dataset, tmp_path):
    other = write_task_dataset(tmp_path / "other", paired_dataset, "robot", n=1, state_dim=3)
    with pytest.raises(SystemExit, match="has observation.state names .* mixed datasets need one fps, state/action space"):
        main(["dataset", "mix", "--human", str(task_data["human"]), "--robot", str(other), "--out", str(tmp_path / "m1")])
    with pytest.raises(SystemExit, match="asked for 5 robot training episodes, the robot datasets have 2"):
        main(["dataset", "mix", "--human", str(task_data["human"]), "--robot", str(task_data["robot"]),
              "--robot-episodes", "5", "--out", str(tmp_path / "m2")])
    with pytest.raises(SystemExit, match="expected a 'robot' dataset, got kind 'human'"):
        main(["dataset", "mix", "--human", str(task_data["human"]), "--robot", str(task_data["human"]), "--out", str(tmp_path / "m3")])
    assert not any((tmp_path / m).exists() for m in ("m1", "m2", "m3"))
