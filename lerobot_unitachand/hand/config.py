"""Which canonical hand to use: one config field, ``model``, selects our open hand or a user's MANO."""

from dataclasses import asdict, dataclass
from functools import lru_cache

from lerobot_unitachand.hand.base import HandModel

HAND_MODELS = ("openhand", "mano")


@dataclass(frozen=True)
class HandConfig:
    model: str = "openhand"  # "openhand" (shipped) or "mano" (needs the two paths below)
    mano_model_path: str | None = None  # MANO_RIGHT.pkl (trusted input: pickles run code)
    mano_uv_obj_path: str | None = None  # MANO_UV_right.obj from the same download

    def __post_init__(self):
        if self.model not in HAND_MODELS:
            raise ValueError(f"hand.model: expected one of {HAND_MODELS}, got {self.model!r}")
        if self.model == "mano" and not (self.mano_model_path and self.mano_uv_obj_path):
            raise ValueError("hand.model='mano' needs hand.mano_model_path (MANO_RIGHT.pkl) and hand.mano_uv_obj_path (MANO_UV_right.obj)")

    def to_dict(self) -> dict:
        return asdict(self)


@lru_cache(maxsize=4)
def load_hand(config: HandConfig = HandConfig()) -> HandModel:
    """Build (once per config) the selected hand model."""
    if config.model == "mano":
        from lerobot_unitachand.hand.mano import ManoHand

        return ManoHand(config.mano_model_path, config.mano_uv_obj_path)
    from lerobot_unitachand.hand.openhand import OpenHand

    return OpenHand()
