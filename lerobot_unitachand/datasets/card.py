"""The dataset card (``README.md``): LeRobot's card template, with a UniTacHand description.

The same keyword arguments feed the local ``README.md`` and LeRobot's ``push_to_hub`` (which regenerates the
card on upload), so the card on the Hub is the one written next to the data.
"""

from pathlib import Path

from huggingface_hub import DatasetCard
from lerobot.datasets.io_utils import load_info
from lerobot.datasets.utils import create_lerobot_dataset_card

from lerobot_unitachand.datasets.meta import read_meta
from lerobot_unitachand.datasets.schema import CAMERA_PREFIX, load_schema

CARD_TAGS = ["unitachand", "tactile"]  # LeRobot prepends "LeRobot"
PAPER = "UniTacHand: unified spatio-tactile representation for human-to-robot hand skill transfer (Zhang et al., 2025)"


def card_kwargs(root: str | Path) -> dict:
    """The card-template fields we fill (``dataset_description``, ``paper``), from the dataset's metadata."""
    root = Path(root)
    meta, info = read_meta(root), load_info(root)
    return {"dataset_description": _description(meta, info.features, info.total_frames), "paper": PAPER}


def build_card(root: str | Path, repo_id: str, license: str = "apache-2.0") -> DatasetCard:
    return create_lerobot_dataset_card(tags=CARD_TAGS, dataset_info=load_info(Path(root)), license=license,
                                       repo_id=repo_id, **card_kwargs(root))


def write_card(root: str | Path, repo_id: str, license: str = "apache-2.0") -> Path:
    path = Path(root) / "README.md"
    build_card(root, repo_id, license).save(path)
    return path


def _description(meta: dict, features: dict, total_frames: int) -> str:
    schema = load_schema(meta["kind"])
    proj, episodes = meta["projection"], meta["episodes"]
    splits = ", ".join(f"{name} {len(ids)} episodes ({sum(episodes[i]['length'] for i in ids)} frames)"
                       for name, ids in meta["split"].items())
    rows = []
    for key, ft in features.items():
        spec = schema.features.get(key)
        if spec is not None or key.startswith(CAMERA_PREFIX):
            text = spec.description if spec else schema.camera_description
            rows.append(f"| `{key}` | {ft['dtype']} | {tuple(ft['shape'])} | {text} |")
    objects = [f"| {oid} | {o['name'] or '-'} | {o['category'] or '-'} | {len(o['episodes'])} |"
               for oid, o in sorted(meta["objects"].items(), key=lambda kv: int(kv[0]))]
    return "\n".join([
        f"A UniTacHand **{meta['kind']}** dataset: {schema.description}",
        "",
        f"- **Format:** LeRobot v3 + `meta/unitachand.json` (format {meta['format']} v{meta['format_version']})",
        f"- **FPS:** {meta['fps']}",
        f"- **Episodes / frames:** {len(episodes)} / {total_frames}",
        f"- **Splits:** {splits}",
        f"- **Projection:** hand `{proj['hand_id']}`, compact UV dimension D = {proj['compact_dim']}, "
        f"fingerprint `{proj['fingerprint']}` (layouts copied in `meta/unitachand/`)",
        *([f"- **Mix:** {meta['mix']['summary']}"] if "mix" in meta else []),
        "",
        "### Tactile schema",
        "",
        "| key | dtype | shape | description |",
        "|---|---|---|---|",
        *rows,
        "",
        "### Objects",
        "",
        "| object_id | name | category | episodes |",
        "|---|---|---|---|",
        *objects,
    ])
