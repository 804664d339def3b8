"""LeRobot processor steps (registered with ``ProcessorStepRegistry`` when this package is imported)."""

from lerobot_unitachand.processor.patchmatch import PatchMatchStep
from lerobot_unitachand.processor.representations import (REPRESENTATIONS, DomainSelectStep, RawTactileStep,
                                                          tactile_dim, tactile_steps)
from lerobot_unitachand.processor.state_split import StateSplitStep, state_split_plan
from lerobot_unitachand.processor.tactile_encoder import TactileEncoderStep, TactileLatent
from lerobot_unitachand.processor.uv_projection import UVProjectionStep

__all__ = ["REPRESENTATIONS", "DomainSelectStep", "PatchMatchStep", "RawTactileStep", "StateSplitStep",
           "TactileEncoderStep", "TactileLatent", "UVProjectionStep", "state_split_plan", "tactile_dim", "tactile_steps"]
