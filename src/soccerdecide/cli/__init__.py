"""`soccerdecide` command line: one entry point, one sub-command module per job.

Each module in `COMMAND_MODULES` exposes `register(subparsers)` which adds its sub-command(s) and
sets `func` (a callable taking the parsed arguments and returning an exit code). Modules keep heavy
imports inside their handlers so that `soccerdecide --help` stays fast.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from soccerdecide import __version__
from soccerdecide.errors import SoccerdecideError

# Order = order in `soccerdecide --help`.
COMMAND_MODULES: list[str] = [
    "soccerdecide.cli.data_cmd",
    "soccerdecide.cli.demo_cmd",
    "soccerdecide.cli.c45_cmd",
    "soccerdecide.cli.humanoid_cmd",
    "soccerdecide.cli.experiment_cmd",
    "soccerdecide.cli.train_cmd",
    "soccerdecide.cli.rules_cmd",
]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="soccerdecide",
        description="Teach simulated soccer robots what to do next from human examples, "
        "in rules a person can read.",
    )
    parser.add_argument("--version", action="version", version=f"soccerdecide {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except SoccerdecideError as exc:
        print(f"soccerdecide: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("soccerdecide: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
