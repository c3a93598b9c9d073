"""`soccerdecide demo`: the main job as it exists so far, small enough for `make demo`."""

from __future__ import annotations

import argparse


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("demo", help="run a small end-to-end demonstration and say where its output is")
    p.add_argument("--out", default="demo-out", help="folder for the demo's files (default: demo-out)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from soccerdecide.experiments.demo import run_demo

    return run_demo(args.out)
