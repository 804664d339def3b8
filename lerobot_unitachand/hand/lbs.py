"""Linear blend skinning shared by the open hand and MANO (torch, batched, differentiable).

Conventions follow MANO: 16 joints in MANO order, each joint's axis-angle rotation expressed in the
rest-pose (world-aligned) axes, the root (joint 0) carrying the global orientation, no translation.
"""

import torch

# parent of each MANO joint: wrist; index 1-3; middle 4-6; pinky 7-9; ring 10-12; thumb 13-15
MANO_PARENTS = (-1, 0, 1, 2, 0, 4, 5, 0, 7, 8, 0, 10, 11, 0, 13, 14)


def axis_angle_to_matrix(axis_angle: torch.Tensor) -> torch.Tensor:
    """Rodrigues' formula, (..., 3) -> (..., 3, 3); stable (and differentiable) at zero angle."""
    angle_sq = (axis_angle * axis_angle).sum(-1, keepdim=True)
    angle = torch.sqrt(angle_sq + 1e-12)
    small = angle_sq < 1e-8
    # sin(a)/a and (1-cos(a))/a^2 with their Taylor series near zero
    sinc = torch.where(small, 1.0 - angle_sq / 6.0, torch.sin(angle) / angle)
    cosc = torch.where(small, 0.5 - angle_sq / 24.0, (1.0 - torch.cos(angle)) / (angle_sq + 1e-12))
    x, y, z = axis_angle.unbind(-1)
    zero = torch.zeros_like(x)
    skew = torch.stack([zero, -z, y, z, zero, -x, -y, x, zero], dim=-1).reshape(*axis_angle.shape[:-1], 3, 3)
    eye = torch.eye(3, dtype=axis_angle.dtype, device=axis_angle.device).expand_as(skew)
    return eye + sinc[..., None] * skew + cosc[..., None] * (skew @ skew)


def _levels(parents) -> list[list[int]]:
    depth = [0] * len(parents)
    for j in range(1, len(parents)):
        depth[j] = depth[parents[j]] + 1
    return [[j for j in range(len(parents)) if depth[j] == d] for d in range(1, max(depth) + 1)]


def kinematic_chain(rotations: torch.Tensor, joints: torch.Tensor, parents=MANO_PARENTS):
    """Global joint transforms, one batched step per tree depth (the hand's tree is 3 deep).

    rotations: (B, J, 3, 3) local rotations; joints: (B, J, 3) rest joint positions.
    Returns (global_rotations (B,J,3,3), posed_joints (B,J,3)).
    """
    global_rot = {0: rotations[:, 0:1]}
    posed = {0: joints[:, 0:1]}
    for level in _levels(parents):
        par = [parents[j] for j in level]
        parent_rot = torch.cat([global_rot[p] for p in par], 1) if len(set(par)) > 1 else global_rot[par[0]].expand(-1, len(level), -1, -1)
        parent_pos = torch.cat([posed[p] for p in par], 1) if len(set(par)) > 1 else posed[par[0]].expand(-1, len(level), -1)
        bone = (joints[:, level] - joints[:, par])[..., None]
        rot = parent_rot @ rotations[:, level]
        pos = parent_pos + (parent_rot @ bone)[..., 0]
        for n, j in enumerate(level):
            global_rot[j], posed[j] = rot[:, n : n + 1], pos[:, n : n + 1]
    order = range(len(parents))
    return torch.cat([global_rot[j] for j in order], 1), torch.cat([posed[j] for j in order], 1)


def skin(vertices: torch.Tensor, joints: torch.Tensor, thetas: torch.Tensor, weights: torch.Tensor, parents=MANO_PARENTS):
    """Pose shaped rest vertices with LBS.

    vertices (B,V,3) shaped rest surface; joints (B,J,3) shaped rest joints; thetas (B,J*3) axis-angle;
    weights (V,J). Returns (posed vertices (B,V,3), posed joints (B,J,3), local rotations (B,J,3,3)).
    """
    batch, n_joints = joints.shape[0], joints.shape[1]
    rotations = axis_angle_to_matrix(thetas.reshape(batch, n_joints, 3))
    global_rot, posed_joints = kinematic_chain(rotations, joints, parents)
    # x_posed = R_j (x - J_j) + J_j_posed, blended over joints
    translation = posed_joints - (global_rot @ joints[..., None])[..., 0]
    blend_rot = torch.einsum("vj,bjkl->bvkl", weights, global_rot)
    blend_t = torch.einsum("vj,bjk->bvk", weights, translation)
    posed = (blend_rot @ vertices[..., None])[..., 0] + blend_t
    return posed, posed_joints, rotations
