import numpy as np
import pytest

from ds_synthetic import ACTION_NAMES, STATE_NAMES, frames
from lerobot_unitachand.datasets import build_features, load_schema, pose_from_keypoints, validate_episode
from lerobot_unitachand.datasets.schema import derive_missing

GLOVE = ["observation.glove.raw", "observation.glove.keypoints", "observation.glove.pose", "observation.glove.wrist_pose"]
INSPIRE = ["observation.inspire.raw", "observation.inspire.joints"]
IDS = ["observation.object_id", "observation.category_id"]
EXPECTED_KEYS = {
    "paired": {"observation.trajectory", *IDS, *GLOVE, *INSPIRE, "observation.uv.human", "observation.uv.robot", "action"},
    "human": {"observation.domain", *IDS, *GLOVE, "observation.uv.human", "observation.state", "action"},
    "robot": {"observation.domain", *IDS, *INSPIRE, "observation.uv.robot", "observation.state", "action"},
}


def _features(kind, projector, **kwargs):
    names = {} if kind == "paired" else {"state_names": STATE_NAMES, "action_names": ACTION_NAMES}
    return build_features(kind, projector, **names, **kwargs)


@pytest.mark.parametrize("kind", ["paired", "human", "robot"])
def test_features_match_the_documented_schema(kind, projector):
    features = _features(kind, projector)
    assert set(features) == EXPECTED_KEYS[kind]
    D = projector.compact_dim
    shapes = {"observation.domain": (1,), "observation.trajectory": (1,), "observation.object_id": (1,), "observation.category_id": (1,),
              "observation.glove.raw": (137,), "observation.glove.keypoints": (63,), "observation.glove.pose": (60,),
              "observation.glove.wrist_pose": (7,), "observation.inspire.raw": (1062,), "observation.inspire.joints": (6,),
              "observation.uv.human": (D,), "observation.uv.robot": (D,), "observation.state": (3,),
              "action": (6,) if kind == "paired" else (4,)}
    for key, ft in features.items():
        assert ft["shape"] == shapes[key], key
        assert ft["dtype"] == ("int64" if key in ("observation.domain", "observation.trajectory", *IDS) else "float32"), key
        assert ft["names"] is None or len(ft["names"]) == ft["shape"][0], key
    dofs = ["pinky", "ring", "middle", "index", "thumb_bend", "thumb_rotation"]
    assert features["action"]["names"] == (dofs if kind == "paired" else ACTION_NAMES)
    if kind != "robot":
        assert features["observation.glove.raw"]["names"] == [s.name for s in projector.glove_layout.sensors]
        assert features["observation.glove.keypoints"]["names"][:4] == ["kp00_x", "kp00_y", "kp00_z", "kp01_x"]
        assert features["observation.glove.pose"]["names"][0] == "kp01_x"
        assert features["observation.glove.wrist_pose"]["names"] == ["x", "y", "z", "qx", "qy", "qz", "qw"]
        assert features["observation.uv.human"]["names"] is None
    if kind != "human":
        taxels = features["observation.inspire.raw"]["names"]
        assert taxels[:4] == ["pinky_tip_r0_c0", "pinky_tip_r0_c1", "pinky_tip_r0_c2", "pinky_tip_r1_c0"]
        assert taxels[-2:] == ["palm_r6_c13", "palm_r7_c13"]  # the palm is stored column-major
        assert len(set(taxels)) == 1062
        assert features["observation.inspire.joints"]["names"] == dofs


def test_kinds_agree_on_shared_keys():
    schemas = {k: load_schema(k).features for k in ("paired", "human", "robot")}
    for key in set(schemas["human"]) | set(schemas["robot"]):
        specs = {(s[key].dtype, s[key].shape, str(s[key].names)) for s in schemas.values() if key in s}
        assert len(specs) == 1 or key == "action", (key, specs)


def test_cameras(projector):
    features = _features("human", projector, cameras={"scene": {"shape": (24, 32, 3), "dtype": "image"}, "top": {"shape": (8, 8, 3)}})
    assert features["observation.images.scene"] == {"dtype": "image", "shape": (24, 32, 3), "names": ["height", "width", "channels"]}
    assert features["observation.images.top"]["dtype"] == "video"


@pytest.mark.parametrize(("kind", "kwargs", "message"), [
    ("tactile", {}, r"kind: expected one of \['paired', 'human', 'robot', 'mixed'\], got 'tactile'"),
    ("paired", {"state_names": ["a"]}, r"state_names: kind 'paired' fixes these names itself"),
    ("paired", {"cameras": {"c": {"shape": (8, 8, 3)}}}, r"cameras: kind 'paired' has no cameras, got \['c'\]"),
    ("human", {"action_names": ["a"]}, r"state_names: the 'observation.state' feature needs its names"),
    ("robot", {"state_names": ["a"], "action_names": ["b"], "cameras": {"c": {"shape": (8, 8)}}},
     r"cameras\['c'\]: expected \{'shape': \(H, W, 3\), 'dtype': one of \['video', 'image'\]\}, got \{'shape': \(8, 8\)\}"),
    ("robot", {"state_names": ["a"], "action_names": ["b"], "cameras": {"c": {"shape": (8, 8, 3), "dtype": "depth"}}},
     r"cameras\['c'\]"),
])
def test_build_features_errors(kind, kwargs, message, projector):
    with pytest.raises(ValueError, match=message):
        build_features(kind, projector, **kwargs)


def _paired_frames(projector, length=4):
    return derive_missing("paired", frames("paired", length, seed=0), projector)


def _edit(key, fn):
    def edit(f):
        f[key] = fn(f[key])
    return edit


def _nan(f):
    f["observation.glove.raw"] = f["observation.glove.raw"].copy()
    f["observation.glove.raw"][2, 5] = np.nan


BAD_EPISODES = [
    (lambda f: f.pop("observation.inspire.raw"),
     r"episode 7: missing keys \['observation.inspire.raw'\], unknown keys \[\]; 'observation.inspire.raw' must be an "
     r"array of shape \(T, 1062\)"),
    (lambda f: f.update(extra=np.zeros((4, 1))), r"unknown keys \['extra'\]"),
    (_edit("observation.glove.raw", lambda x: x[:, :136]),
     r"episode 7: observation.glove.raw: expected shape \(T, 137\) with T >= 1, got \(4, 136\)"),
    (_edit("observation.glove.raw", lambda x: x[0]), r"observation.glove.raw: expected shape \(T, 137\) with T >= 1, got \(137,\)"),
    (_edit("action", lambda x: x[:3]), r"action: expected shape \(T, 6\) with T = 4 like the other keys, got \(3, 6\)"),
    (_nan, r"episode 7: observation.glove.raw: 1 NaN/inf values \(first at frame 2\)"),
    (_edit("observation.object_id", lambda x: x + 0.5), r"observation.object_id: expected int64 values, got dtype float64"),
    (_edit("action", lambda x: x.astype(str)), r"action: expected float32 values, got dtype <U"),
]


@pytest.mark.parametrize(("edit", "message"), BAD_EPISODES)
def test_bad_episodes_name_the_key(edit, message, projector):
    f = _paired_frames(projector)
    edit(f)
    with pytest.raises(ValueError, match=message):
        validate_episode(build_features("paired", projector), f, "episode 7")


def test_validate_casts_to_the_exact_dtypes(projector):
    f = _paired_frames(projector)
    f["action"] = f["action"].astype(np.float64)
    out, length = validate_episode(build_features("paired", projector), f)
    assert length == 4 and out["action"].dtype == np.float32 and out["observation.object_id"].dtype == np.int64


def test_derived_features(projector):
    f = frames("human", 3, seed=1)
    derived = derive_missing("human", f, projector)
    kp = f["observation.glove.keypoints"].reshape(3, 21, 3)
    np.testing.assert_array_equal(derived["observation.glove.pose"], (kp[:, 1:] - kp[:, :1]).reshape(3, 60))
    np.testing.assert_array_equal(derived["observation.uv.human"], projector.compact("glove", f["observation.glove.raw"]))
    np.testing.assert_array_equal(derived["observation.domain"], np.zeros((3, 1), dtype=np.int64))
    assert "observation.uv.robot" not in derived
    given = {**f, "observation.glove.pose": np.ones((3, 60), np.float32)}
    assert derive_missing("human", given, projector)["observation.glove.pose"] is given["observation.glove.pose"]
    assert pose_from_keypoints(f["observation.glove.keypoints"]).shape == (3, 60)


def test_derivation_errors_name_the_source(projector):
    f = frames("robot", 3, seed=2)
    f["observation.inspire.raw"][1, 7] = 5000
    with pytest.raises(ValueError, match=r"episode 4: observation.inspire.raw \(needed to derive observation.uv.robot\): "
                                         r"inspire: values must lie in \[0, 4095\], got range \[0, 5000\]"):
        derive_missing("robot", f, projector, "episode 4")
    f = {**frames("human", 3, seed=2), "observation.domain": np.ones((3, 1), dtype=np.int64)}
    with pytest.raises(ValueError, match=r"observation.domain: a 'human' dataset has domain 0 in every frame, got values \[1\]"):
        derive_missing("human", f, projector)
