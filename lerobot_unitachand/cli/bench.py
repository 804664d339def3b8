"""``unitachand bench <name> [--json]``: speed measured by commands that print numbers, never by tests."""

import lerobot_unitachand.bench as bench_package
from lerobot_unitachand.cli.main import add_subparsers_from_package


def add_parser(subparsers) -> None:
    parser = subparsers.add_parser("bench", help="benchmarks (frames/s, latency); --json for machine-readable output")
    add_subparsers_from_package(parser.add_subparsers(dest="bench", required=True), bench_package)
