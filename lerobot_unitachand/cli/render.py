"""``unitachand render``: PNGs of projected frames — both UV maps side by side, the masks, posed hands in 3D."""

from pathlib import Path


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("render", help="render glove/Inspire UV maps, masks and 3D hands for sample or given frames (PNG)")
    p.add_argument("--out", required=True, help="output folder for the PNGs")
    p.add_argument("--frames", default=None, help="npz with glove_raw (K,137), inspire_raw (K,1062), hand_betas (K,10), "
                   "hand_theta (K,48), inspire_q (K,6) [, names (K,)]; default: built-in sample presses")
    p.add_argument("--resolution", type=int, default=512, help="UV map resolution of the figures")
    p.set_defaults(func=run)


def run(args) -> int:
    import numpy as np

    from lerobot_unitachand.sim.hands import HumanHand
    from lerobot_unitachand.sim.samples import press_frames
    from lerobot_unitachand.tactile.canonical import get_projector
    from lerobot_unitachand.viz.uvmaps import save_atlas, save_hands, save_maps, save_masks

    projector = get_projector()
    frames = dict(np.load(args.frames)) if args.frames else press_frames(projector)
    _check_frames(frames)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    res = args.resolution
    written = [save_atlas(out / "atlas.png", projector.hand), save_masks(out / "masks.png", projector.space.mask("glove", res), projector.space.mask("inspire", res),
                          projector.space.compact_cells.to_image(np.ones(projector.compact_dim)))]
    human = HumanHand(projector)
    robot_mesh = None
    names = frames.get("names", np.array([f"frame {k}" for k in range(len(frames["glove_raw"]))]))
    for k, name in enumerate(names):
        glove_map = projector.map("glove", frames["glove_raw"][k], res)
        robot_map = projector.map("inspire", frames["inspire_raw"][k], res)
        written.append(save_maps(out / f"frame{k}_uv.png", glove_map, robot_map, str(name)))
        q = frames["inspire_q"][k]
        robot_mesh = projector.robot.surface_mesh(q)
        taxels = projector.robot.taxels(q)
        robot_vertices = human.vertices(projector.betas, projector.shape_fit.theta_ref)[0]
        written.append(save_hands(out / f"frame{k}_hands.png", projector.hand, human.vertices(frames["hand_betas"][k], frames["hand_theta"][k])[0],
                                  glove_map, robot_vertices, robot_map, robot_mesh, taxels.corners,
                                  projector.normalize("inspire", frames["inspire_raw"][k]) * 3, str(name)))
    for path in written:
        print(f"wrote {path}")
    return 0


def _check_frames(frames: dict) -> None:
    expected = {"glove_raw": 137, "inspire_raw": 1062, "hand_betas": 10, "hand_theta": 48, "inspire_q": 6}
    for key, width in expected.items():
        if key not in frames:
            raise ValueError(f"--frames: missing array {key!r} (expected shape (K, {width}))")
        if frames[key].ndim != 2 or frames[key].shape[1] != width:
            raise ValueError(f"--frames: {key} must have shape (K, {width}), got {frames[key].shape}")
    counts = {len(frames[k]) for k in expected}
    if len(counts) != 1:
        raise ValueError(f"--frames: arrays disagree on the number of frames K: {sorted(counts)}")
