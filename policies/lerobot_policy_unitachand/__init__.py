"""LeRobot plugin entry: importing this package registers UniTacHand's processor steps (and, as they land,
policy types) with LeRobot's registries. LeRobot imports it from ``register_third_party_plugins()``."""

from lerobot_unitachand import register

register()
