"""LeRobot processor step ``unitachand_patchmatch``: the PatchMatch baseline's tactile input (paper §4).

Human frames: the normalised glove reading (137). Robot frames: :class:`~lerobot_unitachand.tactile.patchmatch.
PatchMatch` of the normalised taxels — the same 137 sensors filled by a fixed region partition — so a policy
trained on glove data can be fed on the robot.
"""

from dataclasses import dataclass

import torch
from lerobot.processor import ProcessorStepRegistry

from lerobot_unitachand.processor.tactile_domains import ProjectedTactileStep
from lerobot_unitachand.tactile.patchmatch import PatchMatch


@ProcessorStepRegistry.register("unitachand_patchmatch")
@dataclass
class PatchMatchStep(ProjectedTactileStep):
    def __post_init__(self):
        super().__post_init__()
        matrix = PatchMatch(self.projector.glove_layout, self.projector.inspire_layout).matrix
        self._matrix_t = torch.as_tensor(matrix).T.contiguous()  # (1062, 137); derived from the layouts, not state

    @property
    def out_dim(self) -> int:
        return self.projector.glove_layout.n_sensors

    def encode(self, domain, tactile, pose):
        x = self.normalized(domain, tactile)
        return x if domain == "glove" else x @ self._matrix_t.to(x.device)
