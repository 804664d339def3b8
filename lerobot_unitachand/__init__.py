"""lerobot-unitachand: UniTacHand (Zhang et al., 2025) as a LeRobot 0.6.1 plugin.

Importing this package has no side effect on LeRobot's registries; :func:`register` (called by the
``lerobot_*_unitachand`` plugin distributions that LeRobot discovers) registers our processor steps and
the task environments (gym ids and ``EnvConfig`` types).
"""

__version__ = "0.1.0"


def register() -> None:
    """Register UniTacHand's LeRobot processor steps and task environments (idempotent: modules register on
    first import)."""
    from lerobot_unitachand import processor  # noqa: F401
    from lerobot_unitachand.sim.tasks import registration  # noqa: F401
