"""A user's MANO model behind the :class:`HandModel` interface.

MANO's files are licensed for non-commercial research only and cannot ship with this package; a user who
has them points ``HandConfig.mano_model_path`` at ``MANO_RIGHT.pkl`` and ``mano_uv_obj_path`` at the
``MANO_UV_right.obj`` from the same download. The pickle is read without chumpy: chumpy arrays unpickle
into a small stand-in that keeps their data. **Pickles run code when loaded: load only files you trust.**

The model is re-expressed in our hand frame (docs/architecture.md) at load time, so θ, keypoints and
vertices follow the same conventions as the open hand; pose blend shapes are evaluated in MANO's own frame
and rotated back, which keeps them exact.
"""

import hashlib
import pickle
from pathlib import Path

import numpy as np
import torch

from lerobot_unitachand.hand.base import HandModel, majority_face_region
from lerobot_unitachand.hand.lbs import MANO_PARENTS, axis_angle_to_matrix

REQUIRED_KEYS = {
    "v_template": "(778, 3)", "f": "(1538, 3)", "weights": "(778, 16)", "shapedirs": "(778, 3, 10)",
    "posedirs": "(778, 3, 135)", "J_regressor": "(16, 778)", "kintree_table": "(2, 16)",
}
# MANO tip vertices (thumb, index, middle, ring, pinky), the smplx convention
MANO_TIP_VERTEX_IDS = (744, 320, 443, 554, 671)
# region of each MANO joint's bone (joint 0 = palm or dorsum by side)
_JOINT_REGION = {1: "index_proximal", 2: "index_middle", 3: "index_distal", 4: "middle_proximal", 5: "middle_middle",
                 6: "middle_distal", 7: "pinky_proximal", 8: "pinky_middle", 9: "pinky_distal", 10: "ring_proximal",
                 11: "ring_middle", 12: "ring_distal", 13: "thumb_proximal", 14: "thumb_middle", 15: "thumb_distal"}
REGIONS = ("palm", "dorsum") + tuple(_JOINT_REGION.values())


class _ChumpyStandIn:
    """Receives a chumpy object's pickled state; ``array()`` returns its data."""

    def __init__(self, *args, **kwargs):
        pass

    def __setstate__(self, state):
        self.__dict__.update(state if isinstance(state, dict) else {"x": state})

    def array(self) -> np.ndarray:
        for key in ("x", "a", "r"):
            if key in self.__dict__:
                value = self.__dict__[key]
                return value.array() if isinstance(value, _ChumpyStandIn) else np.asarray(value)
        raise ValueError(f"MANO file: a chumpy object without data (fields {sorted(self.__dict__)})")


class _ManoUnpickler(pickle.Unpickler):
    def find_class(self, module, name):
        if module.split(".")[0] == "chumpy":
            return _ChumpyStandIn
        return super().find_class(module, name)


def _dense(value) -> np.ndarray:
    if isinstance(value, _ChumpyStandIn):
        return value.array()
    if hasattr(value, "toarray"):  # scipy sparse J_regressor
        return value.toarray()
    return np.asarray(value)


def load_mano_pickle(path) -> dict[str, np.ndarray]:
    """Read and validate a MANO pickle; errors name the missing or malformed key."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"mano_model_path: no file at {path}")
    with open(path, "rb") as fh:
        raw = _ManoUnpickler(fh, encoding="latin1").load()
    if not isinstance(raw, dict):
        raise ValueError(f"mano_model_path {path}: expected a pickled dict, got {type(raw).__name__}")
    missing = [k for k in REQUIRED_KEYS if k not in raw]
    if missing:
        raise ValueError(f"mano_model_path {path}: missing keys {missing} (a MANO model needs {REQUIRED_KEYS})")
    data = {k: _dense(raw[k]) for k in REQUIRED_KEYS}
    n_v = data["v_template"].shape[0]
    expected = {"v_template": (n_v, 3), "weights": (n_v, 16), "shapedirs": (n_v, 3, None), "posedirs": (n_v, 3, 135),
                "J_regressor": (16, n_v), "kintree_table": (2, 16)}
    for key, shape in expected.items():
        got = data[key].shape
        if len(got) != len(shape) or any(e is not None and e != g for e, g in zip(shape, got)):
            raise ValueError(f"mano_model_path {path}: {key} has shape {got}, expected {REQUIRED_KEYS[key]}")
    if data["f"].ndim != 2 or data["f"].shape[1] != 3 or data["f"].max() >= n_v:
        raise ValueError(f"mano_model_path {path}: f must be (F,3) vertex ids < {n_v}, got shape {data['f'].shape}")
    parents = tuple(int(p) if i else -1 for i, p in enumerate(data["kintree_table"][0]))
    if parents != MANO_PARENTS:
        raise ValueError(f"mano_model_path {path}: kintree_table parents {parents} differ from MANO's {MANO_PARENTS}")
    return data


def load_uv_obj(path, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Read ``vt`` and the ``f v/vt`` corners of a UV obj whose faces must match the model's faces."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"mano_uv_obj_path: no file at {path}")
    uv, face_v, face_vt = [], [], []
    for line in path.read_text().splitlines():
        parts = line.split()
        if not parts:
            continue
        if parts[0] == "vt":
            uv.append([float(parts[1]), float(parts[2])])
        elif parts[0] == "f":
            corners = [p.split("/") for p in parts[1:4]]
            if any(len(c) < 2 or not c[1] for c in corners):
                raise ValueError(f"mano_uv_obj_path {path}: face line without texture indices: {line!r}")
            face_v.append([int(c[0]) - 1 for c in corners])
            face_vt.append([int(c[1]) - 1 for c in corners])
    face_v, face_vt = np.array(face_v), np.array(face_vt)
    if face_v.shape != faces.shape or not np.array_equal(face_v, faces):
        raise ValueError(f"mano_uv_obj_path {path}: its {len(face_v)} faces do not match the model's {len(faces)} faces")
    return np.array(uv), face_vt


def frame_from_joints(joints: np.ndarray) -> np.ndarray:
    """Rotation (3,3) whose rows are our hand axes (x radial, y distal, z palmar) in a model's own frame."""
    y = joints[4] - joints[0]  # wrist -> middle MCP
    y /= np.linalg.norm(y)
    x = joints[1] - joints[7]  # pinky MCP -> index MCP
    x -= y * (x @ y)
    x /= np.linalg.norm(x)
    return np.stack([x, y, np.cross(x, y)])


class ManoHand(HandModel):
    def __init__(self, model_path, uv_obj_path, tip_vertex_ids=MANO_TIP_VERTEX_IDS):
        data = load_mano_pickle(model_path)
        n_v = data["v_template"].shape[0]
        if max(tip_vertex_ids) >= n_v:
            raise ValueError(f"tip_vertex_ids {tip_vertex_ids}: ids must be < {n_v} vertices")
        self.hand_id = "mano-" + hashlib.sha256(data["v_template"].tobytes() + data["f"].tobytes()).hexdigest()[:12]
        j0 = data["J_regressor"] @ data["v_template"]
        rot = frame_from_joints(j0)  # MANO frame -> our frame
        self._rot = torch.tensor(rot, dtype=torch.float32)
        self._v_template = torch.tensor((data["v_template"] - j0[0]) @ rot.T, dtype=torch.float32)
        self._shapedirs = torch.tensor(np.einsum("ij,vjb->vib", rot, data["shapedirs"][:, :, :10]), dtype=torch.float32)
        self._posedirs = torch.tensor(data["posedirs"].reshape(-1, 135).T, dtype=torch.float32)  # (135, V*3), MANO frame
        self._j_regressor = torch.tensor(data["J_regressor"], dtype=torch.float32)
        self.faces = data["f"].astype(np.int64)
        self.uv, self.uv_faces = load_uv_obj(uv_obj_path, self.faces)
        self.weights = torch.tensor(data["weights"], dtype=torch.float32)
        self.tip_vertex_ids = tuple(int(i) for i in tip_vertex_ids)
        self.face_chart = -np.ones(len(self.faces), dtype=int)
        self.chart_names = ()
        self.region_names = REGIONS
        self.vertex_side, self.vertex_region = self._labels()
        self.face_region = majority_face_region(self.vertex_region, self.faces)

    def _labels(self):
        mesh = self.to_trimesh(self._v_template.numpy())
        side = np.sign(np.round(mesh.vertex_normals[:, 2], 1)).astype(np.int8)  # +z palmar in our frame
        joint = self.weights.numpy().argmax(1)
        names = [_JOINT_REGION.get(int(j), "palm" if s >= 0 else "dorsum") for j, s in zip(joint, side)]
        return side, np.array([REGIONS.index(n) for n in names])

    def shaped_rest(self, betas):
        n_beta = self._shapedirs.shape[2]
        vertices = self._v_template.to(betas) + torch.einsum("vkb,nb->nvk", self._shapedirs.to(betas), betas[:, :n_beta])
        return vertices, torch.einsum("jv,nvk->njk", self._j_regressor.to(betas), vertices)

    def pose_offsets(self, thetas):
        rot = self._rot.to(thetas)
        local = axis_angle_to_matrix(thetas.reshape(-1, 16, 3))[:, 1:]
        local_mano = rot.T @ local @ rot  # the same rotations in MANO's frame
        features = (local_mano - torch.eye(3, dtype=thetas.dtype)).reshape(thetas.shape[0], 135)
        offsets = (features @ self._posedirs.to(thetas)).reshape(thetas.shape[0], -1, 3)
        return offsets @ rot.T
