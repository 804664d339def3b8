"""One-time fit of the canonical hand's shape β* to the Inspire hand (paper §3.1, A.1).

Loss: Chamfer distance between 4096 points on each surface plus a 21-keypoint term whose weight decays as
w(t) = max(0, 1 - t/2500), minimised over β with Adam for 10000 steps, both hands in a static reference
pose: the Inspire fully open (q = 0) and the canonical hand in the pose that retargets the Inspire's
reference keypoints (fixed during the fit). Points on the canonical hand are fixed barycentric samples of
its faces, so they move differentiably with β; nearest neighbours come from KD-trees each step (the
gradient of the Chamfer term only needs the matched pairs).

The result (β*, the reference pose, before/after errors) ships as ``datasets_cfg/shape_fit_inspire.json``;
``unitachand fit-shape`` reproduces it.
"""

import json
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import torch
from scipy.spatial import cKDTree
from tqdm import tqdm

from lerobot_unitachand.hand.base import HandModel
from lerobot_unitachand.paths import cfg_file
from lerobot_unitachand.tactile.pose_retarget import PoseRetargeter

DEFAULT_SHAPE_FIT = "shape_fit_inspire.json"
KEYPOINT_DECAY_STEPS = 2500


@dataclass
class ShapeFit:
    hand_id: str
    robot: str
    betas: list[float]
    theta_ref: list[float]  # canonical pose matching the robot's reference pose (with β*)
    q_ref: list[float]  # robot reference joint positions (rad)
    chamfer_before_mm: float
    chamfer_after_mm: float
    keypoint_before_mm: float
    keypoint_after_mm: float
    steps: int
    points: int
    seed: int

    def save(self, path: str | Path) -> Path:
        path = Path(path)
        path.write_text(json.dumps(asdict(self), indent=2) + "\n")
        return path

    def summary(self) -> str:
        return (f"Chamfer distance {self.chamfer_before_mm:.2f} mm -> {self.chamfer_after_mm:.2f} mm; "
                f"keypoint error {self.keypoint_before_mm:.2f} mm -> {self.keypoint_after_mm:.2f} mm "
                f"({self.steps} Adam steps, {self.points} points per surface)")


def load_shape_fit(path: str | Path | None = None, hand_id: str | None = None) -> ShapeFit:
    path = Path(path) if path else cfg_file(DEFAULT_SHAPE_FIT)
    data = json.loads(Path(path).read_text())
    missing = [k for k in ShapeFit.__dataclass_fields__ if k not in data]
    if missing:
        raise ValueError(f"shape fit {path}: missing fields {missing}")
    fit = ShapeFit(**{k: data[k] for k in ShapeFit.__dataclass_fields__})
    if len(fit.betas) != 10 or len(fit.theta_ref) != 48:
        raise ValueError(f"shape fit {path}: betas must have 10 values and theta_ref 48, got {len(fit.betas)} and {len(fit.theta_ref)}")
    if hand_id is not None and fit.hand_id != hand_id:
        raise ValueError(f"shape fit {path} was made for hand {fit.hand_id!r}, not {hand_id!r}: run `unitachand fit-shape`")
    return fit


def surface_samples(hand: HandModel, n: int, seed: int) -> tuple[torch.Tensor, torch.Tensor]:
    """Area-weighted (face ids, barycentric coordinates) on the rest template; fixed during the fit."""
    rng = np.random.default_rng(seed)
    with torch.no_grad():
        v = hand.shaped_rest(torch.zeros(1, 10))[0][0].numpy()
    tri = v[hand.faces]
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    faces = rng.choice(len(area), size=n, p=area / area.sum())
    r1, r2 = rng.random(n), rng.random(n)
    s = np.sqrt(r1)
    bary = np.stack([1 - s, s * (1 - r2), s * r2], 1)
    return torch.as_tensor(hand.faces[faces]), torch.as_tensor(bary, dtype=torch.float32)


def _chamfer(points: torch.Tensor, target: torch.Tensor, target_tree: cKDTree) -> torch.Tensor:
    """Symmetric Chamfer (mean squared nearest-neighbour distance both ways), m²."""
    detached = points.detach().numpy()
    _, to_target = target_tree.query(detached)
    _, to_points = cKDTree(detached).query(target.numpy())
    return ((points - target[to_target]) ** 2).sum(1).mean() + ((points[to_points] - target) ** 2).sum(1).mean()


def _mean_distance_mm(points: np.ndarray, target: np.ndarray) -> float:
    """Chamfer as a length: mean of both directed mean nearest-neighbour distances, in mm."""
    a = cKDTree(target).query(points)[0].mean()
    b = cKDTree(points).query(target)[0].mean()
    return float((a + b) / 2 * 1000)


def fit_shape(hand: HandModel, robot, steps: int = 10000, n_points: int = 4096, seed: int = 0, lr: float = 0.05,
              progress: bool = True) -> ShapeFit:
    """Fit β of ``hand`` to ``robot`` (an :class:`InspireHandModel`) at the robot's open pose."""
    if steps < 1 or n_points < 16:
        raise ValueError(f"fit_shape: steps must be >= 1 and n_points >= 16, got {steps} and {n_points}")
    q_ref = np.zeros(6)
    robot_points = torch.as_tensor(robot.sample_surface(n_points, q_ref, seed=seed), dtype=torch.float32)
    robot_keypoints = torch.as_tensor(robot.keypoints(q_ref), dtype=torch.float32)
    theta_ref = torch.as_tensor(PoseRetargeter(hand).retarget(robot_keypoints.numpy()), dtype=torch.float32)[None]
    face_ids, bary = surface_samples(hand, n_points, seed)
    tree = cKDTree(robot_points.numpy())

    def evaluate(betas):
        out = hand.forward(betas, theta_ref)
        points = (out.vertices[0][face_ids] * bary[..., None]).sum(1)
        return points, out.keypoints[0]

    def report(betas):
        with torch.no_grad():
            points, keypoints = evaluate(betas)
        kp_mm = float((keypoints - robot_keypoints).norm(dim=1).mean() * 1000)
        return _mean_distance_mm(points.numpy(), robot_points.numpy()), kp_mm

    betas = torch.zeros(1, 10, requires_grad=True)
    chamfer_before, keypoint_before = report(betas)
    optimiser = torch.optim.Adam([betas], lr=lr)
    for step in tqdm(range(steps), desc="fit-shape", disable=not progress, mininterval=1.0):
        optimiser.zero_grad()
        points, keypoints = evaluate(betas)
        weight = max(0.0, 1.0 - step / KEYPOINT_DECAY_STEPS)
        loss = _chamfer(points, robot_points, tree) + weight * ((keypoints - robot_keypoints) ** 2).sum(1).mean()
        loss.backward()
        optimiser.step()
    betas = betas.detach()
    chamfer_after, keypoint_after = report(betas)
    theta_fit = PoseRetargeter(hand, betas[0].numpy()).retarget(robot_keypoints.numpy())
    return ShapeFit(hand.hand_id, "inspire_rh56dftp", [round(float(b), 6) for b in betas[0]], [round(float(t), 6) for t in theta_fit],
                    q_ref.tolist(), round(chamfer_before, 3), round(chamfer_after, 3), round(keypoint_before, 3), round(keypoint_after, 3),
                    steps, n_points, seed)
