"""The authored Inspire RH56DFTP model: URDF, kinematics, raw mapping, keypoints, surface, taxels, DexPilot."""

import copy

import numpy as np
import pytest
import trimesh
import yaml
import yourdfpy

from lerobot_unitachand.kinematics import inspire_params
from lerobot_unitachand.kinematics.inspire import URDF_PATH, InspireHandModel
from lerobot_unitachand.kinematics.inspire_urdf import build_urdf, write_urdf
from lerobot_unitachand.paths import cfg_file
from lerobot_unitachand.tactile.inspire_layout import LAYOUT_FILE, parse_inspire_layout

FINGER_DOF = {"pinky": 0, "ring": 1, "middle": 2, "index": 3}
FINGER_KP = {"index": 5, "middle": 9, "ring": 13, "pinky": 17}  # MCP; PIP, DIP, tip follow
TIP_LENGTH = {"index": 0.045, "middle": 0.048, "ring": 0.045, "pinky": 0.037}  # published


@pytest.fixture(scope="module")
def model():
    return InspireHandModel()


@pytest.fixture(scope="module")
def random_q(model):
    return np.random.default_rng(0).uniform(model.q_limits[:, 0], model.q_limits[:, 1], size=(16, 6))


# --- URDF ---------------------------------------------------------------------------------------------------
def test_committed_urdf_is_the_generator_output(tmp_path):
    assert URDF_PATH.read_text() == build_urdf()
    assert write_urdf(tmp_path / "hand.urdf").read_text() == build_urdf()


def test_urdf_loads_in_yourdfpy_with_mimic_tags(model):
    robot = yourdfpy.URDF.load(str(URDF_PATH))
    assert set(robot.actuated_joint_names) == set(model.dof_joint_names)
    assert set(robot.link_map) == set(model.link_names)
    assert robot.base_link == "hand_base"
    mimics = {j.name: (j.mimic.joint, j.mimic.multiplier, j.mimic.offset) for j in robot.robot.joints if j.mimic}
    assert mimics["index_intermediate_joint"] == ("index_proximal_joint", 1.06399, -0.04545)
    assert mimics["thumb_intermediate_joint"] == ("thumb_proximal_pitch_joint", 1.334, 0.0)
    assert mimics["thumb_distal_joint"] == ("thumb_proximal_pitch_joint", 0.667, 0.0)
    assert len(mimics) == 6
    for link in robot.robot.links:  # primitive geometry only, no mesh files
        assert all(v.geometry.mesh is None for v in link.visuals + link.collisions)


def test_forward_kinematics_matches_yourdfpy(model, random_q):
    robot = yourdfpy.URDF.load(str(URDF_PATH))
    poses = model.link_poses(random_q)
    for i, q in enumerate(random_q):
        robot.update_cfg(dict(zip(model.dof_joint_names, q)))
        for name in model.link_names:
            np.testing.assert_allclose(poses[name][i], robot.get_transform(name, "hand_base"), atol=1e-9)


# --- joints and raw mapping ---------------------------------------------------------------------------------
def test_names_and_limits(model):
    assert model.dof_names == ("pinky", "ring", "middle", "index", "thumb_bend", "thumb_rotation")
    assert model.dof_joint_names[4:] == ("thumb_proximal_pitch_joint", "thumb_proximal_yaw_joint")
    assert len(model.joint_names) == 12 and set(model.dof_joint_names) <= set(model.joint_names)
    np.testing.assert_allclose(model.q_limits, [[0, 1.47]] * 4 + [[0, 0.6], [0, 1.308]])


def test_mimic_relations(model, random_q):
    full = dict(zip(model.joint_names, np.moveaxis(model.full_joint_positions(random_q), -1, 0)))
    for finger, d in FINGER_DOF.items():
        np.testing.assert_allclose(full[f"{finger}_proximal_joint"], random_q[:, d])
        np.testing.assert_allclose(full[f"{finger}_intermediate_joint"], 1.06399 * random_q[:, d] - 0.04545)
    np.testing.assert_allclose(full["thumb_proximal_pitch_joint"], random_q[:, 4])
    np.testing.assert_allclose(full["thumb_proximal_yaw_joint"], random_q[:, 5])
    np.testing.assert_allclose(full["thumb_intermediate_joint"], 1.334 * random_q[:, 4])
    np.testing.assert_allclose(full["thumb_distal_joint"], 0.667 * random_q[:, 4])


def test_raw_mapping_unitree_convention(model, random_q):
    np.testing.assert_allclose(model.raw_to_q(np.full(6, 1000)), 0.0)  # open hand = all 1000
    np.testing.assert_allclose(model.raw_to_q(np.zeros(6)), model.q_limits[:, 1])
    np.testing.assert_allclose(model.raw_to_q([500] * 6), model.q_limits[:, 1] / 2)
    raw = model.q_to_raw(random_q)
    assert raw.shape == random_q.shape and raw.min() >= 0 and raw.max() <= 1000
    np.testing.assert_allclose(model.raw_to_q(raw), random_q, atol=1e-12)
    np.testing.assert_allclose(raw, 1000 * (model.q_limits[:, 1] - random_q) / model.q_limits[:, 1])


def test_raw_mapping_inspire_convention_and_custom_ranges():
    ranges = [[0.1, 1.4]] * 4 + [[0.0, 0.5], [0.1, 1.3]]
    model = InspireHandModel(q_ranges=ranges, thumb_rotation_convention="inspire_rh56dftp")
    open_raw = [1000, 1000, 1000, 1000, 1000, 0]  # this convention's open hand
    np.testing.assert_allclose(model.raw_to_q(open_raw), [0.1] * 4 + [0.0, 0.1])
    np.testing.assert_allclose(model.raw_to_q([0, 0, 0, 0, 0, 1000]), [1.4] * 4 + [0.5, 1.3])  # thumb across palm
    np.testing.assert_allclose(model.q_to_raw([0.75] * 4 + [0.25, 0.7]), [500] * 6)
    raw = np.random.default_rng(1).uniform(0, 1000, size=(3, 5, 6))
    np.testing.assert_allclose(model.q_to_raw(model.raw_to_q(raw)), raw, atol=1e-9)


@pytest.mark.parametrize(
    "call, pattern",
    [
        (lambda m: m.raw_to_q(np.zeros(5)), r"raw: expected shape \(\.\.\., 6\).*got shape \(5,\)"),
        (lambda m: m.raw_to_q([0, 0, np.nan, 0, 0, 0]), r"raw: expected finite.*NaN"),
        (lambda m: m.raw_to_q([0, 0, 0, 0, 0, 1001]), r"raw\[\.\.\., 5\] \(thumb_rotation\).*\[0, 1000\].*1001"),
        (lambda m: m.q_to_raw([0, 0, 0, 0, -0.1, 0]), r"q6\[\.\.\., 4\] \(thumb_bend\).*\[0, 0\.6\] rad.*-0\.1"),
        (lambda m: m.link_poses([2.0, 0, 0, 0, 0, 0]), r"q6\[\.\.\., 0\] \(pinky\).*\[0, 1\.47\].*got 2"),
        (lambda m: m.taxels(np.zeros((3, 7))), r"q6: expected shape \(\.\.\., 6\).*\(3, 7\)"),
        (lambda m: m.keypoints([np.inf] * 6), r"q6: expected finite"),
        (lambda m: m.sample_surface(0), r"n: expected a positive int, got 0"),
        (lambda m: m.surface_mesh(np.zeros((2, 6))), r"q6: expected one pose of shape \(6,\).*\(2, 6\)"),
        (lambda m: InspireHandModel(thumb_rotation_convention="left"), r"thumb_rotation_convention.*unitree.*'left'"),
        (lambda m: InspireHandModel(q_ranges=[[0, 1.7]] * 4 + [[0, 0.5], [-0.1, 1.3]]),
         r"q_ranges: expected shape \(6, 2\).*inside the URDF limits.*1\.7"),
        (lambda m: InspireHandModel(q_ranges=np.zeros((6, 2))), r"q_ranges:.*q_min < q_max"),
    ],
)
def test_bad_inputs_raise_clear_errors(model, call, pattern):
    with pytest.raises(ValueError, match=pattern):
        call(model)


def test_limit_tolerance_accepts_optimiser_output(model):
    q = model.q_limits[:, 1] + 1e-3  # as dex-retargeting may return
    assert np.isfinite(model.keypoints(q)).all()
    np.testing.assert_allclose(model.q_to_raw(q), 0.0)


# --- keypoints ------------------------------------------------------------------------------------------------
def test_open_hand_keypoints(model):
    kp = model.keypoints()
    assert kp.shape == (21, 3)
    np.testing.assert_allclose(kp[0], 0.0)
    for finger, mcp in FINGER_KP.items():
        segment = kp[mcp + 3] - kp[mcp]
        assert segment[1] / np.linalg.norm(segment) > 0.999  # fingers point along +y
        assert kp[mcp, 1] == pytest.approx(0.136)
        assert np.linalg.norm(kp[mcp + 1] - kp[mcp]) == pytest.approx(0.032)
        assert np.linalg.norm(kp[mcp + 3] - kp[mcp + 1]) == pytest.approx(TIP_LENGTH[finger])
        assert np.linalg.norm(kp[mcp + 2] - kp[mcp + 1]) == pytest.approx(0.55 * TIP_LENGTH[finger])
    assert kp[8, 0] > kp[12, 0] > kp[16, 0] > kp[20, 0]  # index radial, pinky ulnar
    assert kp[12, 1] == kp[[8, 12, 16, 20], 1].max()  # middle longest
    assert (kp[1:5, 0] > kp[5, 0]).all()  # thumb on the radial (+x) side


@pytest.mark.parametrize("finger", list(FINGER_DOF))
def test_flexion_curls_the_tip_towards_the_palm_side(model, finger):
    tip = FINGER_KP[finger] + 3
    z = []
    for angle in (0.0, 0.5, 1.0):
        q = np.zeros(6)
        q[FINGER_DOF[finger]] = angle
        z.append(model.keypoints(q)[tip, 2])
    assert z[1] > z[0] + 0.03 and z[2] > z[1]


def test_thumb_rotation_and_bend_bring_the_thumb_in_front_of_the_palm(model):
    rest, rotated = model.keypoints(), model.keypoints([0, 0, 0, 0, 0, 1.308])
    bent = model.keypoints([0, 0, 0, 0, 0.6, 1.308])
    assert rotated[4, 2] > rest[4, 2] + 0.05  # yaw swings the thumb towards +z
    assert bent[4, 0] < rotated[4, 0] - 0.02  # bending then moves it across the palm (−x)


def test_thumb_can_pinch_the_index(model):
    q = np.zeros((40, 40, 6))
    q[..., 3], q[..., 4] = np.meshgrid(np.linspace(0, 1.47, 40), np.linspace(0, 0.6, 40), indexing="ij")
    q[..., 5] = 0.75
    kp = model.keypoints(q)
    assert np.linalg.norm(kp[..., 4, :] - kp[..., 8, :], axis=-1).min() < 0.01


def test_batched_shapes(model, random_q):
    q = random_q.reshape(4, 4, 6)
    assert model.keypoints(q).shape == (4, 4, 21, 3)
    poses = model.link_poses(q)
    assert set(poses) == set(model.link_names) and poses["index_tip"].shape == (4, 4, 4, 4)
    np.testing.assert_allclose(model.keypoints(q)[1, 2], model.keypoints(q[1, 2]))


# --- surface --------------------------------------------------------------------------------------------------
def _box_coordinates(model, points, q=None):
    """Per link box: the points in that box's centred frame, and its half sizes."""
    poses = model.link_poses(q)
    for link in inspire_params.LINKS:
        if link.box is not None:
            pose = poses[link.name]
            local = (points - pose[:3, 3]) @ pose[:3, :3] - np.array(link.box.center)
            yield link.name, local, np.array(link.box.size) / 2


def _on_a_box_surface(model, points, q=None, tol=1e-9):
    on = np.zeros(len(points), dtype=bool)
    for _, local, half in _box_coordinates(model, points, q):
        inside = (np.abs(local) <= half + tol).all(axis=1)
        on |= inside & (np.abs(np.abs(local) - half) < tol).any(axis=1)
    return on


def test_sample_surface_is_deterministic_and_on_the_surface(model, random_q):
    points = model.sample_surface(4096)
    assert points.shape == (4096, 3)
    np.testing.assert_array_equal(points, model.sample_surface(4096, seed=0))
    assert not np.allclose(points, model.sample_surface(4096, seed=1))
    assert _on_a_box_surface(model, points).all()
    batch = model.sample_surface(500, random_q[:3], seed=3)
    assert batch.shape == (3, 500, 3)
    assert _on_a_box_surface(model, batch[2], random_q[2]).all()


def test_sample_surface_is_area_weighted(model):
    mesh = model.surface_mesh()
    palm = trimesh.creation.box(extents=inspire_params.PALM_SIZE)
    points = model.sample_surface(20000, seed=5)
    half = np.array(inspire_params.PALM_SIZE) / 2
    in_palm = (np.abs(points - [0, half[1], 0]) <= half + 1e-9).all(axis=1)
    share = palm.area / mesh.area  # the palm box's faces (its distal face also touches the finger boxes' bases)
    assert abs(in_palm.mean() - share) < 0.03


def test_surface_mesh(model):
    mesh = model.surface_mesh()
    n_boxes = sum(link.box is not None for link in inspire_params.LINKS)
    assert isinstance(mesh, trimesh.Trimesh) and len(mesh.faces) == 12 * n_boxes
    expected = sum(2 * (a * b + b * c + a * c) for a, b, c in (l.box.size for l in inspire_params.LINKS if l.box))
    assert mesh.area == pytest.approx(expected)
    np.testing.assert_allclose(mesh.bounds[0], [-0.0375, 0.0, -0.015])
    assert _on_a_box_surface(model, mesh.vertices).all()
    bent = model.surface_mesh([1.0, 1.0, 1.0, 1.0, 0.3, 1.0])
    assert bent.area == pytest.approx(expected) and bent.bounds[1, 2] > mesh.bounds[1, 2] + 0.03


# --- taxels ---------------------------------------------------------------------------------------------------
def test_taxel_order_follows_the_layout(model):
    taxels, layout = model.taxels(), model.layout
    assert taxels.positions.shape == taxels.normals.shape == (1062, 3)
    assert taxels.corners.shape == (1062, 4, 3) and taxels.areas.shape == (1062,) and len(taxels.link_names) == 1062
    np.testing.assert_array_equal(taxels.patch_index, layout.patch_index)
    for patch in layout.patches:
        assert set(taxels.link_names[patch.slice]) == {patch.link}
        np.testing.assert_allclose(taxels.areas[patch.slice], patch.pitch[0] * patch.pitch[1])


def test_taxel_steps_follow_storage_order(model):
    positions, layout = model.taxels().positions, model.layout
    pad, palm = layout.patch("index_pad"), layout.patch("palm")
    p = positions[pad.slice]
    np.testing.assert_allclose(p[1] - p[0], [pad.pitch[1], 0, 0], atol=1e-12)  # row major: next column, +x
    np.testing.assert_allclose(p[pad.cols] - p[0], [0, -pad.pitch[0], 0], atol=1e-12)  # next row, −y
    p = positions[palm.slice]
    np.testing.assert_allclose(p[1] - p[0], [0, -palm.pitch[0], 0], atol=1e-12)  # column major: next row
    np.testing.assert_allclose(p[palm.rows] - p[0], [palm.pitch[1], 0, 0], atol=1e-12)


def test_taxels_lie_on_their_link_faces_with_outward_normals(model, random_q):
    for q in (None, random_q[0]):
        taxels = model.taxels(q)
        np.testing.assert_allclose(np.linalg.norm(taxels.normals, axis=-1), 1.0)
        assert _on_a_box_surface(model, taxels.positions, q).all()
        assert _on_a_box_surface(model, taxels.corners.reshape(-1, 3), q).all()
        outside = taxels.positions + 1e-4 * taxels.normals  # a step along the normal leaves the taxel's own box
        boxes = {name: (local, half) for name, local, half in _box_coordinates(model, outside, q)}
        for i, link in enumerate(taxels.link_names):
            local, half = boxes[link]
            assert (np.abs(local[i]) > half).any()


def test_open_hand_taxel_normals(model):
    taxels, layout = model.taxels(), model.layout
    for patch in layout.patches:
        normals = taxels.normals[patch.slice]
        if patch.finger == "thumb" and patch.face == "palmar":
            assert (normals[:, 2] > 0.5).all()  # the thumb pad faces the fingers, tilted palmar
        elif patch.finger == "thumb":
            assert (normals[:, :2] > 0.5).all() and (np.abs(normals[:, 2]) < 1e-12).all()  # radial-distal, in plane
        elif patch.face == "palmar":  # the intermediate joints sit at −0.04545 rad at q = 0: tilt ≤ 2.6°
            assert (normals[:, 2] > 0.998).all()
        else:  # fingertip end caps face distally
            assert (normals[:, 1] > 0.998).all()
    np.testing.assert_allclose(taxels.normals[layout.patch_slices["palm"]], [[0, 0, 1]] * 112, atol=1e-12)
    np.testing.assert_allclose(taxels.normals[layout.patch_slices["ring_pad"]], [[0, 0, 1]] * 80, atol=1e-12)


def test_taxel_corners_are_counter_clockwise_rectangles(model, random_q):
    taxels = model.taxels(random_q[:2])
    c = taxels.corners
    np.testing.assert_allclose(c.mean(axis=-2), taxels.positions, atol=1e-12)
    cross = np.cross(c[..., 1, :] - c[..., 0, :], c[..., 3, :] - c[..., 0, :])
    np.testing.assert_allclose(cross, taxels.areas[:, None] * taxels.normals, atol=1e-12)
    np.testing.assert_allclose(np.einsum("...i,...i", c[..., 1, :] - c[..., 0, :], c[..., 3, :] - c[..., 0, :]), 0,
                               atol=1e-15)


def test_taxels_move_rigidly_and_batch_consistently(model, random_q):
    batch = model.taxels(random_q.reshape(2, 8, 6))
    assert batch.positions.shape == (2, 8, 1062, 3) and batch.corners.shape == (2, 8, 1062, 4, 3)
    single = model.taxels(random_q[11])
    np.testing.assert_allclose(batch.positions[1, 3], single.positions, atol=1e-12)
    np.testing.assert_allclose(batch.normals[1, 3], single.normals, atol=1e-12)
    np.testing.assert_allclose(batch.corners[1, 3], single.corners, atol=1e-12)
    poses = model.link_poses(random_q)
    rest, rest_poses = model.taxels(), model.link_poses()
    for patch in model.layout.patches:
        local_rest = (rest.positions[patch.slice] - rest_poses[patch.link][:3, 3]) @ rest_poses[patch.link][:3, :3]
        for i in (0, 7):
            pose = poses[patch.link][i]
            local = (model.taxels(random_q[i]).positions[patch.slice] - pose[:3, 3]) @ pose[:3, :3]
            np.testing.assert_allclose(local, local_rest, atol=1e-12)


def test_a_grid_that_does_not_fit_its_face_is_rejected():
    with open(cfg_file(LAYOUT_FILE)) as f:
        data = yaml.safe_load(f)
    bad = copy.deepcopy(data)
    bad["patches"][1]["pitch"] = [0.004, 0.0016]  # 12 rows × 4 mm on a 37 mm pinky tip link
    with pytest.raises(ValueError, match=r"pinky_nail.*'rows'.*pinky_intermediate"):
        InspireHandModel(layout=parse_inspire_layout(bad))


# --- DexPilot -------------------------------------------------------------------------------------------------
def test_dexpilot_builds_and_retargets_within_limits(model, random_q):
    from dex_retargeting.retargeting_config import RetargetingConfig

    config = {
        "type": "DexPilot",
        "urdf_path": str(URDF_PATH),
        "target_joint_names": list(model.dof_joint_names),
        "wrist_link_name": "hand_base",
        "finger_tip_link_names": list(model.tip_link_names),
        "scaling_factor": 1.0,
        "low_pass_alpha": 1.0,
    }
    retargeting = RetargetingConfig.from_dict(config).build()
    assert set(retargeting.joint_names) == set(model.joint_names)
    indices = retargeting.optimizer.target_link_human_indices
    for q in random_q[:4]:
        kp = model.keypoints(q)
        qpos = dict(zip(retargeting.joint_names, retargeting.retarget(kp[indices[1]] - kp[indices[0]])))
        q6 = np.array([qpos[name] for name in model.dof_joint_names])
        assert np.isfinite(q6).all()  # dex-retargeting bounds its optimiser by the limits ± 1e-3 rad
        assert (q6 >= model.q_limits[:, 0] - 1.001e-3).all() and (q6 <= model.q_limits[:, 1] + 1.001e-3).all()
        assert (0 <= model.q_to_raw(q6)).all() and (model.q_to_raw(q6) <= 1000).all()
        np.testing.assert_allclose([qpos[name] for name in model.joint_names], model.full_joint_positions(q6),
                                   atol=1e-9)
