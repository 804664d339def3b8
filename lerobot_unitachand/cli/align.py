"""``unitachand align train|eval|ablate``: the alignment stage (paper §3.2, App. A.2–A.3, B, C) on a paired
dataset from ``unitachand sim paired`` (or recorded and converted).

``train`` takes every ``AlignConfig`` field as a draccus-style override (``--epochs 20``, ``--model.decoders
robot``); the run folder's layout is ``alignment.workflow``'s (final encoder at ``<output_dir>/encoder``).
Several GPUs: ``accelerate launch -m lerobot_unitachand.cli.main align train ...``. Bad input ends with a
one-line ``error:`` message and exit code 2; Ctrl-C checkpoints and exits with 130.
"""

import argparse
import dataclasses
import json
import sys
import time
import typing
from pathlib import Path

from lerobot_unitachand.alignment.config import AlignConfig
from lerobot_unitachand.alignment.variants import BUDGET_MINUTES, VARIANTS, budget_name

EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("align", help="train, evaluate and ablate the human/robot tactile alignment")
    sub = p.add_subparsers(dest="align", required=True)

    t = sub.add_parser("train", help="train the encoders E_H, E_R on a paired dataset (paper recipe by default)")
    t.add_argument("--dataset", required=True, help="paired UniTacHand dataset folder")
    t.add_argument("--output_dir", required=True, help="run folder: log.jsonl, checkpoints/, encoder/, loss_curves.png")
    t.add_argument("--resume", action="store_true", help="continue the run in --output_dir from its last checkpoint")
    _add_overrides(t)
    t.set_defaults(func=_guarded(run_train))

    e = sub.add_parser("eval", help="diagnostics and figures of a trained encoder on the validation split (unseen objects)")
    e.add_argument("checkpoint", help="encoder folder, or a run folder (uses its encoder/ or latest checkpoint)")
    e.add_argument("--dataset", required=True, help="paired dataset whose validation split is evaluated")
    e.add_argument("--out", required=True, help="folder for diagnostics.json, diagnostics.md and the PNG figures")
    e.add_argument("--json", action="store_true", help="print the diagnostics as JSON instead of a table")
    e.add_argument("--window", type=int, default=None, help="±frames counted as a correct retrieval (default: the run's retrieval_window)")
    e.add_argument("--seed", type=int, default=0, help="seed of the random pairs (linearity) and the t-SNE")
    e.add_argument("--tsne_frames", type=int, default=1500, help="validation frames per domain in the t-SNE plot")
    e.add_argument("--num_threads", type=int, default=0, help="CPU threads (0: leave torch's setting)")
    e.set_defaults(func=_guarded(run_eval))

    a = sub.add_parser("ablate", help="the paper's ablation variants and the paired-data budget curve")
    a.add_argument("--dataset", required=True, help="paired dataset (its split is used by every run)")
    a.add_argument("--out", required=True, help="folder: runs/<name>/, ablations.md/.json, ablation_*.png, budget_curve.png")
    a.add_argument("--only", default=None, help="comma-separated run names to do (variants: "
                   + ", ".join(VARIANTS) + "; budget runs: budget_<minutes>min); default all")
    a.add_argument("--budget_minutes", default=",".join(f"{m:g}" for m in BUDGET_MINUTES), help="minutes of paired training data (40 Hz) per budget run; '' for none")
    _add_overrides(a, "applied to every run (variants override them); --seed also draws the budget subsets")
    a.set_defaults(func=_guarded(run_ablate))


# -- AlignConfig fields as options ---------------------------------------------------------------------------
def _leaves(cls, prefix: str = "") -> list[tuple[str, type, dataclasses.Field, type]]:
    """(dotted name, field type, field, owning class) of every non-dataclass field, recursively."""
    hints = typing.get_type_hints(cls)
    out = []
    for f in dataclasses.fields(cls):
        kind = hints[f.name]
        if dataclasses.is_dataclass(kind):
            out += _leaves(kind, f"{prefix}{f.name}.")
        else:
            out.append((prefix + f.name, kind, f, cls))
    return out


def _field_help(cls, name: str, default) -> str:
    from draccus.wrappers.docstring import get_attribute_docstring

    doc = get_attribute_docstring(cls, name)
    text = " ".join(" ".join([doc.comment_above, doc.comment_inline, doc.docstring_below]).split())
    return f"{text} (default: {default})".strip().replace("%", "%%")


def _add_overrides(parser, note: str = "") -> None:
    group = parser.add_argument_group("recipe overrides", f"AlignConfig fields, draccus syntax for lists/dicts ('[64,32]'){'; ' + note if note else ''}")
    defaults = AlignConfig()
    for name, kind, f, owner in _leaves(AlignConfig):
        default = defaults
        for part in name.split("."):
            default = getattr(default, part)
        choices = typing.get_args(kind) if typing.get_origin(kind) is typing.Literal else None
        group.add_argument(f"--{name}", dest=f"cfg:{name}", default=argparse.SUPPRESS, choices=choices,
                           metavar=None if choices else getattr(kind, "__name__", "VALUE").upper(),
                           help=_field_help(owner, f.name, default))


def _overrides(args) -> list[str]:
    return [f"--{k[4:]}={v}" for k, v in vars(args).items() if k.startswith("cfg:")]


def _config(args) -> AlignConfig:
    import draccus

    return draccus.parse(AlignConfig, args=_overrides(args))


# -- errors --------------------------------------------------------------------------------------------------
def _guarded(fn):
    """Bad input -> one line on stderr and exit code 2, not a traceback."""

    def run(args) -> int:
        from draccus.utils import DraccusException

        from lerobot_unitachand.alignment.train import NonFiniteLossError

        try:
            return fn(args)
        except (ValueError, TypeError, FileNotFoundError, FileExistsError, NonFiniteLossError, DraccusException) as e:
            print(f"unitachand align {args.align}: error: {_one_line(e)}", file=sys.stderr)
            return EXIT_BAD_INPUT

    return run


def _one_line(error: Exception, limit: int = 400) -> str:
    """The message (and its cause's: draccus wraps a config's own ValueError), whitespace collapsed, cut."""
    text = " ".join(str(error).split()) or type(error).__name__
    if error.__cause__ is not None:
        text += f": {_one_line(error.__cause__, limit)}"
    return text if len(text) <= limit else text[: limit - 1] + "…"


# -- subcommands ---------------------------------------------------------------------------------------------
def _load_data(dataset: str):
    from lerobot_unitachand.alignment.paired_data import paired_tensors
    from lerobot_unitachand.tactile.canonical import get_projector

    return paired_tensors(Path(dataset), get_projector())


def run_train(args) -> int:
    from lerobot_unitachand.alignment.workflow import ENCODER_DIR, is_main_process, run_training

    cfg = _config(args)
    data = _load_data(args.dataset)
    out = Path(args.output_dir)
    start = time.perf_counter()
    try:
        result = run_training(cfg, data, out, resume=args.resume)
    except KeyboardInterrupt:
        last = out / "checkpoints" / "last"
        saved = f"checkpoint {last.resolve().name} saved" if last.exists() else "no checkpoint yet"
        print(f"interrupted: {saved} in {out}; rerun with --resume to continue", file=sys.stderr)
        return EXIT_INTERRUPTED
    if not is_main_process():
        return 0
    m = result.val_metrics
    print(f"trained {result.step} steps in {time.perf_counter() - start:.1f} s; validation h2r/r2h top-1 "
          f"{m['h2r_top1']:.3f}/{m['r2h_top1']:.3f}, domain accuracy {m['domain_acc']:.3f}")
    print(f"encoder: {out / ENCODER_DIR}")
    return 0


def run_eval(args) -> int:
    from lerobot_unitachand.alignment.artifact import first_difference, load_encoder
    from lerobot_unitachand.alignment.diagnostics import diagnostics, encode
    from lerobot_unitachand.alignment.figures import evaluation_figures, read_log
    from lerobot_unitachand.alignment.tables import report_markdown
    from lerobot_unitachand.alignment.workflow import find_log, resolve_encoder
    from lerobot_unitachand.tactile.canonical import get_projector

    _set_threads(args.num_threads)
    encoder_dir = resolve_encoder(args.checkpoint)
    data = _load_data(args.dataset)
    encoder = load_encoder(encoder_dir)
    diff = first_difference(_projection(encoder.layouts_meta), _projection(data.meta), "projection") or first_difference(
        encoder.model.structure.to_dict(), data.structure.to_dict(), "structure")
    if diff:
        raise ValueError(f"encoder {encoder_dir} does not fit dataset {args.dataset}: {diff}")
    window = encoder.config.retrieval_window if args.window is None else args.window
    enc = encode(encoder.model, data)
    diag = diagnostics(encoder.model, data, window, args.seed, enc)
    diag["encoder"] = str(encoder_dir)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "diagnostics.json").write_text(json.dumps(diag, indent=2) + "\n")
    table = report_markdown(diag)
    (out / "diagnostics.md").write_text(table)
    log = find_log(encoder_dir)
    figures = evaluation_figures(encoder.model, enc, get_projector().space.compact_cells.to_image, out,
                                 read_log(log) if log else None, args.seed, args.tsne_frames)
    if args.json:
        print(json.dumps(diag, indent=2))
    else:
        s = diag["split"]
        print(f"validation: {s['frames']} frames, {s['trajectories']} trajectories, {s['objects']} objects "
              f"({s['objects_seen_in_training']} also in training), ±{window} frames")
        print(table, end="")
        print(f"wrote {out / 'diagnostics.json'}, {len(figures)} figures in {out}")
    return 0


def _set_threads(n: int) -> None:
    if n:
        import torch

        torch.set_num_threads(n)


def _projection(meta: dict) -> dict:
    """What decides the projection (file paths aside, as ``datasets.reader.check_projection``)."""
    return {k: v for k, v in meta.get("projection", {}).items() if k != "projection_config"}


def run_ablate(args) -> int:
    from lerobot_unitachand.alignment.ablations import ablate
    from lerobot_unitachand.alignment.tables import markdown_table

    try:
        minutes = tuple(float(m) for m in args.budget_minutes.split(",") if m.strip())
    except ValueError:
        raise ValueError(f"--budget_minutes: expected comma-separated numbers, got {args.budget_minutes!r}") from None
    only = [n.strip() for n in args.only.split(",")] if args.only else None
    known = set(VARIANTS) | {budget_name(m) for m in minutes}
    if only and set(only) - known:
        raise ValueError(f"--only: unknown runs {sorted(set(only) - known)} (known: {sorted(known)})")
    base = _config(args)  # also refuses bad overrides before any training
    _set_threads(base.num_threads)  # the diagnostics between runs too
    seed = base.seed
    report = ablate(_load_data(args.dataset), args.out, _overrides(args), only, minutes, seed)
    print(markdown_table(report["variants"]), end="")
    if report["claims"]:
        print(markdown_table(report["claims"]), end="")
    if report.get("budget"):
        print(markdown_table(report["budget"]), end="")
    print(f"wrote {Path(args.out) / 'ablations.md'}")
    return 0
