"""Contact between posed hands' skin and an object: penetration -> pressure -> load (see :mod:`params`)."""

import numpy as np

from lerobot_unitachand.sim.skin import Skin


def areal_stiffness(object_stiffness: float, skin_stiffness: float, area: float) -> float:
    """Series combination of the skin's and the object's areal stiffness (Pa/m)."""
    return 1.0 / (1.0 / skin_stiffness + 1.0 / (object_stiffness / area))


def signed_distance(shape, poses: np.ndarray, points: np.ndarray):
    """SDF of ``shape`` placed at ``poses`` (T,4,4) for points (T,P,3) in the hand frame: (d (T,P), n (T,P,3)).

    One SDF call for every pose and point: the points are carried into the object's frame first."""
    rot, trans = poses[:, :3, :3], poses[:, :3, 3]
    local = np.matmul(points - trans[:, None], rot)  # row vectors: Rᵀ (p - t)
    d, n = shape.sdf(local.reshape(-1, 3))
    return d.reshape(points.shape[:2]), np.matmul(n.reshape(points.shape), rot.transpose(0, 2, 1))


def pressure(skin: Skin, shape, poses: np.ndarray, stiffness: float) -> tuple[np.ndarray, np.ndarray]:
    """(pressure at the load points (T,P), pressure read by each sensor (T, n_sensors)), in Pa.

    A sensor reads the pressure component along its own normal, so contact from behind it reads nothing."""
    d, _ = signed_distance(shape, poses, skin.points)
    d_probe, n_probe = signed_distance(shape, poses, skin.probes)
    facing = np.clip(-(n_probe * skin.probe_normals).sum(-1), 0.0, 1.0)
    return stiffness * np.maximum(-d, 0.0), skin.read(stiffness * np.maximum(-d_probe, 0.0) * facing)


def load(point_pressure: np.ndarray, areas: np.ndarray, mask: np.ndarray | None = None) -> np.ndarray:
    """Total normal load (T,) in N over the points (optionally only those in ``mask``)."""
    values = point_pressure * areas
    return (values if mask is None else values[:, mask]).sum(-1)
