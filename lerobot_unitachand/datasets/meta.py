"""``meta/unitachand.json`` and ``meta/unitachand/``: what makes a LeRobot dataset a UniTacHand one.

The JSON records the kind, the projection metadata and per-episode provenance/splits; the folder holds copies
of the layout files the data were projected with, so that the dataset can be projected again later even if
the repository's copies change.
"""

import json
from pathlib import Path

from lerobot_unitachand.paths import cfg_file
from lerobot_unitachand.tactile.canonical import ProjectionConfig, TactileProjector, get_projector
from lerobot_unitachand.tactile.glove_layout import DEFAULT_GLOVE_LAYOUT
from lerobot_unitachand.tactile.inspire_layout import LAYOUT_FILE
from lerobot_unitachand.tactile.shape_fit import DEFAULT_SHAPE_FIT

FORMAT = "unitachand"
FORMAT_VERSION = 1
META_FILE = "meta/unitachand.json"
LAYOUT_DIR = "meta/unitachand"
# ProjectionConfig field -> (copied file name, shipped default)
LAYOUT_FILES = {"glove_layout": ("glove_layout.yaml", DEFAULT_GLOVE_LAYOUT),
                "inspire_layout": ("inspire_layout.yaml", LAYOUT_FILE),
                "shape_fit": ("shape_fit.json", DEFAULT_SHAPE_FIT)}
KINDS = ("paired", "human", "robot", "mixed")


def copy_layouts(root: Path, projector: TactileProjector) -> None:
    """Copy the projector's glove layout, Inspire layout and shape fit into ``<root>/meta/unitachand/``."""
    folder = root / LAYOUT_DIR
    folder.mkdir(parents=True, exist_ok=True)
    for field, (name, default) in LAYOUT_FILES.items():
        source = getattr(projector.config, field) or cfg_file(default)
        (folder / name).write_text(Path(source).read_text())


def dataset_projection_config(root: str | Path) -> ProjectionConfig:
    """The projection config that reproduces a dataset's projection from its own copies of the layouts."""
    root = Path(root)
    recorded = read_meta(root)["projection"]["projection_config"]
    paths = {field: str(root / LAYOUT_DIR / name) for field, (name, _) in LAYOUT_FILES.items()}
    return ProjectionConfig.from_dict({**recorded, **paths})


def portable_projection_config(root: str | Path) -> ProjectionConfig:
    """The shipped projection when it projects like the dataset did (nothing tied to the dataset's folder),
    else :func:`dataset_projection_config`. For what outlives the dataset: policies, derived datasets."""
    if get_projector().metadata()["fingerprint"] == read_meta(root)["projection"]["fingerprint"]:
        return ProjectionConfig()
    return dataset_projection_config(root)


def write_meta(root: Path, meta: dict) -> None:
    (root / META_FILE).write_text(json.dumps(meta, indent=2) + "\n")


def read_meta(root: str | Path, kind: str | None = None) -> dict:
    """Read and check ``meta/unitachand.json``; ``kind`` additionally requires that kind."""
    root = Path(root)
    if not (root / "meta" / "info.json").exists():
        raise FileNotFoundError(f"{root} is not a LeRobot dataset (no meta/info.json)")
    path = root / META_FILE
    if not path.exists():
        raise ValueError(f"{root} is not a UniTacHand dataset: {META_FILE} is missing (a plain LeRobot dataset? "
                         "convert a stock lerobot-record dataset with lerobot_unitachand.datasets.convert_recorded)")
    meta = json.loads(path.read_text())
    if meta.get("format") != FORMAT:
        raise ValueError(f"{path}: format: expected {FORMAT!r}, got {meta.get('format')!r}")
    if meta.get("format_version") != FORMAT_VERSION:
        raise ValueError(f"{path}: format_version: expected {FORMAT_VERSION} (this lerobot-unitachand), "
                         f"got {meta.get('format_version')!r}")
    if meta.get("kind") not in KINDS:
        raise ValueError(f"{path}: kind: expected one of {list(KINDS)}, got {meta.get('kind')!r}")
    if kind is not None and meta["kind"] != kind:
        raise ValueError(f"{root}: expected a {kind!r} dataset, got kind {meta['kind']!r}")
    return meta
