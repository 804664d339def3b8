"""LeRobot processor steps (registered with ``ProcessorStepRegistry`` on import)."""
