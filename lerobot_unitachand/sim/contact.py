"""Contact between a posed hand's skin and an object: penetration -> pressure -> force (see :mod:`params`)."""

from dataclasses import dataclass

import numpy as np

from lerobot_unitachand.sim.skin import Skin


def areal_stiffness(object_stiffness: float, skin_stiffness: float, area: float) -> float:
    """Series combination of the skin's and the object's areal stiffness (Pa/m)."""
    obj = object_stiffness / area
    return 1.0 / (1.0 / skin_stiffness + 1.0 / obj)


@dataclass
class Contact:
    pressure: np.ndarray  # (P,) Pa at each skin point
    force: np.ndarray  # (3,) N on the hand (pushing it out of the object)
    probe_pressure: np.ndarray  # (Q,) Pa at each sensor probe

    @property
    def normal_force(self) -> float:
        return float(np.linalg.norm(self.force))


def contact(skin: Skin, sdf_world, stiffness: float) -> Contact:
    """Evaluate the contact of ``skin`` with an object whose world SDF is ``sdf_world(points) -> (d, n)``."""
    d, n = sdf_world(skin.points)
    pressure = stiffness * np.maximum(-d, 0.0)
    force = (pressure * skin.areas) @ n
    d_probe, n_probe = sdf_world(skin.probes)
    # a sensor reads the pressure component along its own normal (contact from behind it reads nothing)
    facing = np.clip(-(n_probe * skin.probe_normals).sum(1), 0.0, 1.0)
    return Contact(pressure, force, stiffness * np.maximum(-d_probe, 0.0) * facing)


def sensor_pressure(skin: Skin, result: Contact) -> np.ndarray:
    """Mean pressure (Pa) over each sensor's probes."""
    return skin.readout @ result.probe_pressure
