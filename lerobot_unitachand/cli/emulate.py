"""``unitachand emulate {inspire,realman,glove}``: a device emulator on this machine until Ctrl-C.

Point the real client at it: ``InspireHand(host, port)``, ``RealManArm(host, port)`` (or any program
using the official RealMan SDK), ``UdpGloveSource(port=...)``.
"""

import threading


def add_parser(subparsers) -> None:
    parser = subparsers.add_parser("emulate", help="run a loopback device emulator (Inspire hand, RealMan arm, glove)")
    devices = parser.add_subparsers(dest="device", required=True)

    inspire = devices.add_parser("inspire", help="Inspire RH56DFTP hand over Modbus TCP")
    inspire.add_argument("--host", default="127.0.0.1")
    inspire.add_argument("--port", type=int, default=6000)
    inspire.add_argument("--scene", help="simulated touch: a preset (ball, bar, none) or several, comma-separated, "
                         "shown --scene-period s each; default: no touch")
    inspire.add_argument("--scene-period", type=float, help="seconds each object of a multi-object scene is shown")
    inspire.set_defaults(func=_inspire)

    realman = devices.add_parser("realman", help="RealMan arm controller (JSON over TCP + UDP state push)")
    realman.add_argument("--host", default="127.0.0.1")
    realman.add_argument("--port", type=int, default=8080)
    realman.add_argument("--model", choices=("RM65", "RM75"), default="RM65")
    realman.add_argument("--push-port", type=int, default=8089, help="UDP port the state push is sent to")
    realman.set_defaults(func=_realman)

    glove = devices.add_parser("glove", help="glove frames over UDP-JSON to a receiver")
    glove.add_argument("--host", default="127.0.0.1", help="receiver address")
    glove.add_argument("--port", type=int, default=9870, help="receiver port")
    glove.add_argument("--rate", type=float, default=40.0, help="frames per second")
    source = glove.add_mutually_exclusive_group()
    source.add_argument("--file", help="npz recording (t, keypoints, wrist_pose, pressures); "
                        "default: a synthetic grasp")
    source.add_argument("--presses", action="store_true", help="simulated presses into the flat hand (sim.samples)")
    glove.set_defaults(func=_glove)


def _run_until_interrupted(device, describe) -> int:
    """Start ``device``, print ``describe()`` (after start, so that port 0 shows the real port), wait."""
    with device:
        print(f"{describe()} (Ctrl-C to stop)", flush=True)
        try:
            threading.Event().wait()
        except KeyboardInterrupt:
            print("stopped")
    return 0


def _inspire(args) -> int:
    from lerobot_unitachand.emulators.inspire_server import InspireEmulator

    touch = None
    if args.scene:
        from lerobot_unitachand.emulators.scene import scene

        touch = scene(args.scene.split(","), args.scene_period)
    emulator = InspireEmulator(args.host, args.port, touch_source=touch)
    return _run_until_interrupted(emulator, lambda: "Inspire RH56DFTP emulator: Modbus TCP on %s:%d" % emulator.address
                                  + (f", touch: {args.scene}" if args.scene else ""))


def _realman(args) -> int:
    from lerobot_unitachand.emulators.realman_server import RealManEmulator

    emulator = RealManEmulator(args.host, args.port, model=args.model, push_port=args.push_port)
    return _run_until_interrupted(emulator, lambda: f"RealMan {args.model} emulator: JSON over TCP on {emulator.host}:"
                                  f"{emulator.port}, UDP state push to the client's port {args.push_port}")


def _glove(args) -> int:
    from lerobot_unitachand.drivers.glove_stream import load_npz
    from lerobot_unitachand.emulators.glove_sender import GloveSender, synthetic_frames

    if args.presses:
        from lerobot_unitachand.emulators.scene import press_glove_frames

        frames, source = press_glove_frames(rate_hz=args.rate), "simulated presses"
    else:
        frames = load_npz(args.file) if args.file else synthetic_frames(rate_hz=args.rate)
        source = args.file or "synthetic grasp"
    sender = GloveSender(frames, args.host, args.port, rate_hz=args.rate)
    return _run_until_interrupted(sender, lambda: f"glove sender: {len(frames)} frames ({source}) over UDP-JSON to "
                                  f"{args.host}:{args.port} at {args.rate:g} Hz")
