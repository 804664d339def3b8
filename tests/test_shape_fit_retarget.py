"""Shape fit β* (CLI) and per-frame pose retargeting."""

import json

import numpy as np
import pytest
import torch

from lerobot_unitachand.cli.main import main
from lerobot_unitachand.hand import load_hand
from lerobot_unitachand.kinematics.inspire import InspireHandModel
from lerobot_unitachand.tactile.pose_retarget import KeypointModel, PoseRetargeter
from lerobot_unitachand.tactile.shape_fit import load_shape_fit


def _random_pose(rng):
    theta = np.zeros((16, 3))
    theta[0] = rng.normal(0, 0.4, 3)
    theta[1:, 0] = rng.uniform(0, 1.2, 15)  # flexion
    theta[1:, 1:] = rng.normal(0, 0.1, (15, 2))
    return theta.ravel()


def test_retargeting_recovers_known_poses_of_the_same_hand():
    hand = load_hand()
    retargeter = PoseRetargeter(hand)
    rng = np.random.default_rng(0)
    for _ in range(5):
        theta = _random_pose(rng)
        keypoints = retargeter.model(torch.tensor(theta, dtype=torch.float32)[None])[0].numpy()
        retargeter.reset()
        assert retargeter.error(retargeter.retarget(keypoints), keypoints) < 1e-4  # < 0.1 mm


def test_retargeting_other_proportions_is_refined_and_warm_started():
    hand = load_hand()
    source = KeypointModel(hand, np.array([0.5, 1, -1, 0.5, 0.5, -0.5, 0.5, 0.5, 0, 0]))
    retargeter = PoseRetargeter(hand)
    rng = np.random.default_rng(1)
    theta = _random_pose(rng)
    keypoints = source(torch.tensor(theta, dtype=torch.float32)[None])[0].numpy()
    from lerobot_unitachand.tactile.pose_retarget import closed_form_pose

    closed = retargeter.error(closed_form_pose(retargeter.model, keypoints), keypoints)
    refined = retargeter.error(retargeter.retarget(keypoints), keypoints)
    assert refined < closed  # LM absorbs the bone-length differences
    # warm start: the next, nearly identical frame starts from the previous solution
    again = retargeter.retarget(keypoints + 1e-5)
    assert retargeter.error(again, keypoints) <= refined + 1e-5


def test_retargeting_rejects_bad_keypoints():
    with pytest.raises(ValueError, match=r"keypoints: expected a finite \(21, 3\) array"):
        PoseRetargeter(load_hand()).retarget(np.zeros((20, 3)))


def test_fit_shape_cli_reduces_both_errors(tmp_path, capsys):
    out = tmp_path / "fit.json"
    assert main(["fit-shape", "--steps", "150", "--points", "512", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "Chamfer distance" in printed and "keypoint error" in printed
    fit = json.loads(out.read_text())
    assert fit["chamfer_after_mm"] < fit["chamfer_before_mm"]
    assert fit["keypoint_after_mm"] < fit["keypoint_before_mm"]
    assert len(fit["betas"]) == 10 and fit["steps"] == 150


def test_shipped_shape_fit_is_the_paper_recipe_and_fits():
    fit = load_shape_fit(hand_id="openhand-v1")
    assert fit.steps == 10000 and fit.points == 4096
    assert fit.chamfer_after_mm < fit.chamfer_before_mm and fit.keypoint_after_mm < fit.keypoint_before_mm
    # the fitted hand in its reference pose sits on the robot: keypoints within a couple of centimetres
    hand, robot = load_hand(), InspireHandModel()
    out = hand.forward(torch.tensor(fit.betas)[None], torch.tensor(fit.theta_ref)[None])
    err = np.linalg.norm(out.keypoints[0].numpy() - robot.keypoints(np.asarray(fit.q_ref)), axis=1)
    assert err.mean() < 0.02


def test_shape_fit_for_another_hand_is_refused():
    with pytest.raises(ValueError, match="was made for hand 'openhand-v1', not 'mano-x'"):
        load_shape_fit(hand_id="mano-x")
