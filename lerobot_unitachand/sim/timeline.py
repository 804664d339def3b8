"""The phases of one demonstration at 40 Hz: approach, close, hold (lift), in-hand perturbation, release.

``Timeline.sample(rng)`` draws the phase lengths (about 0.6 s in all, as the paper's 688 trajectories of
~16k frames average 23 frames) and returns per-frame profiles in [0, 1]: closure (how far the grasp has
closed), approach (how far the object still is from its place), lift (load of the object's weight),
perturb (the in-hand motion's envelope) and the phase name of every frame.
"""

from dataclasses import dataclass

import numpy as np

PHASES = ("approach", "close", "hold", "perturb", "release")
# phase lengths in frames (min, max) at 40 Hz
LENGTHS = {"approach": (3, 5), "close": (4, 7), "hold": (5, 10), "perturb": (3, 6), "release": (3, 5)}


def _smooth(x):
    return x * x * (3 - 2 * x)


@dataclass
class Timeline:
    phase: np.ndarray  # (T,) phase index into PHASES
    closure: np.ndarray  # (T,) 0 open .. 1 grasp closed
    approach: np.ndarray  # (T,) 1 far .. 0 in place
    lift: np.ndarray  # (T,) 0 .. 1 share of the weight carried
    perturb: np.ndarray  # (T,) envelope of the in-hand perturbation
    time: np.ndarray  # (T,) seconds

    @property
    def n_frames(self) -> int:
        return len(self.phase)

    @classmethod
    def sample(cls, rng: np.random.Generator, fps: float = 40.0) -> "Timeline":
        """Phase lengths are drawn at 40 Hz and rescaled, so a demonstration lasts as long at any rate."""
        lengths = [max(1, int(round(rng.integers(lo, hi + 1) * fps / 40.0))) for lo, hi in LENGTHS.values()]
        phase = np.concatenate([np.full(n, k) for k, n in enumerate(lengths)])
        closure, approach, lift, perturb = (np.zeros(len(phase)) for _ in range(4))
        start = 0
        for k, n in enumerate(lengths):
            x = _smooth((np.arange(n) + 1) / n)  # eased progress through the phase, ending at 1
            sl = slice(start, start + n)
            name = PHASES[k]
            if name == "approach":
                approach[sl] = 1 - x
            elif name == "close":
                closure[sl] = x
            elif name == "hold":
                closure[sl], lift[sl] = 1.0, x
            elif name == "perturb":
                closure[sl], lift[sl], perturb[sl] = 1.0, 1.0, np.sin(np.pi * (np.arange(n) + 1) / (n + 1))
            else:  # release
                closure[sl], lift[sl], approach[sl] = 1 - x, 1 - x, x
            start += n
        return cls(phase, closure, approach, lift, perturb, np.arange(len(phase)) / fps)
