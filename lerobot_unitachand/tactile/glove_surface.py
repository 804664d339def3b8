"""Glove sensors as UV quads: each annotated rectangle's four corner vertices, read in one UV island."""

import numpy as np

from lerobot_unitachand.hand.base import HandModel
from lerobot_unitachand.tactile.glove_layout import GloveLayout
from lerobot_unitachand.tactile.uv_raster import quad_uv, uv_islands


def glove_quads(hand: HandModel, layout: GloveLayout) -> np.ndarray:
    """(N,4,2) UV corners of every glove sensor on ``hand``."""
    if layout.hand_id != hand.hand_id:
        raise ValueError(f"glove layout {layout.name!r} is annotated on hand {layout.hand_id!r}, not on {hand.hand_id!r}")
    _, vertex_uvs = uv_islands(hand.faces, hand.uv_faces, len(hand.uv))
    return np.stack([quad_uv(s.corners, hand.uv, vertex_uvs, f"glove sensor {s.name!r}") for s in layout.sensors])
