"""DexPilot retargeting of human hand keypoints onto our Inspire model (dex-retargeting, MIT).

Used by the simulator (paired data: the robot follows the human as in the paper's teleoperation) and by the
glove teleoperator. Keypoints are the 21 OpenPose points in the hand frame of docs/architecture.md, which
is also the frame of our URDF's ``hand_base``; DexPilot matches the wrist->tip and tip->tip vectors, scaled
by ``scaling`` (the Inspire is larger than a human hand).
"""

import numpy as np

from lerobot_unitachand.kinematics.inspire import URDF_PATH, InspireHandModel

DEFAULT_SCALING = 1.15  # the value of dex-retargeting's own Inspire DexPilot configs


class DexPilotRetargeter:
    def __init__(self, model: InspireHandModel | None = None, scaling: float = DEFAULT_SCALING, low_pass_alpha: float = 1.0):
        from dex_retargeting.retargeting_config import RetargetingConfig

        if not 0.2 <= scaling <= 5.0:
            raise ValueError(f"scaling: expected a human->robot size ratio in [0.2, 5], got {scaling}")
        self.model = model or InspireHandModel()
        config = {
            "type": "DexPilot", "urdf_path": str(URDF_PATH), "target_joint_names": list(self.model.dof_joint_names),
            "wrist_link_name": "hand_base", "finger_tip_link_names": list(self.model.tip_link_names),
            "scaling_factor": scaling, "low_pass_alpha": low_pass_alpha,
        }
        self._retargeting = RetargetingConfig.from_dict(config).build()
        self._human_idx = self._retargeting.optimizer.target_link_human_indices
        names = list(self._retargeting.joint_names)
        self._dof_idx = [names.index(n) for n in self.model.dof_joint_names]

    def retarget(self, keypoints) -> np.ndarray:
        """(21,3) human keypoints (hand frame, m) -> Inspire joints q6 (rad), within the joint limits."""
        kp = np.asarray(keypoints, dtype=np.float64)
        if kp.shape != (21, 3) or not np.isfinite(kp).all():
            raise ValueError(f"keypoints: expected a finite (21, 3) array, got shape {kp.shape}")
        qpos = self._retargeting.retarget(kp[self._human_idx[1]] - kp[self._human_idx[0]])
        return np.clip(np.asarray(qpos)[self._dof_idx], *self.model.q_limits.T)

    def reset(self) -> None:
        """Forget the warm start (call between demonstrations)."""
        self._retargeting.reset()
