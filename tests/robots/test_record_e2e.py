"""Stock LeRobot CLIs end to end on loopback: record (teleop, paired, human), convert, replay, train, deploy.

The emulators run in this process; each ``lerobot-*`` command is a subprocess (about 8 s to start). The
camera is our ``unitachand_sim`` plugin (LeRobot's OpenCV camera cannot stand in on a video file).
"""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from lerobot.datasets import LeRobotDataset
from lerobot_robot_unitachand import RealManInspire, RealManInspireConfig, names
from lerobot_unitachand.datasets.convert import convert_recorded
from lerobot_unitachand.drivers import inspire_protocol as P
from lerobot_unitachand.tactile.canonical import get_projector
from lerobot_robot_unitachand.loopback import lerobot_env, run_lerobot
from robot_helpers import Rig, log_lines

CONFIGS = Path(__file__).resolve().parents[2] / "robots" / "configs"
CAMERA = "--robot.cameras={front: {type: unitachand_sim, width: 64, height: 48, fps: 40}}"
SHORT = ["--dataset.fps=40", "--dataset.episode_time_s=2", "--dataset.reset_time_s=0", "--dataset.video=false",
         "--dataset.streaming_encoding=false"]
TAXELS = names.taxels()
PADS = [i for i, k in enumerate(TAXELS) if "_pad_" in k and "thumb" not in k]
PALM = [i for i, k in enumerate(TAXELS) if k.startswith("tactile.palm_")]


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("e2e")


@pytest.fixture(scope="module")
def live(ball, work):
    rig = Rig(ball, work / "calibration")
    yield rig
    rig.stop()


def _record(rig, work, name: str, robot: str, episodes: int, *extra: str) -> Path:
    """``lerobot-record`` with ``robots/configs/record_<name>.yaml``, pointed at the rig, short episodes."""
    root = work / name
    result = run_lerobot("record", [f"--config_path={CONFIGS}/record_{name}.yaml", *rig.robot_flags(robot),
                                    *rig.teleop_flags(), f"--dataset.root={root}", f"--dataset.repo_id=local/{name}",
                                    f"--dataset.num_episodes={episodes}", *SHORT, *extra], work)
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-4000:]
    return root


@pytest.fixture(scope="module")
def teleop_dataset(live, work):
    return _record(live, work, "teleop", "realman_inspire", 2, CAMERA)


def _columns(root):
    dataset = LeRobotDataset(f"local/{root.name}", root=root)
    data = dataset.hf_dataset.with_format("numpy")
    return dataset, {k: np.stack(data[k]) for k in ("observation.state", "timestamp", "episode_index")}


def test_teleop_recording(teleop_dataset):
    dataset, columns = _columns(teleop_dataset)
    robot = RealManInspire(RealManInspireConfig())
    assert dataset.meta.robot_type == "realman_inspire" and dataset.num_episodes == 2 and dataset.fps == 40
    assert dataset.features["observation.state"]["names"] == list(robot.observation_features)
    assert dataset.features["action"]["names"] == list(robot.action_features)
    assert dataset.features["observation.images.front"]["shape"] == (48, 64, 3)
    for episode in (0, 1):
        stamps = columns["timestamp"][columns["episode_index"] == episode].ravel()
        assert 40 <= len(stamps) <= 80  # 2 s at 40 Hz, fewer if the loop ran late (logged)
        np.testing.assert_allclose(np.diff(stamps), 1 / 40, atol=1e-6)
    state = columns["observation.state"]
    column = {name: i for i, name in enumerate(dataset.features["observation.state"]["names"])}
    taxels = state[:, [column[k] for k in TAXELS]]
    fingers = state[:, [column[f"hand.{f}.pos"] for f in ("pinky", "ring", "middle", "index")]]
    touching, open_hand = taxels[:, PADS].any(1), (fingers < 0.05).all(1)
    assert touching.any() and open_hand.any()  # the glove cycle (4 s) closes and opens the hand over the ball
    assert not taxels[open_hand].any() and not taxels[:, PALM].any()  # zero where the ball cannot touch
    force = state[:, column["force.middle.pos"]]  # N (status read a few ms before the taxel sweep)
    assert force[touching].max() > 2.0 and np.median(force[~touching]) < 0.15  # 0.14 N: moving, no contact


def _angle_writes(rig) -> int:
    return sum(fc == P.FC_WRITE_MULTIPLE and address == P.ANGLE_SET.address for fc, address, _ in rig.inspire.requests)


def test_replay_drives_both_devices(teleop_dataset, live, work):
    writes = _angle_writes(live)
    streamed = len(live.realman.received)
    result = run_lerobot("replay", [*live.robot_flags(), f"--dataset.repo_id=local/{teleop_dataset.name}",
                                f"--dataset.root={teleop_dataset}", "--dataset.episode=0", "--dataset.fps=40",
                                "--play_sounds=false"], work)
    assert result.returncode == 0, result.stderr[-4000:]
    assert _angle_writes(live) > writes + 5
    assert len(live.realman.received) > streamed + 40


def test_train_tiny_act_and_deploy_with_stock_rollout(teleop_dataset, live, work):
    train = run_lerobot("train", [f"--dataset.repo_id=local/{teleop_dataset.name}", f"--dataset.root={teleop_dataset}",
                              "--dataset.video_backend=pyav", "--policy.type=act", "--policy.device=cpu",
                              "--policy.push_to_hub=false", "--policy.pretrained_backbone_weights=null",
                              "--policy.chunk_size=10", "--policy.n_action_steps=10", "--policy.dim_model=64",
                              "--policy.n_heads=2", "--policy.dim_feedforward=128", "--policy.n_encoder_layers=1",
                              "--policy.n_decoder_layers=1", "--policy.n_vae_encoder_layers=1", "--batch_size=4",
                              "--steps=2", "--save_freq=2", "--num_workers=0", f"--output_dir={work / 'train'}",
                              "--job_name=tiny", "--wandb.enable=false"], work)
    assert train.returncode == 0, train.stderr[-4000:]
    policy = work / "train/checkpoints/last/pretrained_model"
    streamed = sum(m.get("command") == "movej_canfd" for _, m in live.realman.received)
    rollout = run_lerobot("rollout", ["--strategy.type=base", f"--policy.path={policy}",
                                  "--policy.pretrained_backbone_weights=null", *live.robot_flags(), CAMERA,
                                  "--task=grasp the ball",
                                  "--duration=3", "--fps=40", "--device=cpu", "--play_sounds=false"], work)
    assert rollout.returncode == 0, rollout.stderr[-4000:]
    assert log_lines(rollout, "Captured initial robot position (1086 keys)", "Rollout finished")
    assert sum(m.get("command") == "movej_canfd" for _, m in live.realman.received) > streamed


def test_paired_and_human_recordings_convert(live, work, teleop_dataset):
    paired = _record(live, work, "paired", "unitachand_paired", 1, "--dataset.episode_time_s=1")
    human = _record(live, work, "human", "unitachand_human", 1, "--dataset.episode_time_s=1")
    projector = get_projector()
    for root, kind, keys in ((paired, "paired", ["observation.glove.raw", "observation.inspire.raw"]),
                             (human, "human", ["observation.glove.raw", "observation.state"]),
                             (teleop_dataset, "robot", ["observation.inspire.raw", "observation.images.front"])):
        out = convert_recorded(root, work / f"{kind}_uth", kind, projector=projector, progress=False)
        converted = LeRobotDataset(f"local/{kind}", root=out)
        assert all(k in converted.features for k in keys) and converted.num_frames > 0
    assert converted.features["observation.state"]["names"] == names.arm_joints(6) + names.EEF + names.FORCE


def test_device_lost_mid_episode_ends_recording_cleanly(ball, tmp_path):
    rig = Rig(ball, tmp_path / "calibration")
    root = tmp_path / "faulty"
    command = [str(Path(sys.executable).parent / "lerobot-record"), f"--config_path={CONFIGS / 'record_teleop.yaml'}",
               *rig.robot_flags(), *rig.teleop_flags(), "--robot.device_timeout_s=1.0", f"--dataset.root={root}",
               "--dataset.repo_id=local/faulty", "--dataset.num_episodes=3", *SHORT]
    process = subprocess.Popen(command, env=lerobot_env(tmp_path), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                               text=True)
    output = []
    try:
        for line in process.stdout:
            output.append(line)
            if "Recording episode 1" in line:
                rig.inspire.stop()  # unplugged in the middle of the second episode's start, never back
        assert process.wait(timeout=60) != 0
    finally:
        process.kill()
        rig.stop()
    text = "".join(output)
    assert f"Inspire hand 127.0.0.1:{rig.inspire.port}: no reading for" in text  # the watchdog's line
    assert "DeviceConnectionError" in text and "disconnect and reconnect" in text  # then the loop's error
    dataset = LeRobotDataset("local/faulty", root=root)
    assert dataset.num_episodes == 1 and len(dataset) > 0  # the finished episode is intact
    assert dataset[len(dataset) - 1]["observation.state"].shape == (1086,)
