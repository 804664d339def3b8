"""``unitachand bench policy``: ``unitachand_act`` inference latency and training throughput.

One camera at each ``--sizes`` (default 224 and 128), 6-joint proprioception and the UniTacHand latent of a
robot frame (an untrained encoder of the paper's architecture: timing does not depend on the weights).
``n_action_steps = 1`` so that every ``select_action`` runs the network (with the default chunk queue 15 of 16
calls only pop the queue). Reported per size: end-to-end latency (preprocessor + select_action +
postprocessor) p50/p95, its process CPU time (robust to other load on the machine: wall ~ CPU / threads when
the cores are free), the encoder step's and the ResNet-18 backbone's share of it, and training samples/s
(preprocessor + forward + backward + AdamW step).
"""

import tempfile
import time

import numpy as np
import torch

from lerobot_unitachand.bench.report import emit


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("policy", help="unitachand_act select_action latency (p50/p95), encoder share, "
                                             "training samples/s")
    p.add_argument("--json", action="store_true")
    p.add_argument("--sizes", type=int, nargs="+", default=[224, 128], help="square camera sizes")
    p.add_argument("--iterations", type=int, default=50, help="timed select_action calls per size")
    p.add_argument("--train-steps", type=int, default=10, help="timed training steps per size")
    p.add_argument("--batch-size", type=int, default=8, help="training batch size")
    p.add_argument("--threads", type=int, default=0, help="torch CPU threads (0: torch's default)")
    p.set_defaults(func=run)


def _encoder(folder: str) -> str:
    from lerobot_unitachand.alignment.artifact import save_encoder
    from lerobot_unitachand.alignment.config import AlignConfig
    from lerobot_unitachand.alignment.model import UniTacHandAligner
    from lerobot_unitachand.alignment.paired_data import align_structure
    from lerobot_unitachand.tactile.canonical import get_projector

    projector, cfg = get_projector(), AlignConfig()
    model = UniTacHandAligner(cfg.model, align_structure(projector))
    return str(save_encoder(model, cfg, folder, {"projection": projector.metadata()}))


def _build(size: int, encoder: str):
    import lerobot_policy_unitachand  # noqa: F401  (registers the policy types)
    from lerobot.configs import FeatureType, PolicyFeature
    from lerobot_policy_unitachand.configuration_unitachand_act import UniTacHandACTConfig
    from lerobot_policy_unitachand.modeling_unitachand_act import UniTacHandACTPolicy
    from lerobot_policy_unitachand.tactile_processor import make_tactile_pre_post_processors

    inputs = {"observation.images.front": PolicyFeature(FeatureType.VISUAL, (3, size, size)),
              "observation.state": PolicyFeature(FeatureType.STATE, (6,))}
    cfg = UniTacHandACTConfig(device="cpu", n_action_steps=1, tactile_representation="unitachand", encoder_path=encoder,
                              input_features=inputs, output_features={"action": PolicyFeature(FeatureType.ACTION, (6,))})
    policy = UniTacHandACTPolicy(cfg)
    pre, post = make_tactile_pre_post_processors(cfg)
    return cfg, policy, pre, post


def _observation(size: int, batch: int | None, rng) -> dict:
    shape = (lambda *s: s) if batch is None else (lambda *s: (batch, *s))
    return {"observation.images.front": torch.rand(shape(3, size, size)),
            "observation.state": torch.randn(shape(6)),
            "observation.inspire.raw": torch.as_tensor(rng.uniform(0, 4095, shape(1062)), dtype=torch.float32),
            "observation.inspire.joints": torch.as_tensor(rng.uniform(0, 1.5, shape(6)), dtype=torch.float32),
            "observation.domain": torch.ones(shape(1), dtype=torch.long)}


def _timed(fn) -> float:
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def _cpu_timed(fn) -> float:
    start = time.process_time()
    fn()
    return time.process_time() - start


def _latency(size: int, encoder: str, iterations: int, rng) -> dict:
    cfg, policy, pre, post = _build(size, encoder)
    step = next(s for s in pre.steps if getattr(s, "_registry_name", "") == "unitachand_tactile_encoder")
    total, cpu, enc, backbone = [], [], [], []
    policy.eval()
    with torch.no_grad():
        for i in range(iterations + 5):  # 5 warm-up calls
            obs = _observation(size, None, rng)
            t = _timed(lambda: post(policy.select_action(pre(dict(obs)))))
            c = _cpu_timed(lambda: post(policy.select_action(pre(dict(obs)))))
            batch = pre(dict(obs))
            e = _cpu_timed(lambda: step.observation(dict(batch)))
            b = _cpu_timed(lambda: policy.model.backbone(batch["observation.images.front"]))
            if i >= 5:
                total.append(t), cpu.append(c), enc.append(e), backbone.append(b)
    cpu50 = float(np.median(cpu))
    return {"image": f"{size}x{size}", "p50_ms": 1e3 * float(np.percentile(total, 50)),
            "p95_ms": 1e3 * float(np.percentile(total, 95)), "cpu_ms": 1e3 * cpu50,
            "encoder_share": float(np.median(enc)) / cpu50, "backbone_share": float(np.median(backbone)) / cpu50,
            "params_M": sum(p.numel() for p in policy.parameters()) / 1e6}


def _training(size: int, encoder: str, steps: int, batch_size: int, rng) -> float:
    cfg, policy, pre, _ = _build(size, encoder)
    optimizer = cfg.get_optimizer_preset().build(policy.get_optim_params())
    policy.train()
    times = []
    for i in range(steps + 2):  # 2 warm-up steps
        batch = {**_observation(size, batch_size, rng), "action": torch.randn(batch_size, cfg.chunk_size, 6),
                 "action_is_pad": torch.zeros(batch_size, cfg.chunk_size, dtype=torch.bool)}

        def step():
            loss, _ = policy.forward(pre(batch))
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()

        if i >= 2:
            times.append(_timed(step))
        else:
            step()
    return batch_size / float(np.median(times))


def run(args) -> int:
    if args.threads:
        torch.set_num_threads(args.threads)
    rng = np.random.default_rng(0)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        encoder = _encoder(tmp)
        for size in args.sizes:
            row = _latency(size, encoder, args.iterations, rng)
            row["train_samples_per_s"] = _training(size, encoder, args.train_steps, args.batch_size, rng)
            rows.append(row)
    emit("policy", rows, args.json, {"torch_threads": torch.get_num_threads(), "train_batch_size": args.batch_size,
                                     "policy": "unitachand_act defaults (dim_model 64), n_action_steps 1, unitachand z"})
    return 0
