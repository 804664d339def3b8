"""The Inspire tactile layout YAML, its validation, and the Modbus read plan derived from it."""

import copy

import numpy as np
import pytest
import yaml

from lerobot_unitachand.paths import cfg_file
from lerobot_unitachand.tactile.inspire_layout import (
    LAYOUT_FILE,
    load_inspire_layout,
    modbus_read_plan,
    parse_inspire_layout,
)

# hardware.md §1.3: (name, dds name, byte address, rows, cols)
TABLE = [
    ("pinky_tip", "fingerone_tip_touch", 3000, 3, 3),
    ("pinky_nail", "fingerone_top_touch", 3018, 12, 8),
    ("pinky_pad", "fingerone_palm_touch", 3210, 10, 8),
    ("ring_tip", "fingertwo_tip_touch", 3370, 3, 3),
    ("ring_nail", "fingertwo_top_touch", 3388, 12, 8),
    ("ring_pad", "fingertwo_palm_touch", 3580, 10, 8),
    ("middle_tip", "fingerthree_tip_touch", 3740, 3, 3),
    ("middle_nail", "fingerthree_top_touch", 3758, 12, 8),
    ("middle_pad", "fingerthree_palm_touch", 3950, 10, 8),
    ("index_tip", "fingerfour_tip_touch", 4110, 3, 3),
    ("index_nail", "fingerfour_top_touch", 4128, 12, 8),
    ("index_pad", "fingerfour_palm_touch", 4320, 10, 8),
    ("thumb_tip", "fingerfive_tip_touch", 4480, 3, 3),
    ("thumb_nail", "fingerfive_top_touch", 4498, 12, 8),
    ("thumb_middle", "fingerfive_middle_touch", 4690, 3, 3),
    ("thumb_pad", "fingerfive_palm_touch", 4708, 12, 8),
    ("palm", "palm_touch", 4900, 8, 14),
]


@pytest.fixture(scope="module")
def layout():
    return load_inspire_layout()


@pytest.fixture
def raw():
    with open(cfg_file(LAYOUT_FILE)) as f:
        return yaml.safe_load(f)


def test_default_layout_matches_the_register_table(layout):
    assert [(p.name, p.dds_name, p.address, p.rows, p.cols) for p in layout.patches] == TABLE
    assert layout.n_taxels == 1062
    assert layout.value_range == (0, 4095)
    assert layout.byte_order == "big"
    assert [p.storage for p in layout.patches] == ["row_major"] * 16 + ["column_major"]
    assert layout.patches[-1].end_address == 4900 + 2 * 112


def test_slices_tile_the_tactile_vector(layout):
    starts = [s.start for s in layout.patch_slices.values()]
    stops = [s.stop for s in layout.patch_slices.values()]
    assert starts == [0] + stops[:-1] and stops[-1] == 1062
    assert layout.patch_slices["palm"] == slice(950, 1062)
    assert np.bincount(layout.patch_index).tolist() == [r * c for *_, r, c in TABLE]


def test_patch_lookup(layout):
    assert layout.patch_of(0).name == "pinky_tip"
    assert layout.patch_of(9).name == "pinky_nail"
    assert layout.patch_of(1061).name == "palm"
    assert layout.patch("palm_touch") is layout.patch("palm")
    assert [layout.patch(n).finger for n in ("ring_pad", "thumb_middle", "palm")] == ["ring", "thumb", "palm"]
    with pytest.raises(ValueError, match=r"taxel_index.*\[0, 1062\).*1062"):
        layout.patch_of(1062)
    with pytest.raises(KeyError, match="wrist"):
        layout.patch("wrist")


def test_grid_index_follows_storage_order(layout):
    nail, palm = layout.patch("index_nail"), layout.patch("palm")
    assert nail.grid_index()[:3].tolist() == [[0, 0], [0, 1], [0, 2]]
    assert nail.grid_index()[8].tolist() == [1, 0]
    assert palm.grid_index()[:2].tolist() == [[0, 0], [1, 0]]
    assert palm.grid_index()[8].tolist() == [0, 1]  # TechShare: data fill the palm column by column
    for p in (nail, palm):
        cells = {tuple(rc) for rc in p.grid_index().tolist()}
        assert cells == {(r, c) for r in range(p.rows) for c in range(p.cols)}


def test_read_plan_batches_fingers_and_covers_every_register_once(layout):
    plan = modbus_read_plan(layout)
    assert len(plan) == 11
    assert [names for _, _, names in plan] == [
        ["pinky_tip", "pinky_nail"], ["pinky_pad"], ["ring_tip", "ring_nail"], ["ring_pad"],
        ["middle_tip", "middle_nail"], ["middle_pad"], ["index_tip", "index_nail"], ["index_pad"],
        ["thumb_tip", "thumb_nail"], ["thumb_middle", "thumb_pad"], ["palm"],
    ]
    assert all(count <= 125 for _, count, _ in plan)
    assert [count for _, count, _ in plan] == [105, 80] * 4 + [105, 105, 112]
    registers = np.concatenate([address // 2 + np.arange(count) for address, count, _ in plan])
    assert registers.tolist() == list(range(1500, 1500 + 1062))  # byte addresses 3000.., each once, in order
    for address, count, names in plan:
        assert address == layout.patch(names[0]).address
        assert count == sum(layout.patch(n).n for n in names)


def test_read_plan_respects_a_smaller_limit(layout):
    plan = modbus_read_plan(layout, max_registers=112)
    assert all(count <= 112 for _, count, _ in plan)
    assert sum(count for _, count, _ in plan) == 1062
    with pytest.raises(ValueError, match=r"max_registers.*100.*palm"):
        modbus_read_plan(layout, max_registers=100)


def test_load_from_explicit_path(tmp_path, raw):
    path = tmp_path / "layout.yaml"
    path.write_text(yaml.safe_dump(raw))
    assert load_inspire_layout(path).n_taxels == 1062


@pytest.mark.parametrize(
    "edit, pattern",
    [
        (lambda d: d["patches"][1].update(address=3020), r"pinky_nail.*'address'.*3018.*3020"),
        (lambda d: d["patches"][16].update(rows=7), r"rows/cols.*1062.*1048"),
        (lambda d: d["patches"][2].update(link="pinky_distal"), r"pinky_pad.*'link'.*pinky_distal"),
        (lambda d: d["patches"][2].update(link="pinky_tip"), r"pinky_pad.*'link'.*pinky_tip"),  # a frame, no surface
        (lambda d: d["patches"][0].update(rows=0), r"pinky_tip.*'rows'.*>= 1.*0"),
        (lambda d: d["patches"][0].update(cols=2.5), r"pinky_tip.*'cols'.*int"),
        (lambda d: d["patches"][16].update(storage="zigzag"), r"palm.*'storage'.*row_major.*zigzag"),
        (lambda d: d["patches"][16].update(face="dorsal"), r"palm.*'face'.*palmar.*dorsal"),
        (lambda d: d["patches"][4].update(pitch=[0.002, -0.001]), r"ring_nail.*'pitch'.*positive"),
        (lambda d: d["patches"][4].update(centre_offset=[0, 0, 0.001]), r"ring_nail.*'centre_offset'.*normal"),
        (lambda d: d["patches"][4].update(row_axis="+z"), r"ring_nail.*row_axis/col_axis.*perpendicular"),
        (lambda d: d["patches"][4].update(col_axis="-y"), r"ring_nail.*row_axis/col_axis"),
        (lambda d: d["patches"][5].pop("dds_name"), r"ring_pad.*missing.*dds_name"),
        (lambda d: d["patches"][5].update(colour="red"), r"ring_pad.*unknown.*colour"),
        (lambda d: d["patches"][3].update(name="pinky_tip"), r"name/dds_name.*unique.*pinky_tip"),
        (lambda d: d.update(value_range=[4095, 0]), r"value_range"),
        (lambda d: d.update(byte_order="middle"), r"byte_order.*'big' or 'little'.*middle"),
        (lambda d: d.update(patches=[]), r"non-empty 'patches'"),
    ],
)
def test_validation_names_patch_and_field(raw, edit, pattern):
    data = copy.deepcopy(raw)
    edit(data)
    with pytest.raises(ValueError, match=pattern):
        parse_inspire_layout(data)
