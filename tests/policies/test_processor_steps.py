"""The tactile representation steps: per-frame domain routing, saved weights, the checks they make."""

import numpy as np
import pytest
import torch
from lerobot.processor import DataProcessorPipeline

from lerobot_unitachand.alignment.artifact import load_encoder
from lerobot_unitachand.datasets.convert import default_name_map
from lerobot_unitachand.processor import (DomainSelectStep, PatchMatchStep, RawTactileStep, StateSplitStep,
                                          TactileEncoderStep, UVProjectionStep, state_split_plan)
from lerobot_unitachand.tactile.canonical import get_projector
from lerobot_unitachand.tactile.patchmatch import PatchMatch


@pytest.fixture
def mixed_batch():
    rng = np.random.default_rng(0)
    f32 = lambda x: torch.as_tensor(x, dtype=torch.float32)  # noqa: E731
    return {"observation.glove.raw": f32(rng.uniform(0, 4095, (4, 137))),
            "observation.glove.pose": f32(rng.normal(0, 0.05, (4, 60))),
            "observation.inspire.raw": f32(rng.uniform(0, 4095, (4, 1062))),
            "observation.inspire.joints": f32(rng.uniform(0, 1.5, (4, 6))),
            "observation.domain": torch.tensor([[0], [1], [1], [0]])}


def test_encoder_step_routes_each_frame_through_its_domain_encoder_and_saves_bit_exact(encoder_dir, mixed_batch, tmp_path):
    step = TactileEncoderStep(encoder_path=str(encoder_dir))
    z = step(_transition(mixed_batch))["observation"]["observation.tactile"]
    model, p = load_encoder(encoder_dir).model, get_projector()
    with torch.no_grad():
        z_h = model.forward_human(torch.as_tensor(p.normalize("glove", mixed_batch["observation.glove.raw"])),
                                  mixed_batch["observation.glove.pose"]).z
        z_r = model.forward_robot(torch.as_tensor(p.normalize("inspire", mixed_batch["observation.inspire.raw"])),
                                  mixed_batch["observation.inspire.joints"]).z
    expected = torch.where(mixed_batch["observation.domain"] == 0, z_h, z_r)
    assert z.shape == (4, 32) and torch.allclose(z, expected, atol=1e-5)

    pipeline = DataProcessorPipeline([step], name="enc")
    pipeline.save_pretrained(tmp_path)
    loaded = DataProcessorPipeline.from_pretrained(tmp_path, config_filename="enc.json")
    a, b = step.state_dict(), loaded.steps[0].state_dict()
    assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)
    assert torch.equal(loaded.steps[0](_transition(mixed_batch))["observation"]["observation.tactile"], z)
    assert not any(p.requires_grad for p in loaded.steps[0].latent.parameters())


def test_unbatched_robot_frame_without_domain_key(encoder_dir, mixed_batch):
    """What a robot or env hands over: one frame, robot keys only (AddBatchDimension leaves custom keys)."""
    obs = {k: mixed_batch[k][1] for k in ("observation.inspire.raw", "observation.inspire.joints")}
    z = TactileEncoderStep(encoder_path=str(encoder_dir)).observation(obs)["observation.tactile"]
    assert z.shape == (1, 32)


def test_patchmatch_and_uv_direct_per_domain(mixed_batch):
    p = get_projector()
    out = PatchMatchStep().observation(dict(mixed_batch))["observation.tactile"]
    glove01, taxels01 = p.normalize("glove", mixed_batch["observation.glove.raw"]), p.normalize("inspire", mixed_batch["observation.inspire.raw"])
    assert torch.allclose(out[0], torch.as_tensor(glove01[0]))
    assert torch.allclose(out[1], torch.as_tensor(PatchMatch(p.glove_layout, p.inspire_layout).robot_to_glove(taxels01[1])), atol=1e-6)

    obs = dict(mixed_batch)
    for domain, key, uv in (("glove", "observation.glove.raw", "observation.uv.human"),
                            ("inspire", "observation.inspire.raw", "observation.uv.robot")):
        obs = UVProjectionStep(domain=domain, input_key=key, output_key=uv).observation(obs)
    uv = DomainSelectStep(glove_key="observation.uv.human", inspire_key="observation.uv.robot", dim=p.compact_dim).observation(obs)
    assert torch.allclose(uv["observation.tactile"][3], torch.as_tensor(p.compact("glove", mixed_batch["observation.glove.raw"][3]), dtype=torch.float32))
    assert torch.allclose(uv["observation.tactile"][2], torch.as_tensor(p.compact("inspire", mixed_batch["observation.inspire.raw"][2]), dtype=torch.float32))


def test_steps_refuse_what_they_cannot_map(encoder_dir, foreign_encoder, mixed_batch):
    with pytest.raises(ValueError, match="2 frames of the glove domain .* only handles \\['inspire'\\]"):
        RawTactileStep(domain="inspire").observation(dict(mixed_batch))
    with pytest.raises(ValueError, match="observation.domain' is missing"):
        PatchMatchStep().observation({k: v for k, v in mixed_batch.items() if k != "observation.domain"})
    with pytest.raises(ValueError, match="expected 4 values in \\[0, 1\\]"):
        PatchMatchStep().observation({**mixed_batch, "observation.domain": torch.tensor([0, 1, 2, 0])})
    with pytest.raises(ValueError, match="projection fingerprint .* differs from the training data's 'deadbeef'"):
        PatchMatchStep(expected_fingerprint="deadbeef")
    with pytest.raises(ValueError, match="the encoder .* was trained on projection 'deadbeef', the training data has"):
        TactileEncoderStep(encoder_path=str(foreign_encoder), expected_fingerprint=get_projector().metadata()["fingerprint"])
    with pytest.raises(ValueError, match="needs its pose 'observation.inspire.joints'"):
        TactileEncoderStep(encoder_path=str(encoder_dir)).observation({"observation.inspire.raw": mixed_batch["observation.inspire.raw"]})


def test_state_split_takes_named_entries_out_of_a_stock_state():
    p = get_projector()
    names = default_name_map("robot", p)
    state_names = ["arm.j0.pos", *names["observation.inspire.raw"], "arm.j1.pos", *names["observation.inspire.joints"]]
    plan, rest = state_split_plan(state_names, p)
    assert sorted(plan) == ["observation.inspire.joints", "observation.inspire.raw"] and rest == [0, 1063]
    state = torch.arange(len(state_names), dtype=torch.float32).expand(2, -1)
    out = StateSplitStep(indices=plan).observation({"observation.state": state})
    assert torch.equal(out["observation.inspire.raw"][0], torch.arange(1, 1063, dtype=torch.float32))
    assert torch.equal(out["observation.state"], state)  # left whole: one set of normalizer stats
    with pytest.raises(ValueError, match="1061 of the 1062 names of 'observation.inspire.raw' are present"):
        state_split_plan(state_names[:1] + state_names[2:], p)


def _transition(batch: dict) -> dict:
    from lerobot.processor.converters import batch_to_transition

    return batch_to_transition(dict(batch))
