import json
import shutil
from dataclasses import replace

import pytest

from ds_synthetic import records
from lerobot_unitachand.datasets import (check_projection, dataset_projection_config, load_paired_arrays,
                                         open_unitachand, write_dataset)
from lerobot_unitachand.tactile.canonical import TactileProjector, UVSettings


def test_open_returns_the_dataset_and_meta(written):
    root, _ = written["robot"]
    ds, meta = open_unitachand(root, kind="robot")
    assert ds.repo_id == "local/robot" and ds.num_episodes == 3 and meta["kind"] == "robot"
    assert int(ds[0]["observation.domain"]) == 1


def _copy(written, kind, tmp_path, edit=None):
    root = tmp_path / kind
    shutil.copytree(written[kind][0], root)
    if edit:
        path = root / "meta" / "unitachand.json"
        meta = json.loads(path.read_text())
        edit(meta)
        path.write_text(json.dumps(meta))
    return root


@pytest.mark.parametrize(("edit", "kind", "message"), [
    (lambda m: m.update(format_version=2), None, r"format_version: expected 1 \(this lerobot-unitachand\), got 2"),
    (lambda m: m.update(format="other"), None, r"format: expected 'unitachand', got 'other'"),
    (lambda m: m.update(kind="tactile"), None, r"kind: expected one of \['paired', 'human', 'robot', 'mixed'\], got 'tactile'"),
    (None, "paired", r"expected a 'paired' dataset, got kind 'human'"),
])
def test_open_refuses_bad_meta(edit, kind, message, written, tmp_path):
    with pytest.raises(ValueError, match=message):
        open_unitachand(_copy(written, "human", tmp_path, edit), kind=kind)


def test_open_refuses_a_plain_lerobot_dataset(written, tmp_path):
    root = _copy(written, "human", tmp_path)
    (root / "meta" / "unitachand.json").unlink()
    with pytest.raises(ValueError, match=r"is not a UniTacHand dataset: meta/unitachand.json is missing"):
        open_unitachand(root)


def test_open_a_missing_folder_creates_nothing(tmp_path):
    with pytest.raises(FileNotFoundError, match=r"is not a LeRobot dataset \(no meta/info.json\)"):
        open_unitachand(tmp_path / "nothing")
    assert not (tmp_path / "nothing").exists()  # LeRobotDataset(root=...) would have created it


def test_paired_arrays_need_both_domains(written):
    with pytest.raises(ValueError, match=r"a 'robot' dataset lacks the keys \['observation.glove.raw', "
                                         r"'observation.glove.pose', 'observation.uv.human', 'observation.trajectory'\]"):
        load_paired_arrays(written["robot"][0])


@pytest.mark.parametrize(("split", "message"), [("train", "the val split is empty"), ("val", "the train split is empty")])
def test_paired_arrays_need_both_splits(split, message, tmp_path, projector):
    episodes = records("paired", 2)
    for e in episodes:
        e.meta["split"] = split
    root = write_dataset(episodes, tmp_path / "ds", "local/ds", "paired", 40, projector, progress=False)
    with pytest.raises(ValueError, match=message):
        load_paired_arrays(root)


def test_check_projection(written, projector):
    _, meta = open_unitachand(written["paired"][0])
    check_projection(meta, projector)
    other = json.loads(json.dumps(meta))
    other["projection"]["uv"]["compact_grid"] = 16
    other["projection"]["fingerprint"] = "0" * 16
    with pytest.raises(ValueError, match=r"differs from the projector's in \['uv', 'fingerprint'\] "
                                         r"\(fingerprint '0000000000000000' vs '[0-9a-f]{16}'\)"):
        check_projection(other, projector)


def test_dataset_projection_config_reprojects_from_the_copies(written, projector):
    root, _ = written["paired"]
    config = dataset_projection_config(root)
    assert config.glove_layout == str(root / "meta" / "unitachand" / "glove_layout.yaml")
    assert replace(config, glove_layout=None, inspire_layout=None, shape_fit=None) == projector.config
    meta = open_unitachand(root)[1]
    check_projection(meta, TactileProjector(config))  # same content, other paths: the same projection
    uv = UVSettings(**{**config.uv.to_dict(), "resolution": 256, "compact_resolution": 64, "compact_grid": 8})
    with pytest.raises(ValueError, match=r"in \['uv', 'compact_dim', 'fingerprint'\]"):
        check_projection(meta, TactileProjector(replace(config, uv=uv)))
