"""The unit every writer and stage exchanges; kept free of LeRobot imports so simulator workers start fast."""

from dataclasses import dataclass, field

import numpy as np


@dataclass
class EpisodeRecord:
    """One episode: ``frames`` maps feature keys to (T, ...) arrays; ``meta`` is JSON provenance (object,
    category, grasp type, subject, seed, ``split`` "train"/"val" ...). Derivable features may be left out
    (``observation.glove.pose``, ``observation.uv.*``, ``observation.domain``)."""

    frames: dict[str, np.ndarray]
    task: str
    meta: dict = field(default_factory=dict)
