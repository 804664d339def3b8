"""The converter on datasets shaped exactly like lerobot-record's (its own feature helpers build them)."""

import numpy as np
import pytest
from lerobot.datasets import LeRobotDataset
from lerobot.utils.feature_utils import build_dataset_frame, hw_to_dataset_features

from lerobot_unitachand.datasets import (convert_recorded, default_name_map, load_paired_arrays, open_unitachand,
                                         pose_from_keypoints)

ARM = ["arm.j0.pos", "arm.j1.pos"]
LENGTHS = (4, 3)


def _record_like(root, kind, projector, camera=None, task_state=True):
    """A lerobot-record dataset: every scalar (arm, tactile, hand, glove, mocap) inside observation.state."""
    ours = [n for names in default_name_map(kind, projector).values() for n in names]
    obs_names = ARM[:1] + ours + ARM[1:] if task_state else ours  # our names surrounded by task state
    hw_obs = {n: float for n in obs_names} | ({"cam": camera} if camera else {})
    act_names = [f"hand.{d}.pos" for d in projector.robot.dof_names] if kind == "paired" else ARM + ["hand.index.pos"]
    features = {**hw_to_dataset_features(hw_obs, "observation", use_video=False),
                **hw_to_dataset_features({n: float for n in act_names}, "action")}
    ds = LeRobotDataset.create("local/rec", 10, features, root=root, robot_type="realman_inspire", use_videos=False)
    rng = np.random.default_rng(0)
    values = []
    for episode, length in enumerate(LENGTHS):
        for t in range(length):
            v = {n: float(rng.integers(0, 4096)) for n in obs_names} | {n: float(rng.normal()) for n in act_names}
            if camera:
                v["cam"] = rng.integers(0, 256, camera, dtype=np.uint8)
            frame = {**build_dataset_frame(features, v, "observation"), **build_dataset_frame(features, v, "action")}
            ds.add_frame({**frame, "task": f"task {episode}"})
            values.append(v)
        ds.save_episode()
    ds.finalize()
    return values


def _column(values, names):
    return np.array([[v[n] for n in names] for v in values], dtype=np.float32)


def test_robot_recording(tmp_path, projector):
    values = _record_like(tmp_path / "rec", "robot", projector, camera=(12, 16, 3))
    meta_in = [{"object_id": 3, "category_id": 1, "object": "mug"}, {"object": "ball", "split": "val"}]
    dst = convert_recorded(tmp_path / "rec", tmp_path / "ours", "robot", projector=projector, episode_meta=meta_in,
                           progress=False)
    ds, meta = open_unitachand(dst, kind="robot")
    names = default_name_map("robot", projector)
    assert ds.meta.robot_type == "realman_inspire" and ds.fps == 10
    assert ds.features["observation.state"]["names"] == ARM
    assert ds.features["action"]["names"] == ARM + ["hand.index.pos"]
    items = [ds[i] for i in range(len(ds))]
    got = {k: np.stack([item[k].numpy() for item in items]) for k in items[0] if k != "task"}
    raw = _column(values, names["observation.inspire.raw"])
    np.testing.assert_array_equal(got["observation.inspire.raw"], raw)
    np.testing.assert_array_equal(got["observation.inspire.joints"], _column(values, names["observation.inspire.joints"]))
    np.testing.assert_array_equal(got["observation.uv.robot"], projector.compact("inspire", raw))
    np.testing.assert_array_equal(got["observation.state"], _column(values, ARM))
    np.testing.assert_array_equal(got["action"], _column(values, ARM + ["hand.index.pos"]))
    np.testing.assert_array_equal((got["observation.images.cam"].transpose(0, 2, 3, 1) * 255).round(),
                                  np.stack([v["cam"] for v in values]))
    np.testing.assert_array_equal(got["observation.object_id"], [3] * 4 + [-1] * 3)
    np.testing.assert_array_equal(got["observation.domain"], [1] * 7)
    assert [items[0]["task"], items[-1]["task"]] == ["task 0", "task 1"]
    assert meta["split"] == {"train": [0], "val": [1]}
    assert meta["objects"]["3"]["name"] == "mug" and meta["episodes"][1]["source_episode"] == 1
    assert meta["converted_from"]["robot_type"] == "realman_inspire"


def test_paired_recording_reads_as_arrays(tmp_path, projector):
    episode_meta = [{}, {"split": "val"}]
    _record_like(tmp_path / "with_arm", "paired", projector)
    with pytest.raises(ValueError, match=r"observation.state: kind 'paired' has no task state, but 2 source state names "
                                         r"are left after the split \(first: \['arm.j0.pos', 'arm.j1.pos'\]\)"):
        convert_recorded(tmp_path / "with_arm", tmp_path / "ours", "paired", projector=projector, episode_meta=episode_meta)
    values = _record_like(tmp_path / "rec", "paired", projector, task_state=False)
    names = default_name_map("paired", projector)
    renamed = {**names, "observation.glove.keypoints": ["mocap.kp00_w.pos", *names["observation.glove.keypoints"][1:]]}
    with pytest.raises(ValueError, match=r"name_map\['observation.glove.keypoints'\]: 1 of its 63 names are not in the "
                                         r"source observation.state names \(first: \['mocap.kp00_w.pos'\]\)"):
        convert_recorded(tmp_path / "rec", tmp_path / "ours", "paired", renamed, projector, episode_meta=episode_meta)
    convert_recorded(tmp_path / "rec", tmp_path / "ours", "paired", projector=projector, episode_meta=episode_meta,
                     progress=False)
    arrays = load_paired_arrays(tmp_path / "ours")
    glove = _column(values, names["observation.glove.raw"])
    np.testing.assert_array_equal(arrays["glove"], glove)
    np.testing.assert_array_equal(arrays["uv_human"], projector.compact("glove", glove))
    np.testing.assert_array_equal(arrays["human_pose"], pose_from_keypoints(_column(values, names["observation.glove.keypoints"])))
    np.testing.assert_array_equal(arrays["robot_pose"], _column(values, names["observation.inspire.joints"]))
    np.testing.assert_array_equal(arrays["is_val"], [False] * 4 + [True] * 3)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"name_map": {}}, r"name_map: kind 'robot' reads \['observation.inspire.raw', 'observation.inspire.joints'\] from "
                       r"observation.state; unknown keys \[\], missing keys \['observation.inspire.raw', "
                       r"'observation.inspire.joints'\]"),
    ({"name_map": {"observation.uv.robot": []}}, r"unknown keys \['observation.uv.robot'\]"),
    ({"episode_meta": [{}]}, r"episode_meta: expected 2 dicts \(one per source episode\), got 1"),
])
def test_converter_errors(kwargs, message, tmp_path, projector):
    _record_like(tmp_path / "rec", "robot", projector)
    with pytest.raises(ValueError, match=message):
        convert_recorded(tmp_path / "rec", tmp_path / "ours", "robot", projector=projector, **kwargs)
    with pytest.raises(FileNotFoundError, match=r"src_root: .* is not a LeRobot dataset"):
        convert_recorded(tmp_path / "none", tmp_path / "ours", "robot", projector=projector)


def test_converter_refuses_features_it_would_drop(tmp_path, projector):
    features = {"observation.state": {"dtype": "float32", "shape": (1,), "names": ["a.pos"]},
                "observation.tactile": {"dtype": "float32", "shape": (2,), "names": None},
                "action": {"dtype": "float32", "shape": (1,), "names": ["a.pos"]}}
    LeRobotDataset.create("local/x", 10, features, root=tmp_path / "rec", use_videos=False).finalize()
    with pytest.raises(ValueError, match=r"features \['observation.tactile'\] are neither observation.state, action nor cameras"):
        convert_recorded(tmp_path / "rec", tmp_path / "ours", "robot", projector=projector)
