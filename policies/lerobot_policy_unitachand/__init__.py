"""LeRobot plugin entry: importing this package registers UniTacHand's processor steps and policy types
(``unitachand_act``, ``unitachand_gumbel_mlp``, ``unitachand_multihead_mlp``, ``unitachand_encoder_mlp``,
``unitachand_classifier``). LeRobot imports it from ``register_third_party_plugins()``; it finds each type's
``modeling_*`` / ``processor_*`` sibling by name."""

from lerobot_unitachand import register

register()

from . import (  # noqa: E402, F401  (registration on import)
    configuration_unitachand_act,
    configuration_unitachand_classifier,
    configuration_unitachand_encoder_mlp,
    configuration_unitachand_gumbel_mlp,
    configuration_unitachand_multihead_mlp,
)
