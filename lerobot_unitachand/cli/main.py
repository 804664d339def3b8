"""The ``unitachand`` command.

Each top-level subcommand lives in its own module of this package exposing ``add_parser(subparsers)``; the
parser it adds sets ``func`` (called with the parsed args; returns an exit code). Modules are found by
scanning the package, so adding a subcommand touches no central list.
"""

import argparse
import importlib
import logging
import pkgutil
import sys

import lerobot_unitachand.cli as cli_package


def add_subparsers_from_package(subparsers, package) -> None:
    """Call ``add_parser(subparsers)`` of every module in ``package`` that defines it (sorted by name)."""
    for info in sorted(pkgutil.iter_modules(package.__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{package.__name__}.{info.name}")
        if hasattr(module, "add_parser"):
            module.add_parser(subparsers)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="unitachand", description="UniTacHand tools: projection, simulation, alignment, experiments.")
    parser.add_argument("-v", "--verbose", action="store_true", help="debug logging")
    add_subparsers_from_package(parser.add_subparsers(dest="command", required=True), cli_package)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    logging.basicConfig(level=logging.DEBUG if args.verbose else logging.INFO, format="%(levelname)s %(name)s: %(message)s")
    try:
        return int(args.func(args) or 0)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
