"""The paper's three result tables as data: every cell's task, method, training data, config and evaluation.

Methods map onto the ready ``lerobot-train`` configs in ``policies/configs/`` (one file per task and tactile
representation); the paper's numbers sit beside each cell for the report.
"""

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Evaluation:
    """One ``lerobot-eval`` run: env type, domain, extra env options, the column label in the report."""

    env_type: str
    domain: str
    label: str
    options: tuple[tuple[str, str], ...] = ()


@dataclass(frozen=True)
class Cell:
    table: str
    row: str  # the task (and evaluation set) as the paper's table names it
    method: str
    config: str  # policies/configs/<config>.json
    data: str  # "human" (zero-shot), "robot" (robot data only) or "mixed" (human + one robot demonstration)
    task: str  # the demos task: softhard, locating, compliant, classification, oneshot
    evaluations: tuple[Evaluation, ...]
    paper: dict = field(default_factory=dict)  # evaluation label (or "*": every one) -> the paper's number (%)

    @property
    def key(self) -> str:
        return f"{self.table}/{self.task}/{self.config}"


def _robot(env: str, label: str = "robot", **options) -> Evaluation:
    return Evaluation(env, "robot", label, tuple(sorted(options.items())))


SOFTHARD_EVALS = (_robot("unitachand_softhard", "seen objects", objects="seen"), _robot("unitachand_softhard", "unseen objects", objects="unseen"))
CLASSIFICATION_EVALS = (Evaluation("unitachand_classification", "human", "human validation set"),
                        _robot("unitachand_classification", "robot test set"))

TABLES: dict[str, tuple[Cell, ...]] = {
    "table1": (
        Cell("table1", "SoftHardPickPlace", "PatchMatch", "softhard_patchmatch", "human", "softhard", SOFTHARD_EVALS, {"*": 25.0}),
        Cell("table1", "SoftHardPickPlace", "UV-Direct", "softhard_uv_direct", "human", "softhard", SOFTHARD_EVALS, {"*": 85.0}),
        Cell("table1", "ObjectLocating", "PatchMatch", "locating_patchmatch", "human", "locating", (_robot("unitachand_locating"),), {"robot": 55.0}),
        Cell("table1", "ObjectLocating", "UV-Direct", "locating_uv_direct", "human", "locating", (_robot("unitachand_locating"),), {"robot": 100.0}),
    ),
    "table2": (
        Cell("table2", "CompliantControl", "PatchMatch", "compliant_patchmatch", "human", "compliant", (_robot("unitachand_compliant"),), {"robot": 10.0}),
        Cell("table2", "CompliantControl", "UV-Direct", "compliant_uv_direct", "human", "compliant", (_robot("unitachand_compliant"),), {"robot": 36.0}),
        Cell("table2", "CompliantControl", "UniTacHand", "compliant_unitachand", "human", "compliant", (_robot("unitachand_compliant"),), {"robot": 40.0}),
        Cell("table2", "ObjectClassification", "PatchMatch", "classification_patchmatch", "human", "classification", CLASSIFICATION_EVALS,
             {"human validation set": 43.2, "robot test set": 15.7}),
        Cell("table2", "ObjectClassification", "UV-Direct", "classification_uv_direct", "human", "classification", CLASSIFICATION_EVALS,
             {"human validation set": 71.6, "robot test set": 18.9}),
        Cell("table2", "ObjectClassification", "UniTacHand", "classification_unitachand", "human", "classification", CLASSIFICATION_EVALS,
             {"human validation set": 59.5, "robot test set": 38.6}),
    ),
    "table3": (
        Cell("table3", "One-shot manipulation", "R-Visual-Only", "oneshot_r_visual_only", "robot", "oneshot", (_robot("unitachand_oneshot"),), {"robot": 43.3}),
        Cell("table3", "One-shot manipulation", "R-Visual-Tactile", "oneshot_r_visual_tactile", "robot", "oneshot", (_robot("unitachand_oneshot"),), {"robot": 50.0}),
        Cell("table3", "One-shot manipulation", "PatchMatch", "oneshot_patchmatch", "mixed", "oneshot", (_robot("unitachand_oneshot"),), {"robot": 56.7}),
        Cell("table3", "One-shot manipulation", "UV-Direct", "oneshot_uv_direct", "mixed", "oneshot", (_robot("unitachand_oneshot"),), {"robot": 63.3}),
        Cell("table3", "One-shot manipulation", "UniTacHand", "oneshot_unitachand", "mixed", "oneshot", (_robot("unitachand_oneshot"),), {"robot": 73.3}),
    ),
}


def cells(tables: str) -> tuple[Cell, ...]:
    """The cells of ``tables``: one table name, several joined by commas, or ``all``."""
    names = list(TABLES) if tables == "all" else tables.split(",")
    unknown = [n for n in names if n not in TABLES]
    if unknown or not names:
        raise ValueError(f"tables: expected names among {[*TABLES, 'all']} (comma-separated), got {tables!r}")
    return tuple(c for n in dict.fromkeys(names) for c in TABLES[n])


def needs_encoder(cell: Cell) -> bool:
    return cell.config.endswith("_unitachand")
