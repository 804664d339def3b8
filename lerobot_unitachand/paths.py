"""Where shipped data files live.

The sensor layouts, schemas and fitted shapes are plain files in the repository's ``datasets_cfg/`` so that
users can read and edit them (the package is installed editable from the repository). ``UNITACHAND_CFG_DIR``
points elsewhere, e.g. at a lab's own copy.
"""

import os
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent
REPO_DIR = PACKAGE_DIR.parent


def cfg_dir() -> Path:
    return Path(os.environ.get("UNITACHAND_CFG_DIR", REPO_DIR / "datasets_cfg"))


def cfg_file(name: str) -> Path:
    path = cfg_dir() / name
    if not path.exists():
        raise FileNotFoundError(f"data file {name!r} not found in {cfg_dir()} (set UNITACHAND_CFG_DIR?)")
    return path


def cache_dir() -> Path:
    """Disk cache for derived artefacts (projection operators); safe to delete."""
    path = Path(os.environ.get("UNITACHAND_CACHE_DIR", Path.home() / ".cache" / "unitachand"))
    path.mkdir(parents=True, exist_ok=True)
    return path
