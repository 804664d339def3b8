"""Canonical hands: the shipped open hand and a user's MANO behind one interface (:class:`HandModel`)."""

from lerobot_unitachand.hand.base import FINGERS, HandModel, HandOutput
from lerobot_unitachand.hand.config import HandConfig, load_hand

__all__ = ["FINGERS", "HandConfig", "HandModel", "HandOutput", "load_hand"]
