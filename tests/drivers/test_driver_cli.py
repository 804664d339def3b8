"""``unitachand emulate`` and ``unitachand bench drivers`` parse as documented."""

import argparse

from lerobot_unitachand.bench import drivers as bench_drivers
from lerobot_unitachand.cli import emulate


def _parser():
    parser = argparse.ArgumentParser()
    subparsers = parser.add_subparsers(dest="command", required=True)
    emulate.add_parser(subparsers)
    bench_drivers.add_parser(subparsers)
    return parser


def test_emulate_subcommands():
    parser = _parser()
    args = parser.parse_args(["emulate", "inspire", "--port", "0"])
    assert (args.device, args.host, args.port, args.func) == ("inspire", "127.0.0.1", 0, emulate._inspire)
    args = parser.parse_args(["emulate", "realman", "--model", "RM75", "--push-port", "9000"])
    assert (args.port, args.model, args.push_port) == (8080, "RM75", 9000)
    args = parser.parse_args(["emulate", "glove", "--rate", "100"])
    assert (args.port, args.rate, args.file) == (9870, 100.0, None)


def test_bench_drivers_options():
    args = _parser().parse_args(["drivers", "--json", "--seconds", "0.1"])
    assert args.json and args.seconds == 0.1 and args.func is bench_drivers.run
