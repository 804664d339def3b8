"""``unitachand demos``: scripted-expert demonstrations of a task environment, as a LeRobot dataset.

    unitachand demos --task softhard --domain human --episodes 40 --seed 0 --out data/softhard_human
    unitachand demos --task oneshot --domain robot --episodes 1 --out data/oneshot_robot_1shot

``--task`` takes the short name or the LeRobot env type (``unitachand_<name>``). Human datasets hold glove
readings, mocap keypoints and the wrist pose, with actions in the robot's action space; robot datasets
hold the Inspire's taxels and joints. See :mod:`lerobot_unitachand.sim.tasks.demos`.
"""

from lerobot_unitachand.sim.tasks import settings as S
from lerobot_unitachand.sim.tasks.spec import DOMAINS, TASKS

PREFIX = "unitachand_"


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("demos", help="scripted-expert demonstrations of a task environment (LeRobot dataset)")
    p.add_argument("--task", required=True, help=f"one of {', '.join(t[len(PREFIX):] for t in TASKS)}")
    p.add_argument("--domain", required=True, choices=DOMAINS, help="human: glove + mocap; robot: Inspire + arm")
    p.add_argument("--episodes", type=int, required=True, help="number of demonstrations")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", required=True, help="dataset folder to create")
    p.add_argument("--repo-id", default=None, help="LeRobot repo id recorded in the dataset")
    p.add_argument("--objects", choices=S.SOFTHARD.object_sets, default=None,
                   help="softhard only: the seen (default) or unseen object set")
    p.add_argument("--image-size", type=int, default=S.IMAGE_SIZE, help="oneshot only: camera image size (px)")
    p.add_argument("--camera-dtype", choices=("image", "video"), default="image",
                   help="oneshot only: how LeRobot stores the camera frames")
    p.add_argument("--val-every", type=int, default=0, help="put every k-th demonstration in the val split (0: none)")
    p.set_defaults(func=run)


def run(args) -> int:
    from lerobot_unitachand.sim.tasks.demos import write_demos

    env_type = args.task if args.task.startswith(PREFIX) else PREFIX + args.task
    if env_type not in TASKS:
        raise SystemExit(f"--task: expected one of {', '.join(t[len(PREFIX):] for t in TASKS)}, got {args.task!r}")
    options = {}
    if args.objects is not None:
        if env_type != "unitachand_softhard":
            raise SystemExit(f"--objects: only the softhard task has object sets, got --task {args.task}")
        options["objects"] = args.objects
    if env_type == "unitachand_oneshot":
        options["image_size"] = args.image_size
    try:
        out = write_demos(env_type, args.domain, args.episodes, args.seed, args.out, args.repo_id, args.val_every,
                          args.camera_dtype, **options)
    except (ValueError, FileExistsError) as e:
        raise SystemExit(str(e)) from None
    print(f"wrote {out} ({args.episodes} {args.domain} demonstrations of {TASKS[env_type].name}, {S.FPS} Hz)")
    return 0
