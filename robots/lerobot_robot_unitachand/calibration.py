"""The glove teleoperator's calibration: how the operator's wrist moves the arm's flange.

Relative mapping from one anchor pair taken at calibration (the operator's wrist in a neutral pose while
the arm is at home): the flange follows the wrist's motion since the anchor, the translation scaled by
``scale``, both expressed in the arm base through ``world_to_base`` (the glove world's axes in the base):

    p = p_flange0 + scale · R_bw (p_wrist − p_wrist0)        R = R_bw (R_wrist R_wrist0ᵀ) R_bwᵀ R_flange0

It is stored the LeRobot way, as JSON at ``$HF_LEROBOT_CALIBRATION/teleoperators/unitachand_glove/<id>.json``.
"""

import json
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from lerobot_unitachand.kinematics.realman import matrix_to_pose, pose_to_matrix


@dataclass
class WristCalibration:
    world_to_base: list[list[float]]  # 3 × 3 rotation: glove world axes → arm base axes
    scale: float
    wrist_anchor: list[list[float]]  # 4 × 4 world ← wrist at calibration
    flange_anchor: list[float]  # [x, y, z, rx, ry, rz] of the flange at calibration (the robot's home)

    @classmethod
    def at(cls, wrist_pose: np.ndarray, flange_pose: np.ndarray, world_to_base_rpy_deg, scale: float):
        rotation = Rotation.from_euler("xyz", world_to_base_rpy_deg, degrees=True).as_matrix()
        return cls(rotation.tolist(), float(scale), np.asarray(wrist_pose).tolist(), np.asarray(flange_pose).tolist())

    def flange_target(self, wrist_pose: np.ndarray) -> np.ndarray:
        r_bw, anchor = np.asarray(self.world_to_base), np.asarray(self.wrist_anchor)
        flange0 = pose_to_matrix(self.flange_anchor)
        target = np.eye(4)
        target[:3, 3] = flange0[:3, 3] + self.scale * r_bw @ (wrist_pose[:3, 3] - anchor[:3, 3])
        target[:3, :3] = r_bw @ wrist_pose[:3, :3] @ anchor[:3, :3].T @ r_bw.T @ flange0[:3, :3]
        return matrix_to_pose(target)

    def save(self, path: Path) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(asdict(self), indent=2))

    @classmethod
    def load(cls, path: Path) -> "WristCalibration":
        data = json.loads(path.read_text())
        try:
            calibration = cls(**data)
            shapes = (np.shape(calibration.world_to_base), np.shape(calibration.wrist_anchor),
                      np.shape(calibration.flange_anchor))
        except TypeError as err:
            raise ValueError(f"{path}: not a unitachand_glove calibration ({err})") from None
        if shapes != ((3, 3), (4, 4), (6,)):
            raise ValueError(f"{path}: expected world_to_base 3×3, wrist_anchor 4×4, flange_anchor 6; got {shapes}")
        return calibration
