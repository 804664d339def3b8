"""The canonical hands: open hand topology, shape, pose, keypoints, UV atlas; MANO loading from a synthetic file."""

import pickle
import sys
import types

import numpy as np
import pytest
import torch
import trimesh

from lerobot_unitachand.hand import HandConfig, load_hand
from lerobot_unitachand.hand import atlas
from lerobot_unitachand.hand.base import FINGER_JOINTS, OPENPOSE_FROM_MANO
from lerobot_unitachand.hand.lbs import axis_angle_to_matrix
from lerobot_unitachand.hand.mano import ManoHand, frame_from_joints


@pytest.fixture(scope="module")
def hand():
    return load_hand()


def test_open_hand_is_one_closed_manifold_with_enough_vertices(hand):
    mesh = trimesh.Trimesh(hand.forward().vertices[0].numpy(), hand.faces, process=False)
    assert hand.n_vertices >= 700
    assert mesh.is_watertight and mesh.is_winding_consistent
    assert mesh.volume > 0  # outward normals
    assert len(mesh.split(only_watertight=False)) == 1
    assert mesh.euler_number == 2
    assert 150e-6 < mesh.volume < 500e-6  # an adult hand is roughly 300-450 cm³


def test_every_region_labelled_and_sides_split(hand):
    names = set(hand.region_names)
    for finger in atlas.FINGERS:
        for segment in atlas.SEGMENTS:
            assert f"{finger}_{segment}" in names
    assert {"palm", "dorsum"} <= names
    used = {hand.region_names[r] for r in np.unique(hand.vertex_region)}
    assert used == names
    assert (hand.vertex_side == 1).sum() > 300 and (hand.vertex_side == -1).sum() > 300


def test_rest_keypoints_follow_openpose_order_and_hand_frame(hand):
    kp = hand.forward().keypoints[0].numpy()
    assert kp.shape == (21, 3)
    np.testing.assert_allclose(kp[0], 0, atol=1e-7)  # wrist at the origin
    tips = kp[[4, 8, 12, 16, 20]]
    assert (tips[1:, 1] > 0.14).all()  # fingers point +y
    assert kp[4, 0] > kp[8, 0] > kp[12, 0] > kp[16, 0] > kp[20, 0]  # thumb radial (+x) ... pinky ulnar
    assert kp[12, 1] == pytest.approx(0.19, abs=0.01)  # middle fingertip ~ 19 cm from the wrist
    # tip keypoints are surface vertices
    verts = hand.forward().vertices[0].numpy()
    np.testing.assert_allclose(tips, verts[list(hand.tip_vertex_ids)], atol=1e-7)


def test_flexion_curls_fingers_towards_the_palm_and_skinning_is_rigid_far_from_joints(hand):
    theta = torch.zeros(1, 48)
    for j in FINGER_JOINTS["index"]:
        theta[0, 3 * j] = 0.8  # positive rotation about +x
    rest, bent = hand.forward(), hand.forward(None, theta)
    assert bent.keypoints[0, 8, 2] > rest.keypoints[0, 8, 2] + 0.03  # index tip moves palmar (+z)
    np.testing.assert_allclose(bent.keypoints[0, 12], rest.keypoints[0, 12], atol=1e-6)  # middle untouched
    # a distal-phalanx vertex far from the DIP moves rigidly with the DIP bone
    tip_id = hand.tip_vertex_ids[1]
    j3 = FINGER_JOINTS["index"][2]
    global_rot = axis_angle_to_matrix(theta.reshape(16, 3))[1:4]
    rot = global_rot[0] @ global_rot[1] @ global_rot[2]
    expected = bent.joints[0, j3] + rot @ (rest.vertices[0, tip_id] - rest.joints[0, j3])
    np.testing.assert_allclose(bent.vertices[0, tip_id], expected, atol=1e-5)


def test_shape_parameters_do_what_they_say(hand):
    def measure(index, value):
        beta = torch.zeros(1, 10)
        beta[0, index] = value
        out = hand.forward(beta)
        kp, v = out.keypoints[0], out.vertices[0]
        values = {"size": kp[12, 1], "palm_width": kp[5, 0] - kp[17, 0], "palm_length": kp[9, 1],
                  "index_length": (kp[8] - kp[5]).norm(), "thickness": v[:, 2].max() - v[:, 2].min()}
        return {k: float(x) for k, x in values.items()}

    base = measure(0, 0.0)
    assert measure(0, 1.0)["size"] / base["size"] == pytest.approx(np.exp(0.08), rel=1e-4)
    assert measure(1, 1.0)["palm_width"] / base["palm_width"] == pytest.approx(np.exp(0.06), rel=1e-4)
    assert measure(2, 1.0)["palm_length"] / base["palm_length"] == pytest.approx(np.exp(0.06), rel=1e-4)
    longer = measure(4, 1.0)
    assert longer["index_length"] / base["index_length"] == pytest.approx(np.exp(0.06), rel=1e-4)
    assert longer["palm_length"] == pytest.approx(base["palm_length"], rel=1e-6)  # only the index changed
    assert measure(9, 1.0)["thickness"] > base["thickness"]


def test_uv_atlas_is_anatomical_and_fixed_across_shape_and_pose(hand):
    assert hand.uv.min() >= 0 and hand.uv.max() <= 1
    for f, chart in enumerate(hand.face_chart[:: 50]):
        u0, v0, u1, v1 = atlas.CHARTS[hand.chart_names[chart]]
        uv = hand.uv[hand.uv_faces[f * 50]]
        assert (uv[:, 0] >= u0 - 1e-9).all() and (uv[:, 0] <= u1 + 1e-9).all()
        assert (uv[:, 1] >= v0 - 1e-9).all() and (uv[:, 1] <= v1 + 1e-9).all()
    palmar = [c for c in hand.chart_names if c.endswith("_palmar") or c == "palm"]
    assert all(atlas.CHARTS[c][2] <= 0.5 for c in palmar)  # palmar side on the left half
    assert all(atlas.CHARTS[c][0] >= 0.5 for c in hand.chart_names if c.endswith("_dorsal") or c == "dorsum")
    # UVs are a property of the topology, not of β or θ: the model has no way to change them
    assert not hasattr(hand.forward(), "uv")


def test_bad_shapes_and_values_are_rejected(hand):
    with pytest.raises(ValueError, match=r"betas: expected shape \(B, 10\)"):
        hand.forward(np.zeros(9))
    with pytest.raises(ValueError, match="thetas: contains NaN"):
        hand.forward(None, np.full(48, np.nan))
    with pytest.raises(ValueError, match="hand.model"):
        HandConfig(model="smplx")
    with pytest.raises(ValueError, match="mano_model_path"):
        HandConfig(model="mano")


# --- MANO through a synthetic file in MANO's format -----------------------------------------------------------
class _FakeCh:
    """Pickles like chumpy's Ch (module chumpy.ch, state dict with the data in 'x')."""

    def __init__(self, x):
        self.x = x


def _write_synthetic_mano(tmp_path, drop_key=None):
    """A MANO-format pickle + UV obj built from the open hand (so its geometry is a real hand)."""
    src = load_hand()
    v = src.forward().vertices[0].numpy().astype(np.float64)
    rot = np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1.0]])  # store it in a frame other than ours
    v_mano = v @ rot.T + np.array([0.1, 0.02, -0.03])
    n = len(v)
    rng = np.random.default_rng(0)
    weights = src.weights.numpy().astype(np.float64)
    j_regressor = np.zeros((16, n))
    joints = src.forward().joints[0].numpy()
    for j in range(16):  # regress each joint from its 4 nearest vertices, exactly
        near = np.argsort(np.linalg.norm(v - joints[j], axis=1))[:4]
        j_regressor[j, near] = 0.25
    import scipy.sparse as sp

    data = {
        "v_template": v_mano, "f": src.faces.astype(np.uint32), "weights": weights,
        "shapedirs": _FakeCh(rng.normal(0, 1e-3, (n, 3, 10))), "posedirs": rng.normal(0, 1e-4, (n, 3, 135)),
        "J_regressor": sp.csc_matrix(j_regressor), "kintree_table": np.array([[4294967295, 0, 1, 2, 0, 4, 5, 0, 7, 8, 0, 10, 11, 0, 13, 14], list(range(16))]),
        "hands_components": np.eye(45), "hands_mean": np.zeros(45), "bs_style": "lbs", "bs_type": "lrotmin",
    }
    if drop_key:
        del data[drop_key]
    module = types.ModuleType("chumpy.ch")
    _FakeCh.__module__, _FakeCh.__qualname__ = "chumpy.ch", "Ch"
    module.Ch = _FakeCh
    sys.modules["chumpy"], sys.modules["chumpy.ch"] = types.ModuleType("chumpy"), module
    try:
        pkl = tmp_path / "MANO_RIGHT.pkl"
        pkl.write_bytes(pickle.dumps(data, protocol=2))
    finally:
        del sys.modules["chumpy"], sys.modules["chumpy.ch"]
    lines = [f"v {a} {b} {c}" for a, b, c in v_mano] + [f"vt {a} {b}" for a, b in src.uv]
    lines += ["f " + " ".join(f"{vi + 1}/{ti + 1}" for vi, ti in zip(f, t)) for f, t in zip(src.faces, src.uv_faces)]
    obj = tmp_path / "MANO_UV_right.obj"
    obj.write_text("\n".join(lines) + "\n")
    return pkl, obj, v, joints, j_regressor


def test_mano_loads_without_chumpy_and_matches_our_conventions(tmp_path):
    pkl, obj, v, joints, j_regressor = _write_synthetic_mano(tmp_path)
    assert "chumpy" not in sys.modules
    tips = load_hand().tip_vertex_ids
    mano = ManoHand(pkl, obj, tip_vertex_ids=tips)
    out = mano.forward()
    # re-expressed in the hand frame defined anatomically by its joints (wrist origin, +y to the middle MCP,
    # +x from the pinky to the index MCP): exactly our geometry in that frame, whatever frame the file used
    regressed = j_regressor @ v
    expected = (v - regressed[0]) @ frame_from_joints(regressed).T
    np.testing.assert_allclose(out.vertices[0].numpy(), expected, atol=1e-5)
    assert out.keypoints.shape == (1, 21, 3)
    assert mano.hand_id.startswith("mano-")
    assert mano.uv.shape[1] == 2 and mano.uv_faces.shape == mano.faces.shape
    # shape blend shapes move the surface, pose blend shapes act only when posed
    moved = mano.forward(np.ones(10)).vertices
    assert 0 < (moved - out.vertices).abs().max() < 0.05
    theta = torch.zeros(1, 48)
    theta[0, 3] = 0.8
    assert mano.forward(None, theta).keypoints[0, 8, 2] > out.keypoints[0, 8, 2] + 0.02  # index curls palmar
    assert set(np.unique(mano.vertex_region)) > {mano.region_names.index("palm")}


def test_mano_selected_by_the_hand_config(tmp_path):
    pkl, obj, *_ = _write_synthetic_mano(tmp_path)
    hand = load_hand(HandConfig(model="mano", mano_model_path=str(pkl), mano_uv_obj_path=str(obj)))
    assert isinstance(hand, ManoHand)


def test_mano_missing_key_is_named(tmp_path):
    pkl, obj, *_ = _write_synthetic_mano(tmp_path, drop_key="posedirs")
    with pytest.raises(ValueError, match=r"missing keys \['posedirs'\]"):
        ManoHand(pkl, obj)


def test_mano_missing_file_is_named(tmp_path):
    with pytest.raises(FileNotFoundError, match="mano_model_path"):
        ManoHand(tmp_path / "nope.pkl", tmp_path / "nope.obj")


def test_openpose_order_covers_all_21_points():
    assert sorted(OPENPOSE_FROM_MANO) == list(range(21))
