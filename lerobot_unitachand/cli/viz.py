"""``unitachand viz DATASET --episode N --out PNG``: a paired episode over time (UV maps, hands, load traces)."""

from pathlib import Path


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("viz", help="draw a paired episode over time: both UV maps, keypoints, robot hand (PNG)")
    p.add_argument("dataset", help="paired UniTacHand dataset folder")
    p.add_argument("--episode", type=int, default=0, help="episode index (one object's session)")
    p.add_argument("--demonstration", type=int, default=None, help="only this demonstration (observation.trajectory) of the episode")
    p.add_argument("--columns", type=int, default=8, help="frames drawn, evenly spaced")
    p.add_argument("--out", required=True, help="PNG file to write")
    p.set_defaults(func=run)


def run(args) -> int:
    import numpy as np

    from lerobot_unitachand.datasets.meta import dataset_projection_config
    from lerobot_unitachand.datasets.reader import read_columns, read_meta
    from lerobot_unitachand.tactile.canonical import get_projector
    from lerobot_unitachand.viz.episode import save_episode_figure

    meta = read_meta(args.dataset, "paired")
    keys = ["observation.glove.raw", "observation.glove.keypoints", "observation.inspire.raw", "observation.inspire.joints",
            "observation.trajectory", "action", "episode_index"]
    columns = read_columns(args.dataset, keys)
    rows = columns["episode_index"] == args.episode
    if not rows.any():
        raise SystemExit(f"--episode {args.episode}: the dataset has episodes 0..{int(columns['episode_index'].max())}")
    if args.demonstration is not None:
        rows &= columns["observation.trajectory"].reshape(-1) == args.demonstration
        if not rows.any():
            raise SystemExit(f"--demonstration {args.demonstration} is not in episode {args.episode}")
    frames = {k: v[rows] for k, v in columns.items() if k != "episode_index"}
    entry = meta["episodes"][args.episode]
    title = f"episode {args.episode}: {entry.get('object', '?')} ({entry.get('split', '?')}), {int(rows.sum())} frames"
    projector = get_projector(dataset_projection_config(args.dataset))
    out = save_episode_figure(Path(args.out), frames, projector, args.columns, title=title)
    print(f"wrote {out}")
    return 0
