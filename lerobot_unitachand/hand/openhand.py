"""The open canonical hand (``openhand-v1``): our own MANO-compatible parametric hand, shipped with the package.

Shape β ∈ R^10 is interpretable rather than a PCA basis: each entry is a log-scale factor in units of a
typical adult spread, applied to the skeleton, with the surface following through the skinning weights:

====  =========================  ======
β     effect                     σ
====  =========================  ======
0     overall size               8 %
1     palm width (x)             6 %
2     palm length (y)            6 %
3-7   thumb, index, middle,      6 %
      ring, pinky length
8     finger thickness           8 %
9     palm thickness (z)         8 %
====  =========================  ======

So factor_i = exp(σ_i β_i); β = 0 is the template. Each bone carries an affine map from the template rest
pose to the shaped rest pose (the palm scales about the wrist; a phalanx moves with its joint and scales
along and across its bone); a vertex's shaped position blends those maps with its skinning weights. Pose θ
then applies MANO-style linear blend skinning (:mod:`lerobot_unitachand.hand.lbs`).
"""

import numpy as np
import torch

from lerobot_unitachand.hand import atlas
from lerobot_unitachand.hand.base import FINGER_JOINTS, FINGERS, HandModel
from lerobot_unitachand.hand.openhand_template import REGIONS, build_template

BETA_SIGMA = (0.08, 0.06, 0.06, 0.06, 0.06, 0.06, 0.06, 0.06, 0.08, 0.08)


def dedupe_corner_uv(corner_uv: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(F,3,2) per-corner UVs -> (unique uv table (T,2), uv_faces (F,3)), like an OBJ's vt/ft."""
    flat = np.round(corner_uv.reshape(-1, 2), 9)
    uv, inverse = np.unique(flat, axis=0, return_inverse=True)
    return uv, inverse.reshape(-1, 3)


class OpenHand(HandModel):
    hand_id = "openhand-v1"

    def __init__(self):
        t = build_template()
        self.template = t
        self.faces = t.faces
        self.uv, self.uv_faces = dedupe_corner_uv(t.corner_uv)
        self.face_chart = t.face_chart
        self.chart_names = atlas.CHART_NAMES
        self.vertex_region = t.vertex_region
        self.region_names = REGIONS
        # a face's region is its chart's (charts are per segment), exact at segment boundaries
        chart_region = [REGIONS.index(name.rsplit("_", 1)[0] if name.endswith(("_palmar", "_dorsal")) else name) for name in atlas.CHART_NAMES]
        self.face_region = np.array(chart_region)[t.face_chart]
        self.vertex_side = t.vertex_side
        self.tip_vertex_ids = t.tip_vertex_ids
        self.weights = torch.tensor(t.weights, dtype=torch.float32)
        self._v0 = torch.tensor(t.vertices, dtype=torch.float32)
        self._j0 = torch.tensor(t.joints, dtype=torch.float32)
        d = torch.tensor(t.bone_directions, dtype=torch.float32)
        self._along = d[:, :, None] * d[:, None, :]  # (16,3,3) projector onto each bone
        self._sigma = torch.tensor(BETA_SIGMA)

    def shaped_rest(self, betas: torch.Tensor):
        f = torch.exp(betas * self._sigma.to(betas))  # (B,10) factors
        size, finger_len, thick = f[:, 0, None, None], f[:, 3:8], f[:, 8, None, None]
        palm = torch.diag_embed(f[:, [1, 2, 9]]) * size  # width, length, thickness about the wrist
        j0, along, eye = self._j0.to(betas), self._along.to(betas), torch.eye(3, dtype=betas.dtype)
        joints = {0: torch.zeros_like(betas[:, :3])}
        linear = {0: palm}  # per-bone linear part of the template -> shaped rest map
        for k, finger in enumerate(FINGERS):
            chain = FINGER_JOINTS[finger]
            length = finger_len[:, k, None, None] * size
            joints[chain[0]] = (palm @ j0[chain[0], :, None])[..., 0]
            for parent, j in zip(chain, chain[1:]):
                joints[j] = joints[parent] + length[:, :, 0] * (j0[j] - j0[parent])
            for j in chain:
                linear[j] = length * along[j] + size * thick * (eye - along[j])
        joints = torch.stack([joints[j] for j in range(16)], 1)  # (B,16,3)
        linear = torch.stack([linear[j] for j in range(16)], 1)  # (B,16,3,3)
        offset = joints - (linear @ j0[None, :, :, None])[..., 0]
        w = self.weights.to(betas)
        blend = torch.einsum("vj,bjkl->bvkl", w, linear)
        vertices = (blend @ self._v0.to(betas)[None, :, :, None])[..., 0] + torch.einsum("vj,bjk->bvk", w, offset)
        return vertices, joints
