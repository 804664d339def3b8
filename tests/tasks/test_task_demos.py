"""``unitachand demos``: expert demonstrations become datasets of our schema that LeRobot opens, with the
task's state and action names, and the stored frames are the environment's own."""

import numpy as np
import pytest
from lerobot.datasets import LeRobotDataset

from lerobot_unitachand.cli.main import main
from lerobot_unitachand.datasets.meta import read_meta
from lerobot_unitachand.sim.tasks.demos import make_task_env
from lerobot_unitachand.sim.tasks.spec import CLASSES, task_spec


def test_human_demonstrations_open_in_lerobot(tmp_path):
    out = tmp_path / "classification_human"
    args = ["demos", "--task", "classification", "--domain", "human", "--episodes", "4", "--seed", "2",
            "--out", str(out), "--val-every", "2"]
    assert main(args) == 0
    ds = LeRobotDataset("local/unitachand_classification_human", root=out)
    spec, features = task_spec("unitachand_classification"), ds.features
    for key, shape in {"observation.glove.raw": (137,), "observation.glove.keypoints": (63,),
                       "observation.glove.pose": (60,), "observation.glove.wrist_pose": (7,),
                       "observation.domain": (1,), "observation.state": (3,), "action": (len(CLASSES),)}.items():
        assert tuple(features[key]["shape"]) == shape, key
    assert features["observation.state"]["names"] == list(spec.state_names)
    assert features["action"]["names"] == [f"class.{c}" for c in CLASSES]
    assert ds.num_frames == 4 * spec.episode_steps and ds.fps == 20
    meta = read_meta(out, "human")
    demos = [d for e in meta["episodes"] for d in e["demonstrations"]]
    assert sorted(d["demonstration"] for d in demos) == [0, 1, 2, 3]
    assert {d["split"] for d in demos} == {"train", "val"}
    for episode in meta["episodes"]:  # one LeRobot episode per class and split
        assert {d["class"] for d in episode["demonstrations"]} == {episode["class"]}
    frame = ds[0]
    assert float(frame["action"].sum()) == 1.0 and frame["observation.domain"].item() == 0


def test_a_single_robot_demonstration_for_the_one_shot_setting(tmp_path):
    out = tmp_path / "oneshot_robot"
    args = ["demos", "--task", "oneshot", "--domain", "robot", "--episodes", "1", "--seed", "5", "--out", str(out)]
    assert main(args) == 0
    ds = LeRobotDataset("local/unitachand_oneshot_robot", root=out)
    assert ds.num_episodes == 1
    assert tuple(ds.features["observation.images.front"]["shape"]) == (96, 96, 3)
    assert tuple(ds.features["observation.inspire.raw"]["shape"]) == (1062,)
    assert ds.features["action"]["names"] == [f"arm.j{i}.pos" for i in range(1, 7)]
    (episode,) = read_meta(out, "robot")["episodes"]
    assert episode["destination"] and episode["length"] == ds.num_frames
    env = make_task_env("unitachand_oneshot", "robot")  # replay: the stored frames are the env's
    obs, _ = env.reset(seed=episode["seed"])
    first = ds[0]
    np.testing.assert_allclose(first["observation.state"].numpy(), obs["agent_pos"], atol=1e-6)
    np.testing.assert_allclose(first["action"].numpy(), env.expert_action(), atol=1e-6)
    np.testing.assert_allclose(first["observation.images.front"].numpy(),
                               obs["pixels"]["front"].transpose(2, 0, 1) / 255.0, atol=1e-6)


@pytest.mark.parametrize("extra, message", [
    (["--task", "juggling", "--domain", "robot"], "--task"),
    (["--task", "locating", "--domain", "robot", "--objects", "unseen"], "--objects"),
    (["--task", "softhard", "--domain", "robot", "--episodes", "0"], "episodes"),
])
def test_bad_arguments_are_refused(tmp_path, extra, message):
    args = ["demos", "--episodes", "1", "--out", str(tmp_path / "x"), *extra]
    with pytest.raises(SystemExit, match=message):
        main(args)


def test_an_existing_folder_is_not_overwritten(tmp_path):
    (tmp_path / "x").mkdir()
    with pytest.raises(SystemExit, match="already exists"):
        main(["demos", "--task", "compliant", "--domain", "robot", "--episodes", "1", "--out", str(tmp_path / "x")])
