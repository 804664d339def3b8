"""Where each hand can feel: sample points on its skin, grouped by sensor, for a batch of poses.

The contact model evaluates penetration at points. A glove sensor feels the mean pressure over its
rectangle, sampled at ``GLOVE_SAMPLES``² bilinear points between its four corner vertices; an Inspire
taxel feels the pressure at its centre. Both hands also carry skin points without sensors (every
canonical-hand vertex; points spread over the Inspire links) that carry load when a grasp's forces are
balanced. Everything is batched over T poses because a demonstration is computed at once.
"""

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

GLOVE_SAMPLES = 3


@dataclass
class Skin:
    """A hand's skin at T poses. ``points`` cover it once (for load); ``probes`` are where sensors read."""

    points: np.ndarray  # (T,P,3) hand frame
    areas: np.ndarray  # (T,P) m² each point stands for
    probes: np.ndarray  # (T,Q,3)
    probe_normals: np.ndarray  # (T,Q,3) outward
    readout: sp.csr_matrix  # (n_sensors, Q): each sensor's reading = its probes' weighted mean

    @property
    def n_sensors(self) -> int:
        return self.readout.shape[0]

    def read(self, probe_values: np.ndarray) -> np.ndarray:
        """(T,Q) per-probe values -> (T, n_sensors) per-sensor means."""
        return (self.readout @ probe_values.T).T


def _readout(sensor_of_probe: np.ndarray, n_sensors: int) -> sp.csr_matrix:
    m = sp.csr_matrix((np.ones(len(sensor_of_probe)), (sensor_of_probe, np.arange(len(sensor_of_probe)))),
                      shape=(n_sensors, len(sensor_of_probe)))
    return sp.diags(1.0 / np.asarray(m.sum(1)).ravel()) @ m


def _unit(v: np.ndarray) -> np.ndarray:
    return v / (np.linalg.norm(v, axis=-1, keepdims=True) + 1e-12)


class GloveSkin:
    """The posed canonical hand's :class:`Skin`: every vertex carries load, glove sensors read bilinear samples."""

    def __init__(self, faces: np.ndarray, corners: np.ndarray):
        self.faces, self.corners = faces, corners
        n_v = int(faces.max()) + 1
        rows, cols = faces.ravel(), np.repeat(np.arange(len(faces)), 3)
        self.incidence = sp.csr_matrix((np.ones(len(rows)), (rows, cols)), shape=(n_v, len(faces)))  # vertex x face
        s = (np.arange(GLOVE_SAMPLES) + 0.5) / GLOVE_SAMPLES
        a, b = np.meshgrid(s, s, indexing="ij")
        self.weights = np.stack([(1 - a) * (1 - b), a * (1 - b), a * b, (1 - a) * b], -1).reshape(-1, 4)  # corners 0..3 around
        self.readout = _readout(np.repeat(np.arange(len(corners)), len(self.weights)), len(corners))

    def _face_normals(self, vertices: np.ndarray) -> np.ndarray:
        tri = vertices[:, self.faces]
        return np.cross(tri[:, :, 1] - tri[:, :, 0], tri[:, :, 2] - tri[:, :, 0])  # |n| = 2 * face area

    def areas_of(self, vertices: np.ndarray) -> np.ndarray:
        """(T,V) skin area per vertex: a third of each adjacent face."""
        return (self.incidence @ (np.linalg.norm(self._face_normals(vertices), axis=-1).T / 6.0)).T

    def __call__(self, vertices: np.ndarray) -> Skin:
        """(T,V,3) or (V,3) posed vertices -> Skin with T poses."""
        vertices = np.asarray(vertices, dtype=np.float64).reshape(-1, *np.shape(vertices)[-2:])
        t, n_v = vertices.shape[:2]
        face_n = self._face_normals(vertices)
        normals = _unit((self.incidence @ face_n.transpose(1, 0, 2).reshape(len(self.faces), -1)).reshape(n_v, t, 3).transpose(1, 0, 2))
        areas = (self.incidence @ (np.linalg.norm(face_n, axis=-1).T / 6.0)).T
        probes = np.matmul(self.weights, vertices[:, self.corners]).reshape(t, -1, 3)  # (T, N, S, 3) -> (T, N*S, 3)
        probe_n = _unit(np.matmul(self.weights, normals[:, self.corners]).reshape(t, -1, 3))
        return Skin(vertices, areas, probes, probe_n, self.readout)


class InspireSkin:
    """The posed Inspire hand's :class:`Skin`: surface samples carry load, each taxel reads at its centre."""

    def __init__(self, n_taxels: int, n_surface: int, surface_area: float):
        self.area = surface_area / n_surface
        self.readout = _readout(np.arange(n_taxels), n_taxels)

    def __call__(self, taxel_positions: np.ndarray, taxel_normals: np.ndarray, surface_points: np.ndarray) -> Skin:
        """(T,N,3), (T,N,3), (T,S,3) -> Skin with T poses."""
        return Skin(surface_points, np.full(surface_points.shape[:2], self.area), taxel_positions, taxel_normals, self.readout)
