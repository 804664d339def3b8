"""How big each stage of an experiment run is: the reduced demo sizes and the paper-sized run."""

from dataclasses import dataclass, fields, replace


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
    oneshot_lr: float  # unitachand_act learning rate (the paper's 1e-5 is for 50k steps; CPU budgets need more)
    oneshot_lr_backbone: float  # its ResNet-18's
    trials: int  # evaluation episodes per cell and evaluation
    seeds: int  # training seeds per cell
    image_size: int = 64  # one-shot camera
    workers: int = 2  # processes for simulation and for the parallel training/evaluation jobs
    seed: int = 0

    def with_(self, **changes) -> "Sizes":
        return replace(self, **{k: v for k, v in changes.items() if v is not None})

    def overridden(self, assignments: list[str]) -> "Sizes":
        """Apply ``FIELD=VALUE`` / ``FIELD.TASK=VALUE`` strings (a per-task field given no task: every task)."""
        sizes = self
        for text in assignments:
            name, sep, value = text.partition("=")
            field_name, _, task = name.strip().partition(".")
            if not sep or field_name not in {f.name for f in fields(self)}:
                raise ValueError(f"expected FIELD=VALUE with FIELD among {[f.name for f in fields(self)]}, got {text!r}")
            current = getattr(sizes, field_name)
            per_task = isinstance(current, dict)
            if task and (not per_task or task not in current):
                raise ValueError(f"{text!r}: {field_name} has no task {task!r} (tasks: {list(current) if per_task else 'none'})")
            kind = type(next(iter(current.values()))) if per_task else type(current)
            try:
                parsed = kind(value)
            except ValueError:
                raise ValueError(f"{text!r}: expected a value of type {kind.__name__}, got {value!r}") from None
            if isinstance(parsed, (int, float)) and parsed <= 0 and field_name != "seed":
                raise ValueError(f"{text!r}: expected a positive value")
            if per_task:
                parsed = {t: (parsed if not task or t == task else v) for t, v in current.items()}
            sizes = replace(sizes, **{field_name: parsed})
        return sizes


# fits the README's 15-minute demo on 2 cores (small but real: every stage runs)
REDUCED = Sizes(
    paired_trajectories=200, align_epochs=100, align_batch=256, align_lr=1e-3,
    demos={"softhard": 12, "locating": 16, "compliant": 20, "classification": 30, "oneshot": 8},
    robot_demos=1, robot_weight=4,
    steps={"softhard": 600, "locating": 300, "compliant": 500, "classification": 500, "oneshot": 400},
    batch={"softhard": 20, "locating": 32, "compliant": 32, "classification": 32, "oneshot": 8},
    oneshot_lr=3e-4, oneshot_lr_backbone=1e-4, trials=20, seeds=1,
)

# the paper's data sizes (688 paired trajectories) and policy batches (implementation table); alignment at
# 100 epochs, batch 256, lr 1e-3 (the paper's recipe, 200 epochs at batch 1024 and lr 5e-5, is the default
# of `unitachand align train` but reaches only a third of this retrieval on our simulator); policy steps
# sized so that `experiment all --full` takes about an hour per training seed on 2 cores (LeRobot's
# per-sample loading, ~2-30 ms, and the ResNet-18 bound it), 20 trials
FULL = Sizes(
    paired_trajectories=688, align_epochs=100, align_batch=256, align_lr=1e-3,
    demos={"softhard": 40, "locating": 60, "compliant": 50, "classification": 100, "oneshot": 40},
    robot_demos=1, robot_weight=20,
    steps={"softhard": 1500, "locating": 400, "compliant": 2000, "classification": 2000, "oneshot": 800},
    batch={"softhard": 20, "locating": 32, "compliant": 32, "classification": 32, "oneshot": 8},
    oneshot_lr=3e-4, oneshot_lr_backbone=1e-4, trials=20, seeds=1,
)
