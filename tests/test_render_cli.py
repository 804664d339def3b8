"""``unitachand render`` / ``demo`` write the figures; bad frame files are refused clearly."""

import json

import matplotlib.image as mpimg
import numpy as np
import pytest

from lerobot_unitachand.cli.main import main


def test_render_writes_maps_masks_atlas_and_hands(tmp_path, capsys):
    assert main(["render", "--out", str(tmp_path), "--resolution", "64"]) == 0
    names = sorted(p.name for p in tmp_path.glob("*.png"))
    assert names == ["atlas.png", "frame0_hands.png", "frame0_uv.png", "frame1_hands.png", "frame1_uv.png",
                     "frame2_hands.png", "frame2_uv.png", "masks.png"]
    image = mpimg.imread(tmp_path / "frame0_uv.png")
    assert image.ndim == 3 and image.shape[0] > 300 and image.std() > 0.05  # a real picture, not blank
    assert "wrote" in capsys.readouterr().out


def test_render_given_frames_and_reject_malformed(tmp_path):
    from lerobot_unitachand.sim.samples import press_frames
    from lerobot_unitachand.tactile.canonical import get_projector

    frames = press_frames(get_projector())
    path = tmp_path / "frames.npz"
    np.savez(path, **{k: v[:1] for k, v in frames.items()})
    assert main(["render", "--out", str(tmp_path / "ok"), "--frames", str(path), "--resolution", "32"]) == 0
    assert (tmp_path / "ok" / "frame0_uv.png").exists() and not (tmp_path / "ok" / "frame1_uv.png").exists()
    bad = {k: v[:1] for k, v in frames.items()}
    bad["inspire_raw"] = bad["inspire_raw"][:, :100]
    np.savez(path, **bad)
    with pytest.raises(ValueError, match=r"inspire_raw must have shape \(K, 1062\), got \(1, 100\)"):
        main(["render", "--out", str(tmp_path / "bad"), "--frames", str(path)])


def test_sample_presses_touch_both_hands_where_pressed():
    from lerobot_unitachand.sim.samples import press_frames
    from lerobot_unitachand.tactile.canonical import get_projector

    projector = get_projector()
    frames = press_frames(projector)
    layout = projector.inspire_layout
    names = list(frames["names"])
    tip = names.index("soft ball on the index fingertip")
    glove = projector.glove_layout
    touched = {glove.sensors[i].region for i in np.flatnonzero(glove.normalize(frames["glove_raw"][tip]) > 0.1)}
    assert touched <= {"index", "bend"} and "index" in touched
    taxels = projector.normalize("inspire", frames["inspire_raw"][tip]) > 0.05
    patches = {layout.patch_of(int(i)).name for i in np.flatnonzero(taxels)}
    assert patches and patches <= {"index_tip", "index_nail"}


@pytest.mark.slow
def test_bench_projection_prints_json(capsys):
    assert main(["bench", "projection", "--json", "--min-seconds", "0.01", "--reference-frames", "1"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert {r["domain"] for r in report["results"]} == {"glove", "inspire"}
    assert report["inspire_cached_over_reference_1024"] > 1
