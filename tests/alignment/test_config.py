import draccus
import pytest

from lerobot_unitachand.alignment import AlignConfig, AugConfig


def test_defaults_are_the_paper_recipe():
    cfg = AlignConfig()
    assert (cfg.lr, cfg.weight_decay, cfg.batch_size, cfg.epochs) == (5e-5, 1e-5, 1024, 200)
    assert (cfg.loss.temperature, cfg.loss.rec_weight, cfg.loss.adv_weight) == (0.1, 1.0, 0.5)
    assert (cfg.aug.noise_std, cfg.aug.dropout_rate) == (0.03, 0.005)
    assert cfg.model.robot_conv_specs["8x14"] == [[1, 4, 2], [2, 2, 1]]


def test_command_line_and_json_round_trip():
    cfg = draccus.parse(AlignConfig, args=["--model.tactile_stream=uv_cnn", "--lr=1e-4", "--aug.p_interp_full=0"])
    assert cfg.model.tactile_stream == "uv_cnn" and cfg.lr == 1e-4 and cfg.aug.p_interp_full == 0
    assert draccus.decode(AlignConfig, draccus.encode(cfg)) == cfg


def test_invalid_probabilities_are_refused():
    with pytest.raises(ValueError, match=r"AugConfig.p_noise must be a probability"):
        AugConfig(p_noise=1.5)
    with pytest.raises(ValueError, match=r"AlignConfig.batch_size must be >= 1"):
        AlignConfig(batch_size=0)
