"""The dataset card and a push through LeRobot's push_to_hub, with the Hub mocked (nothing leaves the machine)."""

import shutil
from pathlib import Path
from unittest import mock

import lerobot.datasets.lerobot_dataset as lerobot_dataset
import yaml
from huggingface_hub import DatasetCard
from huggingface_hub.utils import filter_repo_objects

from lerobot_unitachand.datasets import push_dataset


def _card_header(text: str) -> dict:
    return yaml.safe_load(text.split("---")[1])


def test_card_describes_the_dataset(written, projector):
    root, _ = written["paired"]
    text = (root / "README.md").read_text()
    header = _card_header(text)
    assert header["license"] == "apache-2.0" and header["task_categories"] == ["robotics"]
    assert header["tags"] == ["LeRobot", "unitachand", "tactile"]
    meta = projector.metadata()
    for fact in ["A UniTacHand **paired** dataset", "**FPS:** 40", "**Episodes / frames:** 3 / 18",
                 "train 2 episodes (11 frames), val 1 episodes (7 frames)", f"hand `{meta['hand_id']}`",
                 f"D = {meta['compact_dim']}", f"fingerprint `{meta['fingerprint']}`",
                 "| `observation.inspire.raw` | float32 | (1062,) | Raw Inspire taxel readings",
                 "| 0 | obj0 | cat0 | 2 |", '"codebase_version": "v3.0"']:
        assert fact in text, fact


def test_card_lists_cameras(written):
    text = (written["robot"][0] / "README.md").read_text()
    assert "| `observation.images.wrist` | video | (32, 32, 3) | RGB camera frames" in text


def test_push_uploads_the_folder_with_our_meta_and_card(written, tmp_path):
    root = tmp_path / "ds"
    shutil.copytree(written["human"][0], root)
    pushed = []
    with (mock.patch.object(lerobot_dataset, "HfApi") as api,
          mock.patch.object(DatasetCard, "push_to_hub", autospec=True,
                            side_effect=lambda card, **kw: pushed.append((card.content, kw)))):
        push_dataset(root, "lab/unitachand-human", private=True)
    hub = api.return_value
    hub.create_repo.assert_called_once_with(repo_id="lab/unitachand-human", private=True, repo_type="dataset", exist_ok=True)
    upload = hub.upload_folder.call_args.kwargs
    assert (upload["repo_id"], Path(upload["folder_path"]), upload["repo_type"]) == ("lab/unitachand-human", root, "dataset")
    files = [str(p.relative_to(root)) for p in root.rglob("*") if p.is_file()]
    uploaded = set(filter_repo_objects(files, allow_patterns=upload["allow_patterns"],
                                       ignore_patterns=upload["ignore_patterns"]))
    assert {"meta/unitachand.json", "meta/unitachand/glove_layout.yaml", "meta/unitachand/inspire_layout.yaml",
            "meta/unitachand/shape_fit.json", "meta/info.json", "meta/stats.json", "README.md"} <= uploaded
    assert any(f.startswith("data/") for f in uploaded)
    [(content, kwargs)] = pushed
    assert kwargs == {"repo_id": "lab/unitachand-human", "repo_type": "dataset", "revision": None}
    assert "A UniTacHand **human** dataset" in content and "visualize_dataset?path=lab/unitachand-human" in content
    assert _card_header(content)["tags"] == ["LeRobot", "unitachand", "tactile"]
    assert (root / "README.md").read_text() == content  # the uploaded README is the pushed card
    hub.create_tag.assert_called_once_with("lab/unitachand-human", tag="v3.0", revision=None, repo_type="dataset")
