"""Feature keys, configuration checks, calibration, safety clamps and the sim camera: no devices needed."""

import numpy as np
import pytest

from lerobot_robot_unitachand import (RealManInspire, RealManInspireConfig, UnitachandGlove, UnitachandGloveConfig,
                                      UnitachandHuman, UnitachandHumanConfig, UnitachandPaired, UnitachandPairedConfig,
                                      UnitachandSimCamera, UnitachandSimCameraConfig, names)
from lerobot_robot_unitachand.calibration import WristCalibration
from lerobot_robot_unitachand.safety import ArmLimits, unwrap_angles
from lerobot_robot_unitachand.sim_camera import frame_index
from lerobot_unitachand.datasets.convert import default_name_map
from lerobot_unitachand.kinematics.realman import AlgoKinematics, arm_model
from lerobot_unitachand.tactile.canonical import get_projector


def test_keys_are_the_converters_and_all_end_in_pos():
    name_map = default_name_map("paired", get_projector())
    assert name_map == {"observation.glove.raw": names.GLOVE, "observation.glove.keypoints": names.MOCAP,
                        "observation.glove.wrist_pose": names.WRIST, "observation.inspire.raw": names.taxels(),
                        "observation.inspire.joints": names.HAND}
    keys = names.arm_joints(7) + names.EEF + names.HAND + names.FORCE + names.taxels() + names.HUMAN
    assert len(keys) == len(set(keys)) == 7 + 6 + 6 + 6 + 1062 + 137 + 63 + 7
    assert all(k.endswith(".pos") for k in keys)  # lerobot-rollout keeps .pos/.vel keys only
    assert names.GLOVE[0] == "glove.p000.pos" and names.taxels()[0] == "tactile.pinky_tip_r0_c0.pos"


@pytest.mark.parametrize("action_space, model, n_arm",
                         [("eef", "RM65", 6), ("joints", "RM65", 6), ("joints", "RM75", 7)])
def test_robot_teleop_and_human_share_the_action_keys(action_space, model, n_arm, tmp_path):
    """(The hand-only action space of unitachand_paired: test_observation_features.)"""
    home = [0.0] * arm_model(model).dof
    robot = RealManInspire(RealManInspireConfig(action_space=action_space, arm_model=model, home_joints_deg=home))
    teleop = UnitachandGlove(UnitachandGloveConfig(action_space=action_space, arm_model=model, home_joints_deg=home,
                                                   calibration_dir=tmp_path))
    human = UnitachandHuman(UnitachandHumanConfig(action_space=action_space, arm_model=model, home_joints_deg=home))
    keys = list(robot.action_features)
    assert keys == list(teleop.action_features) == list(human.action_features)
    assert len(keys) == n_arm + 6 and keys[-6:] == names.HAND
    assert keys[0] == ("eef.x.pos" if action_space == "eef" else "arm.j1.pos")


def test_observation_features():
    cams = {"front": UnitachandSimCameraConfig(width=64, height=48)}
    robot = RealManInspire(RealManInspireConfig(cameras=cams))
    scalars = [k for k, v in robot.observation_features.items() if v is float]
    assert scalars == names.arm_joints(6) + names.EEF + names.HAND + names.FORCE + names.taxels()
    assert robot.observation_features["front"] == (48, 64, 3) and robot.cameras and not robot.is_connected
    paired = UnitachandPaired(UnitachandPairedConfig())
    assert list(paired.observation_features) == names.HAND + names.taxels() + names.HUMAN  # the paired schema's
    assert list(paired.action_features) == names.HAND
    human = UnitachandHuman(UnitachandHumanConfig(cameras=cams))
    assert list(human.observation_features) == names.EEF + names.HAND + names.HUMAN + ["front"]


@pytest.mark.parametrize("field, value, match", [
    ("action_space", "cartesian", "action_space: expected one of"),
    ("home_joints_deg", [0.0] * 5, "home_joints_deg: expected 6 angles"),
])
def test_bad_configuration_names_the_field(field, value, match):
    for config in (RealManInspireConfig, UnitachandGloveConfig, UnitachandHumanConfig):
        with pytest.raises(ValueError, match=match):
            config(**{field: value})
    with pytest.raises(ValueError, match="hand only: unitachand_paired"):
        RealManInspireConfig(action_space="hand")


def _pose(xyz, rotvec=(0, 0, 0)):
    from scipy.spatial.transform import Rotation

    out = np.eye(4)
    out[:3, :3] = Rotation.from_rotvec(rotvec).as_matrix()
    out[:3, 3] = xyz
    return out


def test_calibration_maps_wrist_motion_onto_the_flange(tmp_path):
    flange = np.array([0.3, 0.0, 0.3, np.pi, 0.0, 0.0])
    calibration = WristCalibration.at(_pose([0.4, 0.0, 0.3]), flange, [0, 0, 90], scale=0.5)
    np.testing.assert_allclose(calibration.flange_target(_pose([0.4, 0.0, 0.3])), flange, atol=1e-9)
    moved = calibration.flange_target(_pose([0.5, 0.0, 0.3]))  # +10 cm along world x = base y (rotated 90°)
    np.testing.assert_allclose(moved[:3], [0.3, 0.05, 0.3], atol=1e-9)
    turned = calibration.flange_target(_pose([0.4, 0.0, 0.3], [0, 0, 0.2]))  # about world z = base z
    from lerobot_unitachand.kinematics.realman import pose_to_matrix

    relative = pose_to_matrix(turned)[:3, :3] @ pose_to_matrix(flange)[:3, :3].T
    np.testing.assert_allclose(relative, _pose([0, 0, 0], [0, 0, 0.2])[:3, :3], atol=1e-9)

    path = tmp_path / "g.json"
    calibration.save(path)
    assert WristCalibration.load(path) == calibration
    path.write_text('{"homing_offset": 3}')
    with pytest.raises(ValueError, match="not a unitachand_glove calibration"):
        WristCalibration.load(path)


def test_unwrap_keeps_euler_angles_continuous():
    np.testing.assert_allclose(unwrap_angles(np.array([-3.1, 0.0, 0.1]), np.array([3.1, 0.0, 0.0])),
                               [2 * np.pi - 3.1, 0.0, 0.1])


@pytest.fixture(scope="module")
def limits():
    return ArmLimits(arm_model("RM65"), AlgoKinematics("RM65"), margin_deg=2.0, workspace_min=[-0.5, -0.5, 0.1],
                     workspace_max=[0.5, 0.5, 0.35], max_step_deg=2.0)


def test_targets_are_stepped_clamped_and_boxed(limits):
    home = np.radians([0.0, -30.0, -60.0, 0.0, -90.0, 0.0])
    far = limits.step(home + 1.0, home)
    np.testing.assert_allclose(far - home, np.radians(2.0))  # one step from the measured joints
    edge = np.radians([177.5, 0, 0, 0, 0, 0])
    assert limits.step(edge + 0.1, edge)[0] == pytest.approx(np.radians(176.0))  # limit 178° minus the margin
    pose = limits.kinematics.fk(home)
    out_of_box = np.concatenate([[pose[0], pose[1], 2.0], pose[3:]])
    q = home
    for _ in range(100):  # walk towards the clamped target, one step per tick
        q = limits.from_pose(out_of_box, q, q)
    assert limits.kinematics.fk(q)[2] == pytest.approx(0.35, abs=1e-4)  # home is at 0.318 m


def test_unreachable_or_out_of_box_targets_hold_the_previous(limits, caplog):
    home = np.radians([0.0, -30.0, -60.0, 0.0, -90.0, 0.0])
    unreachable = np.array([3.0, 0.0, 0.3, np.pi, 0.0, 0.0])  # clamped to x = 0.5: still out of reach
    np.testing.assert_allclose(limits.from_pose(unreachable, home, home), home)
    pose = limits.kinematics.fk(home)
    edge = limits.kinematics.ik(np.concatenate([pose[:2], [0.1005], pose[3:]]), home)  # flange 0.5 mm above the box
    lower = edge + np.radians([0, -10, 0, 0, 0, 0])
    assert limits.kinematics.fk(limits.step(lower, edge))[2] < 0.1
    np.testing.assert_allclose(limits.from_joints(lower, edge, edge), edge)  # the flange would leave the box
    assert limits.rejected == 2 and "arm target refused" in caplog.text


def test_sim_camera_paces_numbered_frames():
    camera = UnitachandSimCamera(UnitachandSimCameraConfig(width=64, height=48, fps=100))
    camera.connect()
    try:
        first = frame_index(camera.async_read())
        assert frame_index(camera.async_read()) > first and camera.read_latest().shape == (48, 64, 3)
        assert camera.read().dtype == np.uint8
    finally:
        camera.disconnect()
    assert not camera.is_connected
