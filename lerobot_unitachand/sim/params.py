"""Every physical and sensor parameter of the simulator, in one place (SI units).

Contact: each skin point presses into the object's signed distance field; the local pressure is
``k · δ`` with δ the penetration and k the series combination of the skin's areal stiffness and the
object's (its contact stiffness in N/m spread over ``stiffness_area``). So a soft object yields a wide,
low-pressure contact and a hard one a small, sharp one for the same grip force, and what a hand feels
depends on where its own surface meets the object.

Sensors turn pressure into device counts: the glove's fabric sensors respond to the mean pressure on their
rectangle, saturating (1 - exp(-P/P_sat)), with per-sensor baseline, span and sensitivity spread, crosstalk
from adjacent sensors, read noise and a few dead sensors; the Inspire's taxels respond linearly to
pressure with their own gain spread, noise, and dead taxels, clipped at 12 bits. Each simulated device
instance draws its spreads from a seed.
"""

from dataclasses import dataclass

GRAVITY = 9.81


@dataclass(frozen=True)
class ContactParams:
    human_skin_stiffness: float = 1.2e7  # Pa/m: fingertip pad + glove fabric (≈ 25 kPa at 2 mm)
    robot_skin_stiffness: float = 3.0e7  # Pa/m: the Inspire's elastomer over its taxels
    stiffness_area: float = 1.0e-4  # m²: an object's contact stiffness k (N/m) acts as k / area (Pa/m)


@dataclass(frozen=True)
class GloveSensorParams:
    adc_max: int = 4095
    baseline_mean: float = 120.0  # counts at rest
    baseline_spread: float = 40.0
    span_mean: float = 3600.0  # counts from rest to saturation
    span_spread: float = 250.0
    saturation_pressure: float = 20e3  # Pa at which the response reaches 63 % (piezoresistive fabric)
    sensitivity_spread: float = 0.15  # relative, per sensor
    crosstalk: float = 0.06  # fraction of the adjacent sensors' mean response added
    noise: float = 12.0  # counts, Gaussian
    dead_fraction: float = 0.01  # sensors stuck at baseline


@dataclass(frozen=True)
class InspireSensorParams:
    adc_max: int = 4095
    gain_mean: float = 0.025  # counts per Pa (≈ 2000 counts at 80 kPa)
    gain_spread: float = 0.10  # relative, per taxel
    noise: float = 8.0  # counts, Gaussian, only where the taxel is loaded or at rest above zero
    offset: float = 0.0  # the Inspire reports 0 at rest
    dead_fraction: float = 0.005  # taxels stuck at 0


@dataclass(frozen=True)
class SimParams:
    contact: ContactParams = ContactParams()
    glove: GloveSensorParams = GloveSensorParams()
    inspire: InspireSensorParams = InspireSensorParams()
