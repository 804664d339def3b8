"""Synthetic paired data with the real sensor dimensions and a known, finger-block-structured physics.

Every cross-domain map is a fixed random *linear* map that only connects a finger's indices to the same
finger's indices (and palm to palm): robot = W·glove (+ noise), uv_h = A_h·glove, uv_r = A_r·robot,
robot_pose = B·human_pose. Interpolating a pair, wholly or per finger, must therefore give another pair.
"""

import torch

from lerobot_unitachand.alignment import AlignConfig, AlignStructure, AugConfig, LossConfig, ModelConfig, PairedTensors
from lerobot_unitachand.alignment.data import FINGERS

UV_DIM = 100
# Inspire register order (docs/architecture.md): pinky, ring, middle, index (tip, nail, pad), thumb (tip,
# nail, middle, pad), palm.
_INSPIRE = [(f, part, shape) for f in ("pinky", "ring", "middle", "index")
            for part, shape in (("tip", (3, 3)), ("nail", (12, 8)), ("pad", (10, 8)))]
_INSPIRE += [("thumb", "tip", (3, 3)), ("thumb", "nail", (12, 8)), ("thumb", "middle", (3, 3)), ("thumb", "pad", (12, 8)), ("palm", "palm", (8, 14))]
_DOF = {"pinky": [0], "ring": [1], "middle": [2], "index": [3], "thumb": [4, 5]}
_KEYPOINT_FINGER = ["thumb", "index", "middle", "ring", "pinky"]  # keypoints 1-4, 5-8, ...


def make_structure() -> AlignStructure:
    regions, start = {}, 0
    for name, size in [("thumb", 16), ("index", 16), ("middle", 16), ("ring", 16), ("pinky", 16), ("palm", 47), ("bend", 10)]:
        regions[name] = list(range(start, start + size))
        start += size
    patches, offset = [], 0
    for finger, part, (r, c) in _INSPIRE:
        patches.append({"name": f"{finger}_{part}", "rows": r, "cols": c, "offset": offset,
                        "storage": "column_major" if finger == "palm" else "row_major"})
        offset += r * c
    assert start == 137 and offset == 1062 and len(patches) == 17
    groups = {}
    for k, finger in enumerate(FINGERS):
        kp = _KEYPOINT_FINGER.index(finger)
        robot = [i for p in patches if p["name"].startswith(finger + "_") for i in range(p["offset"], p["offset"] + p["rows"] * p["cols"])]
        groups[finger] = {
            "glove": regions[finger] + regions["bend"][2 * k : 2 * k + 2],
            "human_pose": list(range(kp * 12, kp * 12 + 12)),
            "robot": robot,
            "robot_pose": _DOF[finger],
            "uv": list(range(k * 14, k * 14 + 14)),
        }
    return AlignStructure(uv_dim=UV_DIM, glove_regions=regions, robot_patches=patches, finger_groups=groups)


def _block_map(src: list[list[int]], dst: list[list[int]], n_src: int, n_dst: int, g, normalise: bool) -> torch.Tensor:
    m = torch.zeros(n_src, n_dst)
    for s, d in zip(src, dst):
        m[torch.tensor(s)[:, None], torch.tensor(d)[None]] = torch.rand(len(s), len(d), generator=g)
    return m / m.sum(0, keepdim=True).clamp_min(1e-9) if normalise else m


def _groups(structure: AlignStructure, key: str, palm: list[int]) -> list[list[int]]:
    return [structure.finger_groups[f][key] for f in FINGERS] + ([palm] if palm else [])


def synthetic_maps(seed: int = 0) -> dict[str, torch.Tensor]:
    """The fixed linear "physics": w (glove→robot), a_h (glove→uv), a_r (robot→uv), b (human→robot pose)."""
    g = torch.Generator().manual_seed(seed)
    s = make_structure()
    glove, robot = _groups(s, "glove", s.glove_regions["palm"]), _groups(s, "robot", list(range(1062 - 112, 1062)))
    uv = _groups(s, "uv", list(range(70, UV_DIM)))
    return {"w": _block_map(glove, robot, 137, 1062, g, True), "a_h": _block_map(glove, uv, 137, UV_DIM, g, True),
            "a_r": _block_map(robot, uv, 1062, UV_DIM, g, True),
            "b": _block_map(_groups(s, "human_pose", []), _groups(s, "robot_pose", []), 60, 6, g, False)}


def make_paired(n_traj: int = 40, length: int = 20, val_frac: float = 0.25, noise: float = 0.01, density: float = 0.3,
                seed: int = 0, uvmap_size: int | None = None) -> PairedTensors:
    """Trajectories blend two random grasps (``density`` = fraction of active glove sensors); the robot side
    follows through :func:`synthetic_maps`."""
    s = make_structure()
    m = synthetic_maps(seed)
    w, a_h, a_r, b = m["w"], m["a_h"], m["a_r"], m["b"]
    g = torch.Generator().manual_seed(seed + 1)
    t = torch.linspace(0, 1, length)[None, :, None]
    grasp = lambda: torch.rand(n_traj, 1, 137, generator=g) * (torch.rand(n_traj, 1, 137, generator=g) < density)  # noqa: E731
    glove = ((1 - t) * grasp() + t * grasp()).reshape(-1, 137)
    pose_a, pose_b = torch.randn(n_traj, 1, 60, generator=g) * 0.05, torch.randn(n_traj, 1, 60, generator=g) * 0.05
    human_pose = ((1 - t) * pose_a + t * pose_b).reshape(-1, 60)
    robot = (glove @ w + noise * torch.randn(len(glove), 1062, generator=g)).clamp(0, 1)
    trajectory = torch.arange(n_traj).repeat_interleave(length)
    data = PairedTensors(
        glove=glove, human_pose=human_pose, robot=robot, robot_pose=human_pose @ b,
        uv_human=glove @ a_h, uv_robot=robot @ a_r,
        uv_mask_human=torch.ones(UV_DIM, dtype=torch.bool), uv_mask_robot=torch.arange(UV_DIM) % 7 != 3,
        trajectory=trajectory, object_id=trajectory % 5, is_val=trajectory >= round(n_traj * (1 - val_frac)),
        structure=s, meta={"glove_layout": "synthetic-137", "uv": {"dim": UV_DIM}},
    )
    if uvmap_size:
        source = torch.nn.functional.interpolate(torch.arange(float(UV_DIM)).view(1, 1, 10, 10), size=uvmap_size).flatten().long()
        for groups in s.finger_groups.values():
            groups["uvmap"] = torch.isin(source, torch.tensor(groups["uv"])).nonzero().squeeze(1).tolist()
        data.uvmap_human = torch.nn.functional.interpolate(data.uv_human.view(-1, 1, 10, 10), size=uvmap_size).squeeze(1)
        data.uvmap_robot = torch.nn.functional.interpolate(data.uv_robot.view(-1, 1, 10, 10), size=uvmap_size).squeeze(1)
    return data


def tiny_config(**overrides) -> AlignConfig:
    """Paper architecture, but a fast recipe for a small synthetic set."""
    cfg = AlignConfig(model=ModelConfig(uv_image_size=16), loss=LossConfig(), aug=AugConfig(), lr=3e-3, batch_size=128, epochs=2,
                      checkpoint_every=1, val_every=1)
    for key, value in overrides.items():
        setattr(cfg, key, value)
    return cfg
