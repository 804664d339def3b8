"""Where each hand can feel: sample points on its skin, grouped by sensor.

The contact model evaluates penetration at points. A glove sensor feels the mean pressure over its
rectangle, sampled at ``GLOVE_SAMPLES``² bilinear points between its four corner vertices; an Inspire
taxel feels the pressure at its centre. Both hands also carry sensor-less skin points (every canonical-hand
vertex; points spread over the Inspire links) so that contact away from sensors still carries load when
the grasp's forces are balanced.
"""

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

GLOVE_SAMPLES = 3


@dataclass
class Skin:
    """A posed hand's skin. ``points`` cover it once (for force balance); ``probes`` are where sensors read."""

    points: np.ndarray  # (P,3) hand frame
    areas: np.ndarray  # (P,) m² each point stands for
    probes: np.ndarray  # (Q,3)
    probe_normals: np.ndarray  # (Q,3)
    readout: sp.csr_matrix  # (n_sensors, Q): each sensor's reading = its probes' (area-)weighted mean

    @property
    def n_sensors(self) -> int:
        return self.readout.shape[0]


def _readout(sensor_of_probe: np.ndarray, weights: np.ndarray, n_sensors: int) -> sp.csr_matrix:
    m = sp.csr_matrix((weights, (sensor_of_probe, np.arange(len(sensor_of_probe)))), shape=(n_sensors, len(sensor_of_probe)))
    total = np.asarray(m.sum(1)).ravel()
    return sp.diags(1.0 / total) @ m


def _vertex_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    tri = vertices[faces]
    face_n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    normals = np.zeros_like(vertices)
    for k in range(3):
        np.add.at(normals, faces[:, k], face_n)
    return normals / (np.linalg.norm(normals, axis=1, keepdims=True) + 1e-12)


def _vertex_areas(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    tri = vertices[faces]
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    out = np.zeros(len(vertices))
    for k in range(3):
        np.add.at(out, faces[:, k], area / 3)
    return out


def glove_skin(vertices: np.ndarray, faces: np.ndarray, corners: np.ndarray) -> Skin:
    """Posed canonical hand: every vertex carries skin; each glove sensor reads its bilinear samples."""
    normals = _vertex_normals(vertices, faces)
    s = (np.arange(GLOVE_SAMPLES) + 0.5) / GLOVE_SAMPLES
    a, b = np.meshgrid(s, s, indexing="ij")
    w = np.stack([(1 - a) * (1 - b), a * (1 - b), a * b, (1 - a) * b], -1).reshape(-1, 4)  # corners 0..3 around
    pos = np.einsum("sk,nkd->nsd", w, vertices[corners])  # (N, S, 3)
    nrm = np.einsum("sk,nkd->nsd", w, normals[corners])
    nrm /= np.linalg.norm(nrm, axis=-1, keepdims=True) + 1e-12
    n, k = corners.shape[0], w.shape[0]
    return Skin(vertices, _vertex_areas(vertices, faces), pos.reshape(-1, 3), nrm.reshape(-1, 3),
                _readout(np.repeat(np.arange(n), k), np.ones(n * k), n))


def inspire_skin(taxels, surface_points: np.ndarray, surface_area: float) -> Skin:
    """Posed Inspire hand: uniform surface samples carry skin; each taxel reads at its centre."""
    n = len(taxels.positions)
    return Skin(surface_points, np.full(len(surface_points), surface_area / len(surface_points)),
                taxels.positions, taxels.normals, _readout(np.arange(n), np.ones(n), n))
