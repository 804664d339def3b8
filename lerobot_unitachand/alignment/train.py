"""The alignment training loop (A.3): Adam on the composite loss over augmented paired batches, periodic
validation on the ``is_val`` split, checkpoints, exact resume, a JSON-lines log.

Resuming is exact: the epoch's frame order is a pure function of (seed, epoch), and the augmentation and
torch RNG states are checkpointed, so an interrupted-and-resumed run ends with the same weights as an
uninterrupted one. Ctrl-C is deferred to the end of the current step, which is then checkpointed.

Several processes (``accelerate launch``, one per GPU): the model and optimiser go through
``Accelerator.prepare`` (DDP), ``batch_size`` stays the *global* batch, and each process trains on its share of
every batch. There is no DataLoader: the frames already sit on each device, and every process draws the same
global batch and augmentation (same seed and RNG state), so checkpoints hold one RNG state and resuming stays
exact. InfoNCE sees the whole global batch: each process gathers the other processes' embeddings (without
gradient) around its own, and its contrastive term is scaled by the process count so that DDP's gradient
average equals the single-process gradient. One process keeps the plain loop, untouched.
"""

import json
import logging
import math
import os
import signal
import threading
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import draccus
import torch
import torch.distributed as dist
import torch.nn.functional as F
from tqdm import tqdm

from lerobot_unitachand.alignment.artifact import first_difference, load_encoder
from lerobot_unitachand.alignment.augment import PairAugmenter
from lerobot_unitachand.alignment.checkpoint import LAST, MODEL_DIR, load_training_state, save_checkpoint
from lerobot_unitachand.alignment.config import AlignConfig
from lerobot_unitachand.alignment.data import PairedTensors
from lerobot_unitachand.alignment.losses import alignment_losses
from lerobot_unitachand.alignment.model import UniTacHandAligner
from lerobot_unitachand.alignment.retrieval import frame_positions, retrieval_metrics

log = logging.getLogger(__name__)

LOG_NAME = "log.jsonl"
# Fields that may change between a run and its resumption.
RESUMABLE_CHANGES = ("epochs", "device", "num_threads", "val_every", "checkpoint_every")


class NonFiniteLossError(RuntimeError):
    """A loss term became NaN/inf; ``frame_indices`` are the batch's indices into the PairedTensors."""

    def __init__(self, message: str, frame_indices: list[int]):
        super().__init__(message)
        self.frame_indices = frame_indices


@dataclass
class TrainResult:
    model: UniTacHandAligner  # in eval mode
    step: int
    val_metrics: dict[str, float]
    encoder_dir: Path  # checkpoints/last/pretrained_model


def _accelerator():
    """An ``accelerate.Accelerator`` when launched on several processes, else None (the single-process path)."""
    if int(os.environ.get("WORLD_SIZE", "1")) < 2:
        return None
    from accelerate import Accelerator

    return Accelerator()


class _Run:
    """State of one training run: data on the device, model, optimiser, RNGs, split indices."""

    def __init__(self, cfg: AlignConfig, data: PairedTensors, accelerator=None):
        data.validate(cfg.model)
        self.cfg = cfg
        self.accelerator = accelerator
        self.device = accelerator.device if accelerator else torch.device(cfg.device)
        self.data = data.to(self.device)
        torch.manual_seed(cfg.seed)
        self.model = UniTacHandAligner(cfg.model, data.structure).to(self.device)
        self.optimizer = torch.optim.Adam(self.model.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
        self.generator = torch.Generator(device=self.device).manual_seed(cfg.seed)
        uvmap_size = cfg.model.uv_image_size if cfg.model.tactile_stream == "uv_cnn" else None
        self.augmenter = PairAugmenter(cfg.aug, data.structure, uvmap_size)
        self.fields = self.data.frame_fields(cfg.model)
        self.masks = {"human": self.data.uv_mask_human, "robot": self.data.uv_mask_robot}
        self.train_idx = (~self.data.is_val).nonzero().squeeze(1)
        self.val_idx = self.data.is_val.nonzero().squeeze(1)
        self.batch_size = min(cfg.batch_size, len(self.train_idx))
        self.steps_per_epoch = math.ceil(len(self.train_idx) / self.batch_size)
        self.positions = frame_positions(self.data.trajectory)
        self._perm: tuple[int, torch.Tensor] | None = None
        self.forward = self.model  # the DDP wrapper once distributed
        self.is_main = accelerator is None or accelerator.is_main_process

    def distribute(self) -> None:
        """Wrap model and optimiser for several processes (after resume loaded their state)."""
        if self.accelerator is None:
            return
        world = self.accelerator.num_processes
        smallest = len(self.train_idx) % self.batch_size or self.batch_size
        if smallest < world:
            raise ValueError(f"a batch of {smallest} frames cannot be shared by {world} processes; change batch_size")
        self.forward, self.optimizer = self.accelerator.prepare(self.model, self.optimizer)

    def any_process(self, flag: bool) -> bool:
        """``flag`` of this process or of any other: every process must stop at the same step."""
        if self.accelerator is None:
            return flag
        t = torch.tensor([float(flag)], device=self.device)
        dist.all_reduce(t)
        return bool(t.item())

    # -- RNG and resumption ---------------------------------------------------------------------------------
    def rng_state(self) -> dict[str, torch.Tensor]:
        state = {"augment": self.generator.get_state(), "torch": torch.get_rng_state()}
        if self.device.type == "cuda":
            state["cuda"] = torch.cuda.get_rng_state(self.device)
        return state

    def set_rng_state(self, state: dict[str, torch.Tensor]) -> None:
        self.generator.set_state(state["augment"])
        torch.set_rng_state(state["torch"])
        if "cuda" in state and self.device.type == "cuda":
            torch.cuda.set_rng_state(state["cuda"], self.device)

    def info(self) -> dict:
        return {"n_train": len(self.train_idx), "n_val": len(self.val_idx), "steps_per_epoch": self.steps_per_epoch}

    def resume(self, checkpoint: Path) -> int:
        enc = load_encoder(checkpoint / MODEL_DIR, expected_layouts_meta=self.data.meta)
        stored, current = draccus.encode(enc.config), draccus.encode(self.cfg)
        for name in RESUMABLE_CHANGES:
            stored.pop(name), current.pop(name)
        diff = first_difference(stored, current, "config") or first_difference(
            enc.model.structure.to_dict(), self.data.structure.to_dict(), "structure")
        if diff:
            raise ValueError(f"cannot resume from {checkpoint}: {diff}")
        self.model.load_state_dict(enc.model.state_dict())
        info, rng = load_training_state(checkpoint, self.optimizer)
        diff = first_difference({k: info[k] for k in self.info()}, self.info(), "data split")
        if diff:
            raise ValueError(f"cannot resume from {checkpoint}: the data changed ({diff})")
        self.set_rng_state(rng)
        return info["step"]

    # -- steps ----------------------------------------------------------------------------------------------
    def batch_indices(self, step: int) -> torch.Tensor:
        epoch, b = divmod(step, self.steps_per_epoch)
        if self._perm is None or self._perm[0] != epoch:
            g = torch.Generator().manual_seed(self.cfg.seed * 1_000_003 + epoch)
            self._perm = (epoch, torch.randperm(len(self.train_idx), generator=g).to(self.device))
        return self.train_idx[self._perm[1][b * self.batch_size : (b + 1) * self.batch_size]]

    def train_step(self, step: int) -> dict[str, float]:
        idx = self.batch_indices(step)
        targets, inputs = self.augmenter(self.data.take(idx, self.fields), self.generator)
        if self.accelerator is None:
            terms = alignment_losses(self.model, self.model(inputs), targets, self.masks, self.cfg.loss)
            loss, logged = terms["total"], terms
        else:
            loss, logged = self._shared_step(targets, inputs)
        bad = [name for name, value in logged.items() if not torch.isfinite(value)]
        if bad:
            epoch = step // self.steps_per_epoch
            frames = idx.tolist()
            raise NonFiniteLossError(
                f"non-finite loss ({', '.join(bad)}) at epoch {epoch}, step {step}; "
                f"the batch's frame indices into the PairedTensors: {frames}", frames)
        self.optimizer.zero_grad(set_to_none=True)
        self.accelerator.backward(loss) if self.accelerator else loss.backward()
        self.optimizer.step()
        return {name: float(value.detach()) for name, value in logged.items()}

    def _shared_step(self, targets: dict, inputs: dict) -> tuple[torch.Tensor, dict[str, torch.Tensor]]:
        """This process's loss on its rows of the global batch, and the terms averaged over all processes."""
        world, rank = self.accelerator.num_processes, self.accelerator.process_index
        sizes = [len(part) for part in torch.tensor_split(torch.arange(len(targets["glove"])), world)]
        rows = slice(sum(sizes[:rank]), sum(sizes[: rank + 1]))
        targets, inputs = ({k: v[rows] for k, v in d.items()} for d in (targets, inputs))
        out = self.forward(inputs)
        whole = out._replace(human=out.human._replace(z=_gather_rows(out.human.z, sizes, rank)),
                             robot=out.robot._replace(z=_gather_rows(out.robot.z, sizes, rank)))
        terms = alignment_losses(self.model, whole, targets, self.masks, self.cfg.loss)
        loss = terms["total"] + (world - 1) * terms["contrastive"]
        names = list(terms)
        mean = torch.stack([terms[n].detach() for n in names]) * (sizes[rank] / sum(sizes))
        dist.all_reduce(mean)
        return loss, dict(zip(names, mean))

    @torch.no_grad()
    def validate(self) -> dict[str, float]:
        """Un-augmented losses over the val split in training-sized batches (a fixed shuffle, so InfoNCE
        sees negatives from many trajectories), retrieval on the whole split, domain-classifier accuracy."""
        self.model.eval()
        g = torch.Generator().manual_seed(self.cfg.seed)
        order = self.val_idx[torch.randperm(len(self.val_idx), generator=g).to(self.device)]
        sums: dict[str, float] = {}
        z_h, z_r, correct = [], [], 0
        for start in range(0, len(order), self.batch_size):
            batch = self.data.take(order[start : start + self.batch_size], self.fields)
            out = self.model(batch)
            for name, value in alignment_losses(self.model, out, batch, self.masks, self.cfg.loss).items():
                sums[name] = sums.get(name, 0.0) + float(value) * len(out.human.z)
            z_h.append(out.human.z)
            z_r.append(out.robot.z)
            correct += int((out.domain_logits["human"] < 0).sum() + (out.domain_logits["robot"] > 0).sum())
        self.model.train()
        n = len(order)
        metrics = {name: total / n for name, total in sums.items()}
        metrics["domain_acc"] = correct / (2 * n)
        metrics.update(retrieval_metrics(torch.cat(z_h), torch.cat(z_r), self.data.trajectory[order],
                                         self.positions[order], window=self.cfg.retrieval_window))
        return metrics


def train(cfg: AlignConfig, data: PairedTensors, output_dir: str | Path, resume: bool = False) -> TrainResult:
    """Train the aligner on ``data``; checkpoints and ``log.jsonl`` go to ``output_dir``."""
    output_dir = Path(output_dir)
    root = output_dir / "checkpoints"
    if not resume and (root / LAST).exists():
        raise FileExistsError(f"{output_dir} already holds a run; pass resume=True or choose another output_dir")
    if resume and not (root / LAST).exists():
        raise FileNotFoundError(f"nothing to resume: {root / LAST} does not exist")
    threads = torch.get_num_threads()
    if cfg.num_threads:
        torch.set_num_threads(cfg.num_threads)
    try:
        return _loop(_Run(cfg, data, _accelerator()), output_dir, root, resume)
    finally:
        torch.set_num_threads(threads)


def _loop(run: _Run, output_dir: Path, root: Path, resume: bool) -> TrainResult:
    cfg = run.cfg
    step = run.resume(root / LAST) if resume else 0
    run.distribute()
    total = cfg.epochs * run.steps_per_epoch
    logger = _JsonLines(output_dir / LOG_NAME, keep_until_step=step) if run.is_main else None
    saved_step = step if resume else None

    def save() -> None:
        nonlocal saved_step
        if saved_step != step:
            if run.is_main:
                save_checkpoint(root, step, run.model, cfg, run.data.meta, run.optimizer, run.rng_state(), run.info())
            if run.accelerator:
                run.accelerator.wait_for_everyone()
            saved_step = step

    def write(record: dict) -> None:
        if logger:
            logger.write(record)

    val_metrics: dict[str, float] = {}
    with _deferred_interrupt() as interrupted, \
            tqdm(total=total, initial=step, desc="align", unit="step", disable=not run.is_main) as bar:
        while step < total:
            terms = run.train_step(step)
            epoch = step // run.steps_per_epoch
            step += 1
            write({"split": "train", "epoch": epoch, "step": step, **terms})
            bar.update()
            bar.set_postfix(loss=f"{terms['total']:.3f}", val_h2r_top1=f"{val_metrics.get('h2r_top1', float('nan')):.2f}")
            if step % run.steps_per_epoch == 0:
                if (epoch + 1) % cfg.val_every == 0 or step == total:
                    val_metrics = run.validate()
                    write({"split": "val", "epoch": epoch, "step": step, **val_metrics})
                if (epoch + 1) % cfg.checkpoint_every == 0 or step == total:
                    save()
            if run.any_process(interrupted()):
                save()
                log.warning("interrupted at step %d; checkpoint saved, resume with resume=True", step)
                raise KeyboardInterrupt
    val_metrics = val_metrics or run.validate()  # a resumed run that had already finished
    return TrainResult(run.model.eval(), step, val_metrics, root / LAST / MODEL_DIR)


def _gather_rows(x: torch.Tensor, sizes: list[int], rank: int) -> torch.Tensor:
    """Every process's rows of ``x`` in process order (``sizes`` known to all); only this process's own rows
    carry gradient."""
    padded = F.pad(x.detach(), (0, 0, 0, max(sizes) - len(x))).contiguous()
    parts = [torch.empty_like(padded) for _ in sizes]
    dist.all_gather(parts, padded)
    parts = [part[:n] for part, n in zip(parts, sizes)]
    parts[rank] = x
    return torch.cat(parts)


class _JsonLines:
    """Append-only JSON-lines log; on resume drops lines written after the checkpoint being resumed."""

    def __init__(self, path: Path, keep_until_step: int):
        self.path = path
        path.parent.mkdir(parents=True, exist_ok=True)
        if path.exists():
            lines = [line for line in path.read_text().splitlines() if line.strip()]
            kept = [line for line in lines if json.loads(line)["step"] <= keep_until_step]
            path.write_text("".join(line + "\n" for line in kept))
        elif keep_until_step:
            log.warning("resuming without %s: the log restarts at step %d", path, keep_until_step)

    def write(self, record: dict) -> None:
        with self.path.open("a") as f:
            f.write(json.dumps(record) + "\n")


@contextmanager
def _deferred_interrupt():
    """Yield ``interrupted()``: the first SIGINT only sets it (the loop checkpoints and stops at the end of
    the step); a second one interrupts at once. Off the main thread signals cannot be caught: no-op."""
    if threading.current_thread() is not threading.main_thread():
        yield lambda: False
        return
    hit = []

    def handler(signum, frame):
        hit.append(signum)
        signal.signal(signal.SIGINT, previous)

    previous = signal.signal(signal.SIGINT, handler)
    try:
        yield lambda: bool(hit)
    finally:
        signal.signal(signal.SIGINT, previous)
