"""Our numpy DH forward kinematics against the SDK's offline Algo, and Algo's IK round trip."""

import numpy as np
import pytest

from lerobot_unitachand.kinematics.realman import AlgoKinematics, arm_model, dh_fk, matrix_to_pose, pose_to_matrix


def _random_joints(model, n, seed=0):
    low, high = model.limits_rad
    return np.random.default_rng(seed).uniform(0.8 * low, 0.8 * high, (n, model.dof))


@pytest.mark.parametrize("name", ["RM65", "RM75"])
def test_dh_fk_matches_algo(name):
    model, algo = arm_model(name), AlgoKinematics(name)
    for q in _random_joints(model, 50):
        pose = algo.fk(q)
        transform = dh_fk(model, q)
        np.testing.assert_allclose(transform[:3, 3], pose[:3], atol=2e-6)  # Algo computes in float32
        np.testing.assert_allclose(transform[:3, :3], pose_to_matrix(pose)[:3, :3], atol=2e-6)


def test_flange_height_at_zero():
    for name in ("RM65", "RM75"):
        model = arm_model(name)
        np.testing.assert_allclose(dh_fk(model, np.zeros(model.dof))[:3, 3], [0, 0, 0.8505], atol=1e-12)


@pytest.mark.parametrize("name", ["RM65", "RM75"])
def test_ik_round_trip(name):
    model, algo = arm_model(name), AlgoKinematics(name)
    for q in _random_joints(model, 20, seed=1):
        pose = algo.fk(q)
        solution = algo.ik(pose, q + 0.05)
        np.testing.assert_allclose(matrix_to_pose(dh_fk(model, solution))[:3], pose[:3], atol=1e-4)


def test_algo_global_state_does_not_leak_between_models():
    rm65, rm75 = AlgoKinematics("RM65"), AlgoKinematics("RM75")  # constructing RM75 re-initialises the library
    q = np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    np.testing.assert_allclose(rm65.fk(q)[:3], dh_fk(arm_model("RM65"), q)[:3, 3], atol=2e-6)
    rm75.fk(np.zeros(7))
    np.testing.assert_allclose(rm65.fk(q)[:3], dh_fk(arm_model("RM65"), q)[:3, 3], atol=2e-6)


def test_bad_input():
    with pytest.raises(ValueError, match="model"):
        arm_model("RM99")
    with pytest.raises(ValueError, match="q_rad"):
        dh_fk(arm_model("RM65"), np.zeros(7))
    with pytest.raises(ValueError, match="inverse kinematics"):
        AlgoKinematics("RM65").ik([3.0, 0, 0, 0, 0, 0], np.zeros(6))
