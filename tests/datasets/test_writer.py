import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from lerobot.datasets import LeRobotDataset

from ds_synthetic import frames, records, write_kind
from lerobot_unitachand.datasets import EpisodeRecord, load_paired_arrays, write_dataset
from lerobot_unitachand.datasets.schema import derive_missing

VENV_BIN = Path(sys.executable).parent


def _expected(kind, episodes, projector):
    """The episodes' frames concatenated, with the derived features the writer adds."""
    derived = [derive_missing(kind, e.frames, projector) for e in episodes]
    return {k: np.concatenate([d[k] for d in derived]) for k in derived[0]}


@pytest.mark.parametrize("kind", ["paired", "human", "robot"])
def test_round_trip_through_lerobot_dataset(kind, written, projector):
    root, episodes = written[kind]
    expected = _expected(kind, episodes, projector)
    ds = LeRobotDataset(f"local/{kind}", root=root)
    assert ds.num_episodes == 3 and ds.num_frames == 5 + 6 + 7 == len(ds)
    items = [ds[i] for i in range(len(ds))]
    for key, values in expected.items():
        got = np.stack([item[key].numpy() for item in items])
        if key.startswith("observation.images."):
            got = (got.transpose(0, 2, 3, 1) * 255).round()
            if ds.features[key]["dtype"] == "video":  # lossy AV1: close, not exact
                assert np.abs(got - values).mean() < 8, key
                continue
        np.testing.assert_array_equal(got.reshape(values.shape), values, err_msg=key)
    assert [item["task"] for item in items[:6]] == ["grasp object 0"] * 5 + ["grasp object 1"]


def test_round_trip_through_paired_arrays(written, projector):
    root, episodes = written["paired"]
    expected = _expected("paired", episodes, projector)
    arrays = load_paired_arrays(root)
    for name, key in [("glove", "observation.glove.raw"), ("human_pose", "observation.glove.pose"),
                      ("robot", "observation.inspire.raw"), ("robot_pose", "observation.inspire.joints"),
                      ("uv_human", "observation.uv.human"), ("uv_robot", "observation.uv.robot")]:
        assert arrays[name].dtype == np.float32
        np.testing.assert_array_equal(arrays[name], expected[key], err_msg=name)
    np.testing.assert_array_equal(arrays["object_id"], expected["observation.object_id"][:, 0])
    np.testing.assert_array_equal(arrays["episode"], np.repeat([0, 1, 2], [5, 6, 7]))
    np.testing.assert_array_equal(arrays["frame"], np.concatenate([np.arange(n) for n in (5, 6, 7)]))
    np.testing.assert_array_equal(arrays["is_val"], np.repeat([False, False, True], [5, 6, 7]))
    assert arrays["meta"]["kind"] == "paired"


@pytest.mark.parametrize("kind", ["paired", "human", "robot"])
def test_lerobot_metadata_and_stats(kind, written):
    root, _ = written[kind]
    info = json.loads((root / "meta" / "info.json").read_text())
    assert info["codebase_version"] == "v3.0" and info["fps"] == 40
    assert info["total_episodes"] == 3 and info["total_frames"] == 18
    stats = json.loads((root / "meta" / "stats.json").read_text())
    tactile = {"paired": ["observation.glove.raw", "observation.inspire.raw", "observation.uv.human", "observation.uv.robot"],
               "human": ["observation.glove.raw", "observation.uv.human"],
               "robot": ["observation.inspire.raw", "observation.uv.robot"]}[kind]
    for key in tactile:
        assert len(stats[key]["mean"]) == info["features"][key]["shape"][0], key
    assert not Path(f"{root}.tmp").exists()


def test_unitachand_meta(written, projector):
    root, episodes = written["human"]
    meta = json.loads((root / "meta" / "unitachand.json").read_text())
    assert (meta["format"], meta["format_version"], meta["kind"], meta["fps"]) == ("unitachand", 1, "human", 40)
    assert meta["projection"] == projector.metadata()
    assert meta["split"] == {"train": [0, 1], "val": [2]}
    assert meta["episodes"][1] == {"object": "obj1", "category": "cat1", "seed": 1, "split": "train", "episode_index": 1,
                                   "task": "grasp object 1", "length": 6, "object_ids": [1], "category_ids": [1]}
    assert meta["objects"] == {"0": {"name": "obj0", "category": "cat0", "category_id": 0, "episodes": [0, 2]},
                               "1": {"name": "obj1", "category": "cat1", "category_id": 1, "episodes": [1]}}
    assert meta["generator"] == "ds_synthetic"
    copies = root / "meta" / "unitachand"
    assert (copies / "glove_layout.yaml").read_text() == Path(projector.glove_layout.source).read_text()
    assert (copies / "inspire_layout.yaml").read_text() == projector.inspire_layout_text()
    assert json.loads((copies / "shape_fit.json").read_text())["betas"] == meta["projection"]["shape_fit"]["betas"]


def test_stock_edit_dataset_info_reads_it(written):
    root, _ = written["robot"]
    run = subprocess.run([str(VENV_BIN / "lerobot-edit-dataset"), "--repo_id=local/robot", f"--root={root}",
                          "--operation.type=info"], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr[-2000:]
    assert "Total episode: 3" in run.stdout and "Total frame(Actual Count): 18(18)" in run.stdout, run.stdout


def test_existing_root_is_refused(written, projector):
    root, _ = written["paired"]
    with pytest.raises(FileExistsError, match=f"root: {root} already exists"):
        write_kind("paired", root, projector)


def _one(task="t", meta=None):
    return EpisodeRecord(frames("paired", 3, seed=0), task, meta or {})


def _write(tmp_path, projector, episodes, **kwargs):
    return write_dataset(episodes, tmp_path / "ds", "local/ds", "paired", kwargs.pop("fps", 40), projector,
                         progress=False, **kwargs)


@pytest.mark.parametrize(("episodes", "kwargs", "message"), [
    (lambda: [], {}, r"episodes: expected at least one EpisodeRecord, got none"),
    (lambda: records("paired", 1), {"extra_meta": {"split": 1}}, r"extra_meta: keys \['split'\] are reserved"),
    (lambda: records("paired", 1), {"fps": 0}, r"fps: expected a positive int, got 0"),
    (lambda: [_one(meta={"split": "test"})], {}, r"episode 0: meta\['split'\]: expected one of \['train', 'val'\], got 'test'"),
    (lambda: [_one(task="")], {}, r"episode 0: task: expected a non-empty string, got ''"),
    (lambda: [_one(meta={"x": object()})], {}, r"episode 0: meta must be JSON-serialisable"),
    (lambda: [*records("paired", 1), records("human", 1)[0]], {}, r"episode 1: missing keys \['observation.trajectory', 'observation.inspire.raw'"),
])
def test_bad_writes_leave_nothing(episodes, kwargs, message, tmp_path, projector):
    with pytest.raises(ValueError, match=message):
        _write(tmp_path, projector, episodes(), **kwargs)
    assert list(tmp_path.iterdir()) == []


def test_conflicting_object_names(tmp_path, projector):
    episodes = records("paired", 3)
    episodes[2].meta["object"] = "mug"
    with pytest.raises(ValueError, match=r"episode 2: object 0 has name 'mug', but an earlier episode gave 'obj0'"):
        _write(tmp_path, projector, episodes)
