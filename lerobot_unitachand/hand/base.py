"""The interface every canonical hand implements (our open hand, a user's MANO).

A hand is a fixed-topology surface with per-face-corner UV coordinates (an OBJ-style ``vt``/``ft`` pair),
region labels, and a ``forward(betas, thetas)`` that shapes and poses it with linear blend skinning. The UV
atlas is what makes a texel name the same skin point for every shape and pose.
"""

from dataclasses import dataclass

import numpy as np
import torch

from lerobot_unitachand.hand.lbs import MANO_PARENTS, skin

N_BETAS = 10
N_THETAS = 48
# [16 MANO joints, 5 tips (thumb, index, middle, ring, pinky)] -> OpenPose / MediaPipe 21-keypoint order
OPENPOSE_FROM_MANO = (0, 13, 14, 15, 16, 1, 2, 3, 17, 4, 5, 6, 18, 10, 11, 12, 19, 7, 8, 9, 20)
FINGERS = ("thumb", "index", "middle", "ring", "pinky")
# MANO joint ids of each finger's chain, proximal to distal
FINGER_JOINTS = {"thumb": (13, 14, 15), "index": (1, 2, 3), "middle": (4, 5, 6), "ring": (10, 11, 12), "pinky": (7, 8, 9)}
# OpenPose keypoint ids per finger (base joint .. tip)
FINGER_KEYPOINTS = {f: tuple(range(1 + 4 * i, 5 + 4 * i)) for i, f in enumerate(FINGERS)}


@dataclass
class HandOutput:
    vertices: torch.Tensor  # (B, V, 3) metres, hand frame
    joints: torch.Tensor  # (B, 16, 3) MANO joint order
    keypoints: torch.Tensor  # (B, 21, 3) OpenPose order


class HandModel:
    """Base class: subclasses fill the topology arrays and implement :meth:`shaped_rest`."""

    hand_id: str  # names the topology; layouts annotated on vertex ids must carry the same id
    faces: np.ndarray  # (F, 3) vertex ids, outward (counter-clockwise) winding
    uv: np.ndarray  # (T, 2) UV coordinates in [0, 1]^2, v up
    uv_faces: np.ndarray  # (F, 3) ids into ``uv`` per face corner
    face_chart: np.ndarray  # (F,) chart id of each face (-1 if the model has no chart labels)
    chart_names: tuple[str, ...]
    vertex_region: np.ndarray  # (V,) region id
    face_region: np.ndarray  # (F,) region id of each face
    region_names: tuple[str, ...]
    vertex_side: np.ndarray  # (V,) +1 palmar, -1 dorsal, 0 lateral
    weights: torch.Tensor  # (V, 16) skinning weights
    tip_vertex_ids: tuple[int, ...]  # thumb, index, middle, ring, pinky

    @property
    def n_vertices(self) -> int:
        return int(self.weights.shape[0])

    def shaped_rest(self, betas: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(B,10) shape -> (rest vertices (B,V,3), rest joints (B,16,3))."""
        raise NotImplementedError

    def pose_offsets(self, thetas: torch.Tensor) -> torch.Tensor | None:
        """Pose-dependent corrective offsets (B,V,3) for poses (B,48); none by default (MANO has them)."""
        return None

    def forward(self, betas=None, thetas=None, batch_size: int | None = None) -> HandOutput:
        """Shape and pose the hand. ``betas`` (B,10) and ``thetas`` (B,48) accept numpy or torch; missing = 0."""
        betas, thetas = _as_batch(betas, N_BETAS, "betas", batch_size), _as_batch(thetas, N_THETAS, "thetas", batch_size)
        if betas.shape[0] not in (1, thetas.shape[0]) and thetas.shape[0] != 1:
            raise ValueError(f"betas batch {betas.shape[0]} and thetas batch {thetas.shape[0]} differ")
        vertices, joints = self.shaped_rest(betas)  # one shape for many poses is shaped once
        batch = max(betas.shape[0], thetas.shape[0])
        vertices, joints = vertices.expand(batch, -1, -1), joints.expand(batch, -1, -1)
        thetas = thetas.expand(batch, -1)
        if (offsets := self.pose_offsets(thetas)) is not None:
            vertices = vertices + offsets
        posed, posed_joints, _ = skin(vertices, joints, thetas, self.weights.to(vertices.dtype), MANO_PARENTS)
        return HandOutput(posed, posed_joints, self.keypoints_from(posed, posed_joints))

    def keypoints_from(self, vertices: torch.Tensor, joints: torch.Tensor) -> torch.Tensor:
        tips = vertices[:, list(self.tip_vertex_ids)]
        return torch.cat([joints, tips], dim=1)[:, list(OPENPOSE_FROM_MANO)]

    def region_id(self, name: str) -> int:
        if name not in self.region_names:
            raise ValueError(f"unknown hand region {name!r}; expected one of {list(self.region_names)}")
        return self.region_names.index(name)

    def to_trimesh(self, vertices):
        import trimesh

        return trimesh.Trimesh(np.asarray(vertices, dtype=np.float64), self.faces, process=False)


def majority_face_region(vertex_region: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """A face's region is the one most of its corners carry (corner 0's if all three differ)."""
    r = vertex_region[faces]
    return np.where(r[:, 1] == r[:, 2], r[:, 1], r[:, 0])


def _as_batch(value, dim: int, field: str, batch_size: int | None) -> torch.Tensor:
    if value is None:
        return torch.zeros(batch_size or 1, dim)
    tensor = torch.as_tensor(value, dtype=torch.float32) if not isinstance(value, torch.Tensor) else value.float()
    if tensor.ndim == 1:
        tensor = tensor[None]
    if tensor.ndim != 2 or tensor.shape[1] != dim:
        raise ValueError(f"{field}: expected shape (B, {dim}) or ({dim},), got {tuple(tensor.shape)}")
    if not torch.isfinite(tensor).all():
        raise ValueError(f"{field}: contains NaN or inf")
    return tensor
