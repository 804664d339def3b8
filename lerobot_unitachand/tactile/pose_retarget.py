"""Per-frame pose retargeting: 21 keypoints -> canonical-hand pose θ (paper §3.1, A.1).

The paper optimises θ per frame with Adam on the keypoint error. We minimise the same error but start from a
closed-form solution: the root rotation aligns the palm's five keypoints (Kabsch), then each bone takes the
smallest rotation that turns its rest direction (as carried by its parent) onto the observed direction.
That solution is exact when bone lengths match; a few damped Gauss-Newton (Levenberg-Marquardt) steps then
absorb length differences. LM replaces Adam because it converges in 2-3 steps, so one stream runs well
above 40 frames/s on a CPU (the Jacobian comes from one batched forward pass of 49 poses). Streams are
warm-started: when the previous frame's θ fits the new keypoints better than the closed form, LM starts
from it. Every step is accepted only if it lowers the error, so refinement never makes the fit worse.
"""

import numpy as np
import torch

from lerobot_unitachand.hand.base import FINGER_JOINTS, FINGERS, OPENPOSE_FROM_MANO, HandModel
from lerobot_unitachand.hand.lbs import MANO_PARENTS, axis_angle_to_matrix, kinematic_chain
from lerobot_unitachand.hand.rotations import axis_angle, kabsch, swing
from lerobot_unitachand.utils.threads import single_threaded

PALM_KEYPOINTS = (0, 5, 9, 13, 17)  # wrist and the four finger MCPs


class KeypointModel:
    """Keypoints of ``hand`` at fixed shape β as a cheap function of θ (skeleton + 5 tip vertices only)."""

    def __init__(self, hand: HandModel, betas=None):
        betas = torch.zeros(1, 10) if betas is None else torch.as_tensor(betas, dtype=torch.float32).reshape(1, 10)
        with torch.no_grad():
            vertices, joints = hand.shaped_rest(betas)
        self.joints = joints[0]  # (16,3)
        tips = list(hand.tip_vertex_ids)
        self.tip_rest = vertices[0, tips]  # (5,3)
        self.tip_weights = hand.weights[tips]  # (5,16)
        self.rest = self(torch.zeros(1, 48))[0].detach().numpy()  # (21,3) rest keypoints

    def __call__(self, thetas: torch.Tensor) -> torch.Tensor:
        batch = thetas.shape[0]
        rot = axis_angle_to_matrix(thetas.reshape(batch, 16, 3))
        global_rot, posed = kinematic_chain(rot, self.joints.expand(batch, 16, 3), MANO_PARENTS)
        local = self.tip_rest[None, None] - self.joints[None, :, None]  # (1,16,5,3)
        moved = (global_rot[:, :, None] @ local[..., None])[..., 0] + posed[:, :, None]  # (B,16,5,3)
        tips = torch.einsum("tj,bjtk->btk", self.tip_weights, moved)
        return torch.cat([posed, tips], 1)[:, list(OPENPOSE_FROM_MANO)]


def closed_form_pose(model: KeypointModel, keypoints: np.ndarray) -> np.ndarray:
    """θ (48,) aligning the model's bones with the directions of ``keypoints`` (21,3)."""
    rest = model.rest
    theta = np.zeros((16, 3))
    root = kabsch(rest[list(PALM_KEYPOINTS)], keypoints[list(PALM_KEYPOINTS)])
    theta[0] = axis_angle(root)
    for k, finger in enumerate(FINGERS):
        kp = [1 + 4 * k + i for i in range(4)]  # base joint .. tip in OpenPose order
        parent_global = root
        for n, joint in enumerate(FINGER_JOINTS[finger]):
            rest_dir = parent_global @ (rest[kp[n + 1]] - rest[kp[n]])
            target_dir = keypoints[kp[n + 1]] - keypoints[kp[n]]
            global_rot = swing(rest_dir, target_dir) @ parent_global
            theta[joint] = axis_angle(parent_global.T @ global_rot)
            parent_global = global_rot
    return theta.ravel()


class PoseRetargeter:
    """Stream retargeter: ``retarget(keypoints (21,3)) -> θ (48,)``, warm-started across frames."""

    def __init__(self, hand: HandModel, betas=None, steps: int = 3, damping: float = 1e-4, delta: float = 1e-3):
        self.model = KeypointModel(hand, betas)
        self.steps, self.damping, self.delta = steps, damping, delta
        self.previous: np.ndarray | None = None

    def _keypoints(self, thetas: np.ndarray) -> np.ndarray:
        with torch.no_grad(), single_threaded():
            return self.model(torch.as_tensor(thetas, dtype=torch.float32)).double().numpy()

    def error(self, theta: np.ndarray, keypoints: np.ndarray) -> float:
        """Mean keypoint distance (m) of pose θ to ``keypoints``."""
        return float(np.linalg.norm(self._keypoints(theta[None])[0] - keypoints, axis=1).mean())

    def retarget(self, keypoints) -> np.ndarray:
        keypoints = np.asarray(keypoints, dtype=np.float64)
        if keypoints.shape != (21, 3) or not np.isfinite(keypoints).all():
            raise ValueError(f"keypoints: expected a finite (21, 3) array in the hand frame, got shape {keypoints.shape}")
        candidates = np.stack([closed_form_pose(self.model, keypoints)] + ([self.previous] if self.previous is not None else []))
        residuals = self._keypoints(candidates) - keypoints
        cost = (residuals**2).sum((1, 2))
        theta, cost = candidates[cost.argmin()], cost.min()
        eye = np.eye(48)
        for _ in range(self.steps):
            probe = self._keypoints(np.concatenate([theta[None], theta + self.delta * eye]))
            residual = (probe[0] - keypoints).ravel()
            jacobian = (probe[1:] - probe[0]).reshape(48, -1).T / self.delta  # (63, 48)
            step = np.linalg.solve(jacobian.T @ jacobian + self.damping * eye, -jacobian.T @ residual)
            trial = theta + step
            trial_cost = float(((self._keypoints(trial[None])[0] - keypoints) ** 2).sum())
            if trial_cost >= cost:
                break
            theta, cost = trial, trial_cost
        self.previous = theta
        return theta.copy()

    def reset(self) -> None:
        self.previous = None
