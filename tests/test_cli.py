"""The command line: help lists every sub-command, errors are one line."""

import subprocess
import sys

from soccerdecide.cli import COMMAND_MODULES, build_parser, main


def test_help_lists_every_subcommand(capsys):
    parser = build_parser()
    text = parser.format_help()
    sub = next(a for a in parser._actions if a.dest == "command")
    assert sub.choices, "no sub-commands registered"
    for name in sub.choices:
        assert name in text
    import importlib

    groups = [m for m in COMMAND_MODULES if hasattr(importlib.import_module(m), "register")]
    assert len(sub.choices) == len(groups)


def test_each_subcommand_has_help():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    for name, subparser in sub.choices.items():
        assert subparser.format_help().startswith("usage: soccerdecide " + name)


def test_console_script_runs_as_module():
    out = subprocess.run([sys.executable, "-m", "soccerdecide", "--help"], capture_output=True, text=True)
    assert out.returncode == 0
    assert "usage: soccerdecide" in out.stdout


def test_unknown_command_exits_nonzero(capsys):
    import pytest

    with pytest.raises(SystemExit) as exc:
        main(["no-such-command"])
    assert exc.value.code == 2


def test_output_piped_into_head_stops_quietly():
    """`soccerdecide soccer2d log-info LOG | head -1`: no BrokenPipeError traceback when the reader goes away."""
    import subprocess
    import sys

    from tests.shared_paths import SHARED

    log = SHARED / "rcss2d" / "helios_vs_helios_ulg5_first100.rcg.gz"
    proc = subprocess.Popen([sys.executable, "-m", "soccerdecide", "soccer2d", "log-info", str(log), str(log)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.close()  # the reader is gone before anything is written
    err = proc.stderr.read().decode()
    assert proc.wait(60) == 141 and err == ""
