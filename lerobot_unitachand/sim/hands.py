"""The two simulated hands: the human (canonical hand + glove) and the robot (Inspire + its taxels).

Both read touch through the same contact model; they differ the way real data differs: their surfaces
(human shape β per subject vs the Inspire's links), their poses (the robot's come from retargeting), and
their sensors (glove fabric sensors vs taxels, see :mod:`sensors`).
"""

import numpy as np
import torch

from lerobot_unitachand.sim.contact import areal_stiffness, contact, sensor_pressure
from lerobot_unitachand.sim.params import SimParams
from lerobot_unitachand.sim.sensors import GloveDevice, InspireDevice
from lerobot_unitachand.sim.skin import glove_skin, inspire_skin
from lerobot_unitachand.tactile.canonical import TactileProjector

ROBOT_SKIN_SAMPLES = 1500


def pose_sdf(obj_sdf, pose: np.ndarray):
    """World SDF of a shape placed at ``pose`` (4,4) in the hand frame."""
    rot, trans = pose[:3, :3], pose[:3, 3]

    def sdf_world(points):
        d, n = obj_sdf((points - trans) @ rot)
        return d, n @ rot.T

    return sdf_world


class HumanHand:
    def __init__(self, projector: TactileProjector, params: SimParams = SimParams(), glove_seed: int = 0):
        self.hand = projector.hand
        self.corners = projector.glove_layout.corners
        self.params = params
        rest = self.vertices(np.zeros(10), np.zeros(48))
        quad = rest[self.corners]
        areas = 0.5 * (np.linalg.norm(np.cross(quad[:, 1] - quad[:, 0], quad[:, 2] - quad[:, 0]), axis=1)
                       + np.linalg.norm(np.cross(quad[:, 2] - quad[:, 0], quad[:, 3] - quad[:, 0]), axis=1))
        self.device = GloveDevice(areas, self.corners, params.glove, glove_seed)

    def vertices(self, betas, theta) -> np.ndarray:
        with torch.no_grad():
            out = self.hand.forward(torch.as_tensor(betas, dtype=torch.float32)[None], torch.as_tensor(theta, dtype=torch.float32)[None])
        return out.vertices[0].numpy().astype(np.float64)

    def skin(self, betas, theta):
        return glove_skin(self.vertices(betas, theta), self.hand.faces, self.corners)

    def pressure(self, skin, obj_sdf, pose, object_stiffness):
        """(contact, per-sensor pressure in Pa) with an object at ``pose``."""
        c = self.params.contact
        result = contact(skin, pose_sdf(obj_sdf, pose), areal_stiffness(object_stiffness, c.human_skin_stiffness, c.stiffness_area))
        return result, sensor_pressure(skin, result)


class RobotHand:
    def __init__(self, projector: TactileProjector, params: SimParams = SimParams(), device_seed: int = 0):
        self.model = projector.robot
        self.params = params
        self.device = InspireDevice(projector.inspire_layout.n_taxels, params.inspire, device_seed)
        self.surface_area = float(self.model.surface_mesh().area)

    def skin(self, q6):
        return inspire_skin(self.model.taxels(q6), self.model.sample_surface(ROBOT_SKIN_SAMPLES, q6), self.surface_area)

    def pressure(self, skin, obj_sdf, pose, object_stiffness):
        c = self.params.contact
        result = contact(skin, pose_sdf(obj_sdf, pose), areal_stiffness(object_stiffness, c.robot_skin_stiffness, c.stiffness_area))
        return result, sensor_pressure(skin, result)
