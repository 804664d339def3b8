"""How big each stage of an experiment run is: the reduced demo sizes and the paper-sized run."""

from dataclasses import dataclass, replace


@dataclass(frozen=True)
class Sizes:
    paired_trajectories: int  # paired demonstrations for the alignment (paper: 688)
    align_epochs: int
    align_batch: int
    align_lr: float
    demos: dict  # task -> human demonstrations
    robot_demos: int  # robot demonstrations of the one-shot task (paper: one)
    robot_weight: int  # how often the robot demonstration is repeated in the co-training mix
    steps: dict  # task -> lerobot-train steps
    batch: dict  # task -> batch size
    trials: int  # evaluation episodes per cell and evaluation
    seeds: int  # training seeds per cell
    image_size: int = 64  # one-shot camera
    workers: int = 2  # processes for simulation and for the parallel training/evaluation jobs
    seed: int = 0

    def with_(self, **changes) -> "Sizes":
        return replace(self, **{k: v for k, v in changes.items() if v is not None})


# fits the README's 15-minute demo on 2 cores (small but real: every stage runs)
REDUCED = Sizes(
    paired_trajectories=120, align_epochs=40, align_batch=256, align_lr=1e-3,
    demos={"softhard": 12, "locating": 16, "compliant": 20, "classification": 30, "oneshot": 8},
    robot_demos=1, robot_weight=4,
    steps={"softhard": 300, "locating": 120, "compliant": 300, "classification": 300, "oneshot": 120},
    batch={"softhard": 20, "locating": 32, "compliant": 32, "classification": 32, "oneshot": 8},
    trials=8, seeds=1,
)

# the paper's sizes where it gives them (688 paired trajectories, 200 epochs, batch 1024, lr 5e-5;
# policy batches from its implementation table), 20 evaluation trials, 3 training seeds
FULL = Sizes(
    paired_trajectories=688, align_epochs=200, align_batch=1024, align_lr=5e-5,
    demos={"softhard": 40, "locating": 60, "compliant": 50, "classification": 100, "oneshot": 40},
    robot_demos=1, robot_weight=20,
    steps={"softhard": 3000, "locating": 3000, "compliant": 3000, "classification": 3000, "oneshot": 1500},
    batch={"softhard": 20, "locating": 32, "compliant": 32, "classification": 32, "oneshot": 32},
    trials=20, seeds=3, image_size=96,
)
