"""Stock LeRobot discovers our plugin distribution; the UV projection step survives save/load."""

import json
import subprocess
import sys
import textwrap

SCRIPT = textwrap.dedent('''
    import json, sys
    import numpy as np, torch
    from lerobot.utils.import_utils import register_third_party_plugins
    from lerobot.processor import ProcessorStepRegistry, DataProcessorPipeline
    from lerobot.configs import FeatureType, PipelineFeatureType, PolicyFeature

    assert "unitachand_uv_projection" not in ProcessorStepRegistry.list()
    register_third_party_plugins()
    names = ProcessorStepRegistry.list()
    step_cls = ProcessorStepRegistry.get("unitachand_uv_projection")
    step = step_cls(domain="inspire", input_key="observation.inspire.raw", output_key="observation.inspire.uv", output="compact")
    mapper = step_cls(domain="glove", input_key="observation.glove.raw", output_key="observation.glove.uvmap", output="map", resolution=32)
    pipeline = DataProcessorPipeline([step, mapper], name="uv")
    out_dir = sys.argv[1]
    pipeline.save_pretrained(out_dir)
    loaded = DataProcessorPipeline.from_pretrained(out_dir, config_filename="uv.json")
    rng = np.random.default_rng(0)
    batch = {"observation.inspire.raw": torch.tensor(rng.uniform(0, 4095, (2, 1062)), dtype=torch.float32),
             "observation.glove.raw": torch.tensor(rng.uniform(0, 4095, (2, 137)), dtype=torch.float32)}
    a, b = pipeline(dict(batch)), loaded(dict(batch))
    feats = loaded.transform_features({PipelineFeatureType.OBSERVATION: {
        "observation.inspire.raw": PolicyFeature(FeatureType.STATE, (1062,)),
        "observation.glove.raw": PolicyFeature(FeatureType.STATE, (137,))}})[PipelineFeatureType.OBSERVATION]
    print(json.dumps({
        "registered": "unitachand_uv_projection" in names,
        "same_compact": bool(torch.equal(a["observation.inspire.uv"], b["observation.inspire.uv"])),
        "same_map": bool(torch.equal(a["observation.glove.uvmap"], b["observation.glove.uvmap"])),
        "compact_shape": list(b["observation.inspire.uv"].shape), "map_shape": list(b["observation.glove.uvmap"].shape),
        "feature_compact": [str(feats["observation.inspire.uv"].type), list(feats["observation.inspire.uv"].shape)],
        "feature_map": [str(feats["observation.glove.uvmap"].type), list(feats["observation.glove.uvmap"].shape)],
        "config": json.load(open(out_dir + "/uv.json"))["steps"][0],
    }))
''')


def test_fresh_interpreter_discovers_step_and_pipeline_round_trips(tmp_path):
    result = subprocess.run([sys.executable, "-c", SCRIPT, str(tmp_path / "pipe")], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-3000:]
    report = json.loads(result.stdout.strip().splitlines()[-1])
    assert report["registered"]
    assert report["same_compact"] and report["same_map"]
    from lerobot_unitachand.tactile.canonical import get_projector

    dim = get_projector().compact_dim
    assert report["compact_shape"] == [2, dim]
    assert report["map_shape"] == [2, 1, 32, 32]
    assert report["feature_compact"] == ["FeatureType.STATE", [dim]]
    assert report["feature_map"] == ["FeatureType.VISUAL", [1, 32, 32]]
    assert report["config"]["registry_name"] == "unitachand_uv_projection"
    assert report["config"]["config"]["domain"] == "inspire"


def test_bad_step_config_is_rejected():
    import pytest

    from lerobot_unitachand.processor import UVProjectionStep

    with pytest.raises(ValueError, match="unitachand_uv_projection.domain: expected one of"):
        UVProjectionStep(domain="shadow")
    with pytest.raises(ValueError, match="unitachand_uv_projection.output"):
        UVProjectionStep(output="image")
