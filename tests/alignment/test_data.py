import pytest
import torch

from lerobot_unitachand.alignment import ModelConfig
from lerobot_unitachand.alignment.train import train

from align_synthetic import make_paired, tiny_config


def _set(**fields):
    def edit(data):
        for name, value in fields.items():
            setattr(data, name, value(data) if callable(value) else value)
    return edit


def _nan_glove(data):
    data.glove = data.glove.clone()
    data.glove[5, 3] = float("nan")


BAD = [
    (_set(robot=None), r"PairedTensors\.robot is missing \(expected a float tensor of shape \(800, 1062\)\)"),
    (_set(robot=lambda d: d.robot[:-1]), r"robot has 799 frames but glove has 800"),
    (_set(uv_robot=lambda d: torch.zeros(800, 101)), r"uv_robot has shape \(800, 101\), expected \(800, 100\)"),
    (_set(human_pose=lambda d: d.human_pose.view(800, 20, 3)), r"human_pose has shape \(800, 20, 3\), expected \(800, 60\)"),
    (_set(uv_mask_human=lambda d: torch.ones(99, dtype=torch.bool)), r"uv_mask_human must be a bool tensor of shape \(100,\)"),
    (_set(uv_mask_robot=lambda d: torch.zeros(100, dtype=torch.bool)), r"uv_mask_robot selects no UV cell"),
    (_set(is_val=lambda d: torch.ones(800, dtype=torch.bool)), r"training split is empty"),
    (_set(is_val=lambda d: torch.zeros(800, dtype=torch.bool)), r"validation split is empty"),
    (_set(trajectory=lambda d: d.trajectory[:10]), r"trajectory must have shape \(800,\)"),
    (_nan_glove, r"glove has 1 NaN/inf values \(first at frame 5\)"),
    (_set(robot=lambda d: d.robot * 4095), r"robot must lie in \[0, 1\]"),
    (_set(glove=lambda d: d.glove.long()), r"glove must be a float tensor"),
]


@pytest.mark.parametrize(("edit", "message"), BAD)
def test_bad_inputs_name_the_field(edit, message, tmp_path):
    data = make_paired()
    edit(data)
    with pytest.raises(ValueError, match=message):
        data.validate(ModelConfig())
    with pytest.raises(ValueError, match=message):
        train(tiny_config(), data, tmp_path)
    assert not any(tmp_path.iterdir()), "nothing may be written before the inputs are checked"


def test_uv_cnn_needs_uv_images():
    with pytest.raises(ValueError, match=r"uvmap_human is missing .*\(800, 16, 16\)"):
        make_paired().validate(ModelConfig(tactile_stream="uv_cnn", uv_image_size=16))
    make_paired(uvmap_size=16).validate(ModelConfig(tactile_stream="uv_cnn", uv_image_size=16))


@pytest.mark.parametrize(("edit", "message"), [
    (lambda s: s.robot_patches[-1].update(offset=1000), r"robot_patches\[16\] .* does not fit"),
    (lambda s: s.robot_patches[1].update(offset=0), r"robot_patches\[1\] \('pinky_nail'\) overlaps"),
    (lambda s: s.glove_regions["palm"].append(137), r"glove_regions\['palm'\] has indices outside \[0, 137\)"),
    (lambda s: s.finger_groups["thumb"].pop("robot_pose"), r"finger_groups\['thumb'\] lacks \['robot_pose'\]"),
    (lambda s: s.robot_patches[0].update(storage="zigzag"), r"robot_patches\[0\].storage must be"),
])
def test_bad_structure_names_the_entry(structure, edit, message):
    edit(structure)
    with pytest.raises(ValueError, match=message):
        structure.validate()


def test_structure_round_trips_through_json(structure):
    import json

    from lerobot_unitachand.alignment import AlignStructure

    assert AlignStructure.from_dict(json.loads(json.dumps(structure.to_dict()))) == structure
