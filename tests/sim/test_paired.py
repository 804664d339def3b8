"""The paired simulator: determinism, physics reaching the readings, the paired CLI, resume and viz."""

import json
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from sklearn.linear_model import LogisticRegression
from sklearn.model_selection import cross_val_score
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler

from lerobot_unitachand.cli.main import main
from lerobot_unitachand.sim.episode import EpisodeSpec, PairedSimulator
from lerobot_unitachand.sim.objects import load_object_library
from lerobot_unitachand.sim.paired import plan
from lerobot_unitachand.tactile.canonical import get_projector


@pytest.fixture(scope="module")
def sim():
    return PairedSimulator(get_projector(), load_object_library())


def _hold_features(sim, names, per_object, grasp="power", seed=0):
    """Mean normalised glove reading over the middle third of each demonstration (the hold)."""
    projector, rng = sim.projector, np.random.default_rng(seed)
    X, which = [], []
    for k, name in enumerate(names):
        for i in range(per_object):
            betas = tuple(np.clip(rng.normal(0, 0.8, 10), -2, 2))
            orientation = str(rng.choice(["palm_up", "palm_side", "palm_down"]))
            frames = sim.run(EpisodeSpec(i, 1000 * k + i + seed, name, grasp, 0, betas, orientation, "train"))["frames"]
            glove = projector.normalize("glove", frames["observation.glove.raw"])
            X.append(glove[len(glove) // 3 : 2 * len(glove) // 3].mean(0))
            which.append(k)
    return np.array(X), np.array(which)


def _probe_accuracy(X, y) -> float:
    """Cross-validated accuracy of a standardised, L2-regularised linear probe."""
    probe = make_pipeline(StandardScaler(), LogisticRegression(alpha=10.0, max_iter=5000))  # alpha = 1/C
    return float(cross_val_score(probe, X, y, cv=4).mean())


def test_same_seed_same_demonstration(sim):
    library = sim.library
    specs = plan(5, 3, library)
    assert specs == plan(5, 3, library)
    a, b = sim.run(specs[2]), sim.run(specs[2])
    assert a["meta"] == b["meta"]
    for key in a["frames"]:
        np.testing.assert_array_equal(a["frames"][key], b["frames"][key])
    other = sim.run(plan(5, 4, library)[2])
    assert other["meta"]["object"] != a["meta"]["object"] or not np.array_equal(other["frames"]["action"], a["frames"]["action"])


def test_plan_splits_by_object_within_each_category():
    library = load_object_library()
    specs = plan(688, 0, library)
    split = {}
    for s in specs:
        assert split.setdefault(s.object, s.split) == s.split  # an object is wholly train or wholly val
    val = [o for o, s in split.items() if s == "val"]
    assert 0.2 < len(val) / len(split) < 0.4
    for category in {library.get(o).category for o in split}:
        assert {split[o] for o in split if library.get(o).category == category} == {"train", "val"}
    assert len(specs) == 688 and sum(s.split == "val" for s in specs) / 688 == pytest.approx(0.3, abs=0.08)


def test_soft_and_hard_are_separable_from_human_touch(sim):
    """A linear probe on the glove alone tells soft from hard (labels from stiffness only).
    Measured with these settings: 0.80 cross-validated accuracy (chance 0.5)."""
    library = sim.library
    objects = library.subset("softhard_seen") + library.subset("softhard_unseen")
    X, which = _hold_features(sim, [o.name for o in objects], 8)
    accuracy = _probe_accuracy(X, np.array([objects[k].softness == "soft" for k in which]))
    assert accuracy >= 0.7, accuracy


def test_empty_and_full_bottles_are_separable_from_human_touch(sim):
    """Same geometry and colour; only mass (and the water's stiffness) differ. Measured: 0.81 (chance 0.5)."""
    names = [o.name for pair in sim.library.bottle_pairs() for o in pair]
    X, which = _hold_features(sim, names, 8, seed=1)
    accuracy = _probe_accuracy(X, which % 2)
    assert accuracy >= 0.68, accuracy


def test_paired_domains_differ_yet_correlate_after_projection(paired_dataset):
    from lerobot_unitachand.datasets.reader import load_paired_arrays

    arrays = load_paired_arrays(paired_dataset)
    uh, ur = arrays["uv_human"], arrays["uv_robot"]
    both = (uh.sum(1) > 1) & (ur.sum(1) > 1)
    assert both.mean() > 0.15  # both hands touch in a good share of the frames
    paired = np.mean([np.corrcoef(a, b)[0, 1] for a, b in zip(uh[both], ur[both])])
    shuffled = np.random.default_rng(0).permutation(np.flatnonzero(both))
    unpaired = np.mean([np.corrcoef(a, b)[0, 1] for a, b in zip(uh[both], ur[shuffled])])
    # measured on this fixture: paired ≈ 0.25-0.3, shuffled ≈ 0.07-0.13
    assert paired > unpaired + 0.08, (paired, unpaired)
    assert np.abs(uh[both] - ur[both]).mean() > 0.01  # visibly different maps
    load = np.corrcoef(uh.sum(1), ur.sum(1))[0, 1]
    assert load > 0.5, load  # both hands are loaded and unloaded together


def test_paired_dataset_is_a_lerobot_dataset_with_our_meta(paired_dataset):
    from lerobot.datasets import LeRobotDataset

    meta = json.loads((paired_dataset / "meta" / "unitachand.json").read_text())
    assert meta["kind"] == "paired" and meta["fps"] == 40 and meta["demonstrations"] == 36
    assert meta["generator"]["seed"] == 7 and set(meta["split"]) == {"train", "val"}
    ds = LeRobotDataset("local/unitachand_paired", root=paired_dataset)
    assert ds.meta.total_episodes == len(meta["episodes"])
    item = ds[0]
    assert item["observation.glove.raw"].shape == (137,) and item["observation.inspire.raw"].shape == (1062,)
    demos = sum(len(e["demonstrations"]) for e in meta["episodes"])
    assert demos == 36
    timestamps = np.array([float(ds[i]["timestamp"]) for i in range(5)])
    np.testing.assert_allclose(np.diff(timestamps), 1 / 40, atol=1e-6)


def test_interrupted_generation_resumes_and_never_looks_complete(tmp_path):
    out = tmp_path / "paired"
    cmd = [sys.executable, "-m", "lerobot_unitachand.cli.main", "sim", "paired", "--trajectories", "12", "--seed", "2", "--out", str(out)]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))  # even if ours is ignored
    stage = tmp_path / "paired.stage"
    deadline = time.monotonic() + 240
    while time.monotonic() < deadline and len(list(stage.glob("episode_*"))) < 3:
        time.sleep(0.2)
    proc.send_signal(signal.SIGINT)
    output = proc.communicate(timeout=120)[0]
    assert "interrupted" in output and "rerun the same command to resume" in output
    assert not out.exists()
    staged = len(list(stage.glob("episode_*")))
    assert 3 <= staged < 12
    result = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr[-2000:]
    assert out.exists() and not stage.exists()
    assert json.loads((out / "meta" / "unitachand.json").read_text())["demonstrations"] == 12


def test_a_different_run_is_not_mixed_into_a_stage(tmp_path):
    out = tmp_path / "paired"
    stage = tmp_path / "paired.stage"
    stage.mkdir()
    (stage / "request.json").write_text(json.dumps({"trajectories": 99, "fps": 40, "seed": 0}))
    with pytest.raises(SystemExit, match="holds demonstrations of a different run"):
        main(["sim", "paired", "--trajectories", "4", "--out", str(out)])
    with pytest.raises(SystemExit, match="already exists"):
        main(["sim", "paired", "--trajectories", "4", "--out", str(tmp_path)])


def test_viz_draws_an_episode(paired_dataset, tmp_path):
    import matplotlib.image as mpimg

    out = tmp_path / "episode.png"
    assert main(["viz", str(paired_dataset), "--episode", "1", "--out", str(out)]) == 0
    image = mpimg.imread(out)
    assert image.shape[0] > 600 and image.shape[1] > 900 and image.std() > 0.05
    with pytest.raises(SystemExit, match="--episode 999"):
        main(["viz", str(paired_dataset), "--episode", "999", "--out", str(out)])
