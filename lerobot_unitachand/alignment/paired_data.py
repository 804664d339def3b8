"""From a paired UniTacHand dataset and its projection to what the trainer consumes.

The encoders' structure comes from the layouts (glove regions, Inspire patches with their storage order) and
the augmentation's per-finger index groups from the layouts, the keypoint order and the UV atlas: a compact
UV cell belongs to the finger whose surface covers it (majority of the hand's faces whose UV centre falls in
the cell). Raw readings are normalised with the projector, so training sees what inference will see.
"""

import numpy as np
import torch

from lerobot_unitachand.alignment.data import FINGERS, AlignStructure, PairedTensors
from lerobot_unitachand.tactile.canonical import TactileProjector

# Inspire DoFs moved by each finger (thumb: bend and rotation)
ROBOT_POSE_DOFS = {"pinky": [0], "ring": [1], "middle": [2], "index": [3], "thumb": [4, 5]}


def _cell_fingers(projector: TactileProjector) -> np.ndarray:
    """Finger index (into FINGERS) owning each compact cell, -1 for palm/dorsum/no face."""
    hand, cells = projector.hand, projector.space.compact_cells
    grid = cells.grid
    centres = hand.uv[hand.uv_faces].mean(1)
    col = np.clip((centres[:, 0] * grid).astype(int), 0, grid - 1)
    row = np.clip(((1 - centres[:, 1]) * grid).astype(int), 0, grid - 1)
    region_finger = np.array([FINGERS.index(n.split("_")[0]) if n.split("_")[0] in FINGERS else -1 for n in hand.region_names])
    votes = np.zeros((grid * grid, len(FINGERS) + 1))
    np.add.at(votes, (row * grid + col, region_finger[hand.face_region] + 1), 1)
    owner = votes.argmax(1) - 1
    return owner[cells.cells]


def align_structure(projector: TactileProjector) -> AlignStructure:
    glove = projector.glove_layout
    regions = glove.region_indices()
    patches = [{"name": p.name, "rows": p.rows, "cols": p.cols, "offset": p.start, "storage": p.storage}
               for p in projector.inspire_layout.patches]
    cell_finger = _cell_fingers(projector)
    groups = {}
    for k, finger in enumerate(FINGERS):
        bend = [i for i in regions.get("bend", []) if glove.sensors[i].name.startswith(f"bend_{finger}")]
        keypoints = range(1 + 4 * k, 5 + 4 * k)  # OpenPose ids of the finger; the pose feature drops the wrist
        taxels = [i for p in projector.inspire_layout.patches if p.finger == finger for i in range(p.start, p.stop)]
        groups[finger] = {
            "glove": sorted(regions.get(finger, []) + bend),
            "human_pose": [3 * (kp - 1) + d for kp in keypoints for d in range(3)],
            "robot": taxels,
            "robot_pose": ROBOT_POSE_DOFS[finger],
            "uv": np.flatnonzero(cell_finger == k).tolist(),
        }
    return AlignStructure(uv_dim=projector.compact_dim, glove_regions=regions, robot_patches=patches, finger_groups=groups,
                          glove_dim=glove.n_sensors, robot_dim=projector.inspire_layout.n_taxels)


def paired_tensors(root, projector: TactileProjector) -> PairedTensors:
    """A paired dataset folder -> PairedTensors, refusing data projected differently from ``projector``."""
    from lerobot_unitachand.datasets.reader import check_projection, load_paired_arrays

    arrays = load_paired_arrays(root)
    check_projection(arrays["meta"], projector)
    f32 = lambda x: torch.as_tensor(np.asarray(x), dtype=torch.float32)  # noqa: E731
    return PairedTensors(
        glove=f32(projector.normalize("glove", arrays["glove"])),
        human_pose=f32(arrays["human_pose"]),
        robot=f32(projector.normalize("inspire", arrays["robot"])),
        robot_pose=f32(arrays["robot_pose"]),
        uv_human=f32(np.clip(arrays["uv_human"], 0.0, 1.0)),
        uv_robot=f32(np.clip(arrays["uv_robot"], 0.0, 1.0)),
        uv_mask_human=torch.as_tensor(projector.compact_mask("glove")),
        uv_mask_robot=torch.as_tensor(projector.compact_mask("inspire")),
        trajectory=torch.as_tensor(arrays["trajectory"], dtype=torch.long),
        object_id=torch.as_tensor(arrays["object_id"], dtype=torch.long),
        is_val=torch.as_tensor(arrays["is_val"]),
        structure=align_structure(projector),
        meta={"projection": projector.metadata(), "dataset": str(root)},
    )
