"""`soccerdecide` command line: one entry point, one sub-command module per job.

Every module `soccerdecide/cli/<name>_cmd.py` that defines `register(subparsers)` is a sub-command
group: it adds its sub-command(s) and sets `func` (a callable taking the parsed arguments and returning
an exit code). Modules are found by name, so adding a command touches no shared list; `COMMAND_ORDER`
only orders `soccerdecide --help`. Modules keep heavy imports inside their handlers so that
`soccerdecide --help` stays fast.
"""

from __future__ import annotations

import argparse
import importlib
import os
import pkgutil
import sys
from collections.abc import Sequence

from soccerdecide.cli.cluster_option import cluster_for
from soccerdecide.errors import SoccerdecideError

# Order in `soccerdecide --help`; modules not named here follow alphabetically.
COMMAND_ORDER = ["data", "train", "rules", "c45", "humanoid", "trainer", "soccer2d", "supervisor", "demo"]


def _command_modules() -> list[str]:
    names = [m.name for m in pkgutil.iter_modules(__path__) if m.name.endswith("_cmd")]

    def key(name: str) -> tuple[int, str]:
        short = name.removesuffix("_cmd")
        return (COMMAND_ORDER.index(short) if short in COMMAND_ORDER else len(COMMAND_ORDER), short)

    return [f"{__name__}.{n}" for n in sorted(names, key=key)]


COMMAND_MODULES: list[str] = _command_modules()


class _VersionAction(argparse.Action):
    """`--version`: the version is looked up only when asked for (see `soccerdecide.__getattr__`)."""

    def __init__(self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS, help=None):
        super().__init__(option_strings, dest=dest, default=default, nargs=0,
                         help=help or "show program's version number and exit")

    def __call__(self, parser, namespace, values, option_string=None):
        from soccerdecide import __version__

        print(f"soccerdecide {__version__}")  # on stdout, as argparse's "version" action prints it
        parser.exit()


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="soccerdecide",
        description="Teach simulated soccer robots what to do next from human examples, "
        "in rules a person can read.",
    )
    parser.add_argument("--version", action=_VersionAction)
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in COMMAND_MODULES:
        module = importlib.import_module(name)
        if hasattr(module, "register"):  # helper modules (e.g. extra commands of a group) have none
            module.register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        with cluster_for(args):  # `--cluster`: the command's fan-out on Dask (nothing without the option)
            return int(args.func(args) or 0)
    except SoccerdecideError as exc:
        print(f"soccerdecide: error: {exc}", file=sys.stderr)
        return 2
    except ModuleNotFoundError as exc:
        from soccerdecide.extras import missing_extra_message

        message = missing_extra_message(exc.name, getattr(args, "command", None))
        if message is None:
            raise
        print(f"soccerdecide: error: {message}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:
        notes = getattr(exc, "__notes__", [])  # e.g. where an interrupted game's logs were kept
        print("soccerdecide: interrupted" + "".join(f" ({note})" for note in notes), file=sys.stderr)
        return 130
    except BrokenPipeError:
        # the reader went away (`soccerdecide ... | head`): stop quietly, as Unix tools do; point stdout
        # at /dev/null so that the interpreter's last flush does not raise again
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
