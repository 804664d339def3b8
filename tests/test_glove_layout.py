"""Glove layout: the shipped 137-sensor annotation, its validation and calibration."""

import copy

import numpy as np
import pytest
import yaml

from lerobot_unitachand.hand import load_hand
from lerobot_unitachand.paths import cfg_file
from lerobot_unitachand.tactile.glove_annotation import annotate
from lerobot_unitachand.tactile.glove_layout import DEFAULT_GLOVE_LAYOUT, load_glove_layout, parse_glove_layout


@pytest.fixture(scope="module")
def shipped():
    return yaml.safe_load(cfg_file(DEFAULT_GLOVE_LAYOUT).read_text())


def test_shipped_layout_has_137_sensors_in_seven_regions():
    hand = load_hand()
    layout = load_glove_layout(n_vertices=hand.n_vertices, hand_id=hand.hand_id)
    counts = {r: len(ids) for r, ids in layout.region_indices().items()}
    assert counts == {"thumb": 12, "index": 16, "middle": 16, "ring": 16, "pinky": 12, "palm": 50, "bend": 15}
    assert layout.n_sensors == 137
    assert sorted(i for ids in layout.region_indices().values() for i in ids) == list(range(137))


def test_shipped_layout_is_the_generator_output(shipped):
    assert shipped == annotate()


def test_sensors_sit_on_the_palmar_side_of_their_region():
    hand = load_hand()
    layout = load_glove_layout()
    side = hand.vertex_side[layout.corners]  # corners on lateral lines count as 0
    assert (side >= 0).all() and (side.max(1) == 1).all()
    for sensor in layout.sensors:
        regions = {hand.region_names[r] for r in hand.vertex_region[list(sensor.corners)]}
        if sensor.region == "palm":
            assert regions == {"palm"}
        elif sensor.region != "bend":
            assert all(r.startswith(sensor.region) for r in regions), (sensor.name, regions)


@pytest.mark.parametrize(("mutate", "message"), [
    (lambda d: d["sensors"][3].update(corners=[1, 2, 3, 99999]), r"sensors\[3\].*corners .* vertex ids in \[0, 1176\)"),
    (lambda d: d["sensors"][5].update(corners=[1, 1, 2, 3]), r"sensors\[5\].*4 distinct vertex ids"),
    (lambda d: d["sensors"][0].update(corners=[1, 2, 3]), r"sensors\[0\].*corners must be 4 integer vertex ids"),
    (lambda d: d["sensors"][7].update(region="wrist"), r"sensors\[7\].*region 'wrist' is not one of regions"),
    (lambda d: d["sensors"][2].update(calibration=[100, 50]), r"sensors\[2\].*calibration: expected lo < hi"),
    (lambda d: d["sensors"][1].pop("calibration"), r"sensors\[1\].*missing field 'calibration'"),
    (lambda d: d["sensors"][9].update(name=d["sensors"][8]["name"]), r"sensors\[9\].*duplicate sensor name"),
    (lambda d: d.pop("hand_id"), r"missing field 'hand_id'"),
    (lambda d: d.update(hand_id="mano-123"), r"annotated on hand 'mano-123' but the hand in use is 'openhand-v1'"),
])
def test_bad_layouts_name_the_entry_and_field(shipped, mutate, message):
    data = copy.deepcopy(shipped)
    mutate(data)
    with pytest.raises(ValueError, match=message):
        parse_glove_layout(data, "test.yaml", n_vertices=1176, hand_id="openhand-v1")


def test_calibration_maps_to_unit_range_and_clips(shipped):
    data = copy.deepcopy(shipped)
    data["sensors"][0]["calibration"] = [100, 1100]
    layout = parse_glove_layout(data)
    raw = np.full(137, 600.0)
    raw[1] = 4095.0
    x = layout.normalize(raw)
    assert x.dtype == np.float32 and x.shape == (137,)
    assert x[0] == pytest.approx(0.5)
    assert x[1] == pytest.approx(1.0)
    assert layout.normalize(np.full((2, 137), 50.0))[:, 0].tolist() == [0.0, 0.0]  # below the baseline clips to 0


@pytest.mark.parametrize(("raw", "error", "message"), [
    (np.zeros(136), ValueError, r"glove: expected shape \(\.\.\., 137\), got \(136,\)"),
    (np.array(["a"] * 137), TypeError, "glove: expected a numeric array, got dtype <U1"),
    (np.r_[np.zeros(136), np.nan], ValueError, r"glove: contains NaN or inf \(first at index \(136,\)\)"),
    (np.r_[np.zeros(136), -1.0], ValueError, r"glove: values must lie in \[0, 4095\], got range \[-1, 0\]"),
    (np.r_[np.zeros(136), 5000.0], ValueError, r"glove: values must lie in \[0, 4095\], got range \[0, 5000\]"),
])
def test_bad_frames_are_rejected_with_the_reason(raw, error, message):
    with pytest.raises(error, match=message):
        load_glove_layout().normalize(raw)
