"""Sample frames: the same object pressed onto the same anatomical spot of both open hands.

Each scenario places a shape above a keypoint-defined spot of the human hand (flat, θ = 0) and of the
Inspire hand (open, q = 0) and pushes it palm-wards until the contact force reaches ``force`` newtons, so
the two domains' readings come from one interaction. Used by ``unitachand render`` and as quick fixtures;
the full simulator (grasps, trajectories) builds on the same hands and contact model.
"""

from dataclasses import dataclass

import numpy as np

from lerobot_unitachand.sim import sdf
from lerobot_unitachand.sim.contact import load
from lerobot_unitachand.sim.hands import HumanHand, RobotHand
from lerobot_unitachand.tactile.canonical import TactileProjector


@dataclass(frozen=True)
class PressScenario:
    name: str
    shape: object  # an sdf shape (``sdf(points) -> (d, n)``)
    stiffness: float  # N/m
    spot: tuple[int, ...]  # keypoints whose mean is the target spot
    axis_x: bool = False  # rotate the shape so its z axis runs along the hand's x (a bar across the fingers)
    force: float = 8.0  # N


SCENARIOS = (
    PressScenario("ball on the palm", sdf.Sphere(0.035), 3000.0, (0, 9, 9)),
    PressScenario("bar across the fingers", sdf.Cylinder(0.012, 0.12, 0.003), 50000.0, (5, 6, 9, 10, 13, 14, 17, 18), axis_x=True),
    PressScenario("soft ball on the index fingertip", sdf.Sphere(0.02), 600.0, (7, 8), force=4.0),
)


def _pose(spot: np.ndarray, height: float, axis_x: bool) -> np.ndarray:
    pose = np.eye(4)
    if axis_x:
        pose[:3, :3] = np.array([[0, 0, 1], [0, 1, 0], [-1, 0, 0]], dtype=float)  # shape z -> hand x
    pose[:3, 3] = spot + np.array([0, 0, height])
    return pose


def _press(hand, skin, spot, scenario: PressScenario, iterations: int = 30) -> np.ndarray:
    """Lower the shape onto ``spot`` until the normal load is ``scenario.force``; returns per-sensor pressure."""
    lo, hi = -0.05, 0.12  # heights of the shape's centre above the spot: deep contact .. none
    for _ in range(iterations):
        mid = (lo + hi) / 2
        point_pressure, _ = hand.pressure(skin, scenario.shape, _pose(spot, mid, scenario.axis_x), scenario.stiffness)
        lo, hi = (mid, hi) if load(point_pressure, skin.areas)[0] > scenario.force else (lo, mid)
    return hand.pressure(skin, scenario.shape, _pose(spot, hi, scenario.axis_x), scenario.stiffness)[1][0]


def press_frames(projector: TactileProjector, scenarios=SCENARIOS, seed: int = 0) -> dict[str, np.ndarray]:
    """Raw glove (K,137) and Inspire (K,1062) frames plus the poses used (human θ, robot q)."""
    human, robot = HumanHand(projector, glove_seed=seed), RobotHand(projector, device_seed=seed)
    rng = np.random.default_rng(seed)
    betas, theta, q = np.zeros(10), np.zeros(48), np.zeros(6)
    human_skin, robot_skin = human.skin(betas, theta), robot.skin(q)
    human_kp = projector.hand.forward().keypoints[0].numpy()
    robot_kp = projector.robot.keypoints(q)
    glove, taxels = [], []
    for s in scenarios:
        glove.append(human.device.read(_press(human, human_skin, human_kp[list(s.spot)].mean(0), s), rng))
        taxels.append(robot.device.read(_press(robot, robot_skin, robot_kp[list(s.spot)].mean(0), s), rng))
    k = len(scenarios)
    return {"names": np.array([s.name for s in scenarios]), "glove_raw": np.array(glove), "inspire_raw": np.array(taxels),
            "hand_betas": np.zeros((k, 10)), "hand_theta": np.zeros((k, 48)), "inspire_q": np.zeros((k, 6))}
