"""``unitachand fit-shape``: reproduce the canonical hand's fit β* to the Inspire hand (paper A.1)."""

from lerobot_unitachand.paths import cfg_dir


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("fit-shape", help="fit the canonical hand's shape β* to the Inspire hand (Chamfer + keypoints)")
    p.add_argument("--steps", type=int, default=10000, help="Adam steps (paper: 10000)")
    p.add_argument("--points", type=int, default=4096, help="surface points per hand (paper: 4096)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--lr", type=float, default=0.05)
    p.add_argument("--out", default=None, help=f"where to write the JSON (default: {cfg_dir()}/shape_fit_inspire.json)")
    p.set_defaults(func=run)


def run(args) -> int:
    from pathlib import Path

    from lerobot_unitachand.hand import load_hand
    from lerobot_unitachand.kinematics.inspire import InspireHandModel
    from lerobot_unitachand.tactile.shape_fit import DEFAULT_SHAPE_FIT, fit_shape

    fit = fit_shape(load_hand(), InspireHandModel(), steps=args.steps, n_points=args.points, seed=args.seed, lr=args.lr)
    path = fit.save(Path(args.out) if args.out else cfg_dir() / DEFAULT_SHAPE_FIT)
    print(fit.summary())
    print(f"betas: {[round(b, 3) for b in fit.betas]}")
    print(f"wrote {path}")
    return 0
