"""Settings of the Inspire hand side, shared by ``realman_inspire`` (hand on the arm) and ``unitachand_paired``."""

from dataclasses import dataclass, field

from lerobot.cameras import CameraConfig
from lerobot.robots import RobotConfig

from lerobot_unitachand.drivers import inspire_protocol


@dataclass
class InspireRigConfig(RobotConfig):
    hand_host: str = inspire_protocol.DEFAULT_HOST
    hand_port: int = inspire_protocol.DEFAULT_PORT
    thumb_rotation_convention: str = "unitree"  # see InspireHandModel; verify on your hand
    hand_force_limit_n: float = 3.5  # FORCE_SET per DoF: a closing finger stops at this contact force
    hand_speed: float = 1.0  # SPEED_SET fraction
    hand_rate_hz: float = 50.0  # hand cycle: target write (if changed), status, full tactile sweep
    action_timeout_s: float = 1.0  # no action this long: arm stopped, hand opened (resumes on the next action);
    # longer than lerobot-record's episode save with streaming encoding (~0.6 s), shorter than glove.timeout_s
    device_timeout_s: float = 2.0  # no reading from a device this long: stop, then raise (also the drivers'
    # reconnection budget per attempt: a longer one could not save the episode anyway)
    io_timeout_s: float = 0.5  # per request (a stalled device is noticed after this)
    cameras: dict[str, CameraConfig] = field(default_factory=dict)
