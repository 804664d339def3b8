"""Simulated touch for the emulators: objects by the Inspire hand, and simulated glove frames.

:class:`TouchScene` is the Inspire emulator's ``touch_source``: each tick the emulated finger angles pose
the simulator's Inspire skin (:class:`sim.hands.RobotHand`), the active object presses into it through the
contact model, and the taxels read what the simulated device reads (zero where nothing touches). The
emulator stops a closing finger once its taxels' force reaches FORCE_SET, so a closing hand grasps the
object: the fingers close onto it and stop. A scene is one object or a sequence that changes over time.

Presets (``unitachand emulate inspire --scene ball``) put a shape just clear of the open hand, ``gap``
above where it would first touch: ``ball`` (Ø 80 mm, over the proximal finger pads: the index, middle and
ring fingers meet it after about 0.2 rad of their 1.47 rad travel), ``bar`` (Ø 24 mm rod across the finger pads),
``none``.

:func:`press_glove_frames` gives the glove emulator simulated human frames: the press scenarios of
:mod:`sim.samples` (an object pressed into the flat hand), each ramped up and released.
"""

import dataclasses
from dataclasses import dataclass

import numpy as np

from lerobot_unitachand.drivers.glove_stream import GloveFrame
from lerobot_unitachand.sim import sdf
from lerobot_unitachand.sim.hands import RobotHand
from lerobot_unitachand.sim.samples import SCENARIOS, press_frames
from lerobot_unitachand.tactile.canonical import TactileProjector, get_projector

ACROSS_X = np.array([[0, 0, 1], [0, 1, 0], [-1, 0, 0]], dtype=float)  # shape z -> hand x (a rod across the fingers)


@dataclass(frozen=True)
class Placement:
    """An object at ``pose`` (4 × 4, hand frame) from ``start_s`` seconds into the scene; shape None = no object."""

    shape: object | None  # an sdf shape (``.sdf(points) -> (d, n)``)
    pose: np.ndarray
    stiffness: float  # N/m
    start_s: float = 0.0


@dataclass(frozen=True)
class Preset:
    shape: object | None
    stiffness: float
    spot: tuple[float, float]  # (x, y) in the hand frame; the height is found against the open hand
    across: bool = False


PRESETS = {
    "ball": Preset(sdf.Sphere(0.04), 3000.0, (0.005, 0.16)),
    "bar": Preset(sdf.Cylinder(0.012, 0.12, 0.003), 50000.0, (0.0, 0.152), across=True),
    "none": Preset(None, 0.0, (0.0, 0.0)),
}


class TouchScene:
    """``(q_rad6, t) -> (1062,)`` taxel counts of the hand touching the scene's active object.

    Time starts at the first call; with ``cycle_s`` the placements repeat with that period. The pressure is
    cached while the fingers and the object stay put, so an idle hand costs only the device noise.
    """

    def __init__(self, placements: list[Placement], hand: RobotHand | None = None, cycle_s: float | None = None,
                 seed: int = 0):
        starts = [p.start_s for p in placements]
        if not placements or starts[0] != 0 or sorted(starts) != starts:
            raise ValueError(f"placements: expected a list ordered by start_s, the first at 0 s; got starts {starts}")
        self.placements, self.cycle_s = placements, cycle_s
        self.hand = hand or RobotHand(get_projector(), device_seed=seed)
        self._rng = np.random.default_rng(seed)
        self._t0: float | None = None
        self._cached: tuple[np.ndarray, Placement, np.ndarray] | None = None

    def active(self, t: float) -> Placement:
        if self._t0 is None:
            self._t0 = t
        elapsed = max(t - self._t0, 0.0)
        if self.cycle_s:
            elapsed %= self.cycle_s
        return [p for p in self.placements if p.start_s <= elapsed][-1]

    def __call__(self, q_rad, t: float) -> np.ndarray:
        q = np.asarray(q_rad, dtype=float)
        placement = self.active(t)
        cached = self._cached
        if cached is None or cached[1] is not placement or not np.array_equal(cached[0], q):
            self._cached = cached = (q, placement, taxel_pressure(self.hand, q, placement))
        return self.hand.device.read(cached[2], self._rng)


def taxel_pressure(hand: RobotHand, q6: np.ndarray, placement: Placement) -> np.ndarray:
    """(1062,) Pa on the taxels of the hand at ``q6`` from the placed object (zeros without one)."""
    if placement.shape is None:
        return np.zeros(hand.device.gain.shape)
    return hand.pressure(hand.skin(q6), placement.shape, placement.pose[None], placement.stiffness)[1][0]


def place(preset: Preset, hand: RobotHand, gap: float = 0.003) -> Placement:
    """The preset's shape ``gap`` metres above the height at which it would first touch the open hand."""
    if preset.shape is None:
        return Placement(None, np.eye(4), 0.0)
    skin = hand.skin(np.zeros(6))
    pose = np.eye(4)
    if preset.across:
        pose[:3, :3] = ACROSS_X
    lo, hi = 0.0, 0.15  # heights of the shape's centre: in the hand's plane (touching) .. clear of it
    for _ in range(30):
        pose[:3, 3] = (*preset.spot, (lo + hi) / 2)
        touching = hand.pressure(skin, preset.shape, pose[None], preset.stiffness)[0].any()  # anywhere on the skin
        lo, hi = (pose[2, 3], hi) if touching else (lo, pose[2, 3])
    pose[:3, 3] = (*preset.spot, hi + gap)
    return Placement(preset.shape, pose.copy(), preset.stiffness)


def scene(names: list[str], period_s: float | None = None, gap: float = 0.003,
          projector: TactileProjector | None = None, seed: int = 0) -> TouchScene:
    """A scene of presets: one name, or several shown ``period_s`` seconds each, cycling."""
    unknown = [n for n in names if n not in PRESETS]
    if not names or unknown:
        raise ValueError(f"scene: expected preset names from {sorted(PRESETS)}, got {names}")
    if len(names) > 1 and not period_s:
        raise ValueError("period_s: a scene of several objects needs the time each is shown (s)")
    hand = RobotHand(projector or get_projector(), device_seed=seed)
    placements = [dataclasses.replace(place(PRESETS[n], hand, gap), start_s=i * (period_s or 0.0))
                  for i, n in enumerate(names)]
    return TouchScene(placements, hand, period_s * len(names) if len(names) > 1 else None, seed)


def press_glove_frames(projector: TactileProjector | None = None, press_s: float = 2.0, rate_hz: float = 40.0,
                       levels: int = 6, seed: int = 0) -> list[GloveFrame]:
    """Each :data:`sim.samples.SCENARIOS` press ramped up to its force and released over ``press_s``.

    The glove reading is simulated at ``levels`` forces from 0 to the scenario's and interpolated between
    them; the hand is the flat canonical hand (its keypoints), the wrist still.
    """
    projector = projector or get_projector()
    forces = np.linspace(0.0, 1.0, levels)
    presses = [dataclasses.replace(s, force=f * s.force) for s in SCENARIOS for f in forces]
    raw = press_frames(projector, presses, seed=seed)["glove_raw"].reshape(len(SCENARIOS), levels, -1)
    keypoints = projector.hand.forward().keypoints[0].numpy().astype(float)
    wrist = np.eye(4)
    wrist[:3, 3] = (0.4, 0.0, 0.3)
    n = int(press_s * rate_hz)
    envelope = np.sin(np.pi * np.arange(n) / n) * (levels - 1)  # 0 → top level → 0
    frames = []
    for readings in raw:
        low = np.floor(envelope).astype(int)
        high = np.minimum(low + 1, levels - 1)
        w = (envelope - low)[:, None]
        for pressures in (1 - w) * readings[low] + w * readings[high]:
            frames.append(GloveFrame(len(frames) / rate_hz, keypoints, wrist, pressures))
    return frames
