"""``unitachand dataset mix``: human + robot datasets -> one ``mixed`` dataset for co-training.

    unitachand dataset mix --human H1 [H2 ...] --robot R1 [R2 ...] [--robot-episodes 1] [--robot-weight W] --out DIR

``lerobot-train`` then trains on ``--dataset.root=DIR`` like on any dataset; see
:mod:`lerobot_unitachand.datasets.mix` for the schema and why weighting repeats robot episodes.
"""


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("dataset", help="UniTacHand dataset tools")
    sub = p.add_subparsers(dest="dataset", required=True)
    mix = sub.add_parser("mix", help="mix human and robot datasets into one co-training dataset")
    mix.add_argument("--human", nargs="+", required=True, help="human (glove) dataset folders")
    mix.add_argument("--robot", nargs="+", required=True, help="robot (Inspire) dataset folders")
    mix.add_argument("--robot-weight", type=int, default=1, help="copies of each robot episode (default 1)")
    mix.add_argument("--robot-episodes", type=int, default=None,
                     help="keep only the first N robot training episodes (1 = the paper's one-shot setting; default all)")
    mix.add_argument("--out", required=True, help="dataset folder to create")
    mix.add_argument("--repo-id", default=None, help="LeRobot repo id recorded in the dataset (default local/<out name>)")
    mix.set_defaults(func=run_mix)


def run_mix(args) -> int:
    from lerobot_unitachand.datasets.meta import read_meta
    from lerobot_unitachand.datasets.mix import mix_datasets

    try:
        out = mix_datasets(args.human, args.robot, args.out, robot_weight=args.robot_weight,
                           robot_episodes=args.robot_episodes, repo_id=args.repo_id)
    except (ValueError, FileExistsError, FileNotFoundError) as e:
        raise SystemExit(f"unitachand dataset mix: {e}") from None
    print(f"wrote {out}: {read_meta(out)['mix']['summary']}")
    return 0
