"""RealMan RM65 / RM75 arm kinematics: our numpy DH forward kinematics and the SDK's offline ``Algo``.

The DH tables are those ``Algo.rm_algo_get_dh()`` reports (robotic-arm 1.1.6, algo 1.6.0). Tested here
against ``Algo``'s forward kinematics: the RM65 table is in the **modified** (Craig) convention,
T_i = Rx(α_i) Tx(a_i) Rz(θ_i + offset_i) Tz(d_i); the RM75 table in the **standard** one,
T_i = Rz(θ_i + offset_i) Tz(d_i) Tx(a_i) Rx(α_i). Both put the flange at z = 0.8505 m with all joints at 0.
Poses are ``[x, y, z, rx, ry, rz]`` (m, rad) with R = Rz(rz)·Ry(ry)·Rx(rx), the controller's convention.

``Algo`` keeps its model in process-global state (constructing an RM75 ``Algo`` silently changes an RM65
one's answers, and connecting to an arm re-initialises it), so :class:`AlgoKinematics` re-initialises the
library for its model under a lock before every call (about 1 µs).
"""

import threading
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation


@dataclass(frozen=True)
class ArmModel:
    name: str
    convention: str  # "modified" or "standard" DH
    d: tuple[float, ...]  # m
    a: tuple[float, ...]  # m
    alpha_deg: tuple[float, ...]
    offset_deg: tuple[float, ...]
    limit_deg: tuple[float, ...]  # symmetric: joint i ∈ [-limit_i, +limit_i]
    max_speed_deg_s: tuple[float, ...]

    @property
    def dof(self) -> int:
        return len(self.d)

    @property
    def limits_rad(self) -> tuple[np.ndarray, np.ndarray]:
        high = np.radians(self.limit_deg)
        return -high, high

    @property
    def max_speed_rad_s(self) -> np.ndarray:
        return np.radians(self.max_speed_deg_s)


MODELS = {
    "RM65": ArmModel("RM65", "modified", d=(0.2405, 0, 0, 0.21, 0, 0.144), a=(0, 0, 0.256, 0, 0, 0),
                     alpha_deg=(0, 90, 0, 90, -90, 90), offset_deg=(0, 90, 90, 0, 0, 0),
                     limit_deg=(178, 130, 135, 178, 128, 360), max_speed_deg_s=(180, 180, 225, 225, 225, 225)),
    "RM75": ArmModel("RM75", "standard", d=(0.2405, 0, 0.256, 0, 0.21, 0, 0.144), a=(0,) * 7,
                     alpha_deg=(-90, 90, -90, 90, -90, 90, 0), offset_deg=(0,) * 7,
                     limit_deg=(178, 130, 178, 135, 178, 128, 360),
                     max_speed_deg_s=(180, 180, 225, 225, 225, 225, 225)),
}


def arm_model(name: str) -> ArmModel:
    if name not in MODELS:
        raise ValueError(f"model: expected one of {sorted(MODELS)}, got {name!r}")
    return MODELS[name]


def check_joints(model: ArmModel, q, name: str = "q_rad") -> np.ndarray:
    arr = np.asarray(q, dtype=float)
    if arr.shape != (model.dof,) or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: expected {model.dof} finite joint angles (rad) for {model.name}, got {arr!r}")
    return arr


def check_pose(pose, name: str = "pose") -> np.ndarray:
    arr = np.asarray(pose, dtype=float)
    if arr.shape != (6,) or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: expected [x, y, z, rx, ry, rz] (m, rad), 6 finite values, got {arr!r}")
    return arr


def _rot_x(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def _rot_z(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def _translate(x: float = 0.0, z: float = 0.0) -> np.ndarray:
    out = np.eye(4)
    out[0, 3], out[2, 3] = x, z
    return out


def dh_fk(model: ArmModel, q_rad) -> np.ndarray:
    """Base → flange transform (4, 4) from the DH table."""
    q = check_joints(model, q_rad)
    out = np.eye(4)
    for qi, d, a, alpha, offset in zip(q, model.d, model.a, np.radians(model.alpha_deg), np.radians(model.offset_deg)):
        if model.convention == "modified":
            out = out @ _rot_x(alpha) @ _translate(x=a) @ _rot_z(qi + offset) @ _translate(z=d)
        else:
            out = out @ _rot_z(qi + offset) @ _translate(z=d) @ _translate(x=a) @ _rot_x(alpha)
    return out


def matrix_to_pose(transform: np.ndarray) -> np.ndarray:
    return np.concatenate([transform[:3, 3], Rotation.from_matrix(transform[:3, :3]).as_euler("xyz")])


def pose_to_matrix(pose) -> np.ndarray:
    p = check_pose(pose)
    out = np.eye(4)
    out[:3, :3] = Rotation.from_euler("xyz", p[3:]).as_matrix()
    out[:3, 3] = p[:3]
    return out


_ALGO_LOCK = threading.Lock()


class AlgoKinematics:
    """FK/IK through the SDK's offline ``Algo`` (no controller needed), in rad and m."""

    def __init__(self, model: str = "RM65"):
        from Robotic_Arm import rm_robot_interface as sdk

        self.model = arm_model(model)
        self._sdk = sdk
        self._enum = getattr(sdk.rm_robot_arm_model_e, f"RM_MODEL_{model[:2]}_{model[2:]}_E")
        self._force = sdk.rm_force_type_e.RM_MODEL_RM_B_E
        with _ALGO_LOCK:
            self._algo = sdk.Algo(self._enum, self._force)

    def _reinit(self) -> None:
        self._sdk.rm_algo_init_sys_data(self._enum, self._force)

    def fk(self, q_rad) -> np.ndarray:
        """Flange pose [x, y, z, rx, ry, rz] for joints ``q_rad``."""
        q = check_joints(self.model, q_rad)
        with _ALGO_LOCK:
            self._reinit()
            return np.asarray(self._algo.rm_algo_forward_kinematics(np.degrees(q).tolist(), 1), dtype=float)

    def ik(self, pose, q_seed_rad) -> np.ndarray:
        """Joints reaching ``pose`` nearest the seed; ValueError when ``Algo`` finds none."""
        target = check_pose(pose)
        seed = np.zeros(7)
        seed[:self.model.dof] = np.degrees(check_joints(self.model, q_seed_rad, "q_seed_rad"))
        params = self._sdk.rm_inverse_kinematics_params_t(seed.tolist(), target.tolist(), 1)
        with _ALGO_LOCK:
            self._reinit()
            code, q_deg = self._algo.rm_algo_inverse_kinematics(params)
        if code != 0:
            raise ValueError(f"pose: no {self.model.name} inverse kinematics solution for {target.tolist()} "
                             f"(Algo code {code})")
        return np.radians(np.asarray(q_deg, dtype=float))
