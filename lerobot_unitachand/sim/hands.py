"""The two simulated hands: the human (canonical hand + glove) and the robot (Inspire + its taxels).

Both read touch through the same contact model; they differ the way real data differs: their surfaces
(human shape β per subject vs the Inspire's links), their poses (the robot's come from retargeting), and
their sensors (glove fabric sensors vs taxels, see :mod:`sensors`). All methods are batched over poses.
"""

import numpy as np
import torch

from lerobot_unitachand.sim.contact import areal_stiffness, pressure
from lerobot_unitachand.sim.params import SimParams
from lerobot_unitachand.sim.sensors import GloveDevice, InspireDevice
from lerobot_unitachand.sim.skin import GloveSkin, InspireSkin
from lerobot_unitachand.tactile.canonical import TactileProjector

ROBOT_SKIN_SAMPLES = 1500


class HumanHand:
    def __init__(self, projector: TactileProjector, params: SimParams = SimParams(), glove_seed: int = 0):
        self.hand = projector.hand
        self.skin_of = GloveSkin(self.hand.faces, projector.glove_layout.corners)
        self.params = params
        self.device = GloveDevice(projector.glove_layout.corners, params.glove, glove_seed)

    def vertices(self, betas, thetas) -> np.ndarray:
        """(T,V,3) posed vertices for one shape (10,) and poses (T,48) or (48,)."""
        with torch.no_grad():
            out = self.hand.forward(torch.as_tensor(np.asarray(betas), dtype=torch.float32)[None],
                                    torch.as_tensor(np.atleast_2d(thetas), dtype=torch.float32))
        return out.vertices.numpy().astype(np.float64)

    def skin(self, betas, thetas):
        return self.skin_of(self.vertices(betas, thetas))

    def stiffness(self, object_stiffness: float) -> float:
        c = self.params.contact
        return areal_stiffness(object_stiffness, c.human_skin_stiffness, c.stiffness_area)

    def pressure(self, skin, shape, poses, object_stiffness):
        """(load-point pressure (T,P), per-sensor pressure (T,137)) in Pa for a shape at ``poses`` (T,4,4)."""
        return pressure(skin, shape, np.reshape(poses, (-1, 4, 4)), self.stiffness(object_stiffness))


class RobotHand:
    def __init__(self, projector: TactileProjector, params: SimParams = SimParams(), device_seed: int = 0):
        self.model = projector.robot
        self.params = params
        self.device = InspireDevice(projector.inspire_layout.n_taxels, params.inspire, device_seed)
        self.skin_of = InspireSkin(projector.inspire_layout.n_taxels, ROBOT_SKIN_SAMPLES, float(self.model.surface_mesh().area))
        self.surface_link = np.array(self.model.surface_sample_links(ROBOT_SKIN_SAMPLES))

    def skin(self, q6):
        """Skin at poses (T,6) or (6,), sharing one batched forward-kinematics pass."""
        q6 = np.atleast_2d(q6)
        taxels = self.model.taxels(q6)
        return self.skin_of(taxels.positions, taxels.normals, self.model.sample_surface(ROBOT_SKIN_SAMPLES, q6))

    def stiffness(self, object_stiffness: float) -> float:
        c = self.params.contact
        return areal_stiffness(object_stiffness, c.robot_skin_stiffness, c.stiffness_area)

    def pressure(self, skin, shape, poses, object_stiffness):
        """(load-point pressure (T,P), per-taxel pressure (T,1062)) in Pa for a shape at ``poses`` (T,4,4)."""
        return pressure(skin, shape, np.reshape(poses, (-1, 4, 4)), self.stiffness(object_stiffness))
