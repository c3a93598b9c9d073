"""The README doctest: every `$ ` command of README.md runs, in order, and prints what the README shows.

Convention (also in docs/DESIGN.md, "The README doctest"), for anyone adding a README section:

* A *session* is a code block (fenced with ``` or indented 4 spaces) whose first non-empty line
  starts with `$ `. Each `$ ` line is a command (a trailing `\\` continues it on the next line);
  the lines after it, up to the next `$ ` line or the end of the block, are its expected output.
  Blocks without a `$ ` first line (Python, plain command lists like the two `make` commands) are
  not run.
* Sessions run in README order, as `bash -c`, in ONE fresh folder laid out like a clone: `src/` and
  `docs/` of this checkout are linked in and `../shared` is the shared folder, so paths in the
  README work as written; files a command writes are there for the commands after it. The first
  `soccerdecide` on PATH is the one of the interpreter running the tests; the environment gets
  SOURCE_DATE_EPOCH (fixed provenance stamps) and NO_COLOR / COLUMNS=100 (plain rich output).
* A marker in an HTML comment on the line(s) just before a block (invisible on GitHub) changes what
  the test does with it; give the reason after the keyword:
    `<!-- readme-test: skip REASON -->`      not run (servers, browsers, the real T1 policy, full-size
                                             experiments that `make demo` runs reduced)
    `<!-- readme-test: no-output REASON -->` run, exit status checked, output not compared
    `<!-- readme-test: replace "A" "B" ... REASON -->` run with each A replaced by B (e.g. a reduced
                                             size); output not compared
* Output comparison, after these normalisations (and only these):
    - trailing white space of every line, and blank lines at the end, are ignored;
    - lines with a rich progress bar (`━`) are dropped from the actual output;
    - durations are replaced by `<t>` on both sides: a number followed by ` s`, `s`, ` ms`, ` us`
      (`27.5 s`, `(0.18 s)`) and clock times `0:00:08`;
    - C4.5 header dates (`Thu Dec 17 04:53:27 2026`) become `<date>`;
    - the run folder's absolute path becomes `<run>`.
  An expected line `...` (indented or not) matches any number of actual lines (so a section may show the head of a
  long output); every other expected line must equal the next actual line.
* A command that exits non-zero fails the test unless its expected output starts with
  `soccerdecide: error:` (the README shows an error on purpose).
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from tests.shared_paths import SHARED

REPO = Path(__file__).resolve().parents[1]
README = REPO / "README.md"

MARKER = re.compile(r"<!--\s*readme-test:\s*(skip|no-output|replace)\b(.*?)-->", re.S)
TIME = re.compile(r"\b\d+:\d\d:\d\d\b|\b\d+(?:\.\d+)?\s?(?:s|ms|us)\b")
DATE = re.compile(r"\b(?:Mon|Tue|Wed|Thu|Fri|Sat|Sun) (?:Jan|Feb|Mar|Apr|May|Jun|Jul|Aug|Sep|Oct|Nov|Dec) [ \d]\d "
                  r"\d\d:\d\d:\d\d \d{4}\b")


@dataclass
class Command:
    line: int  # README line of the `$ `
    text: str
    expected: list[str] = field(default_factory=list)


@dataclass
class Session:
    line: int
    commands: list[Command]
    mode: str = "run"  # run | skip | no-output | replace
    reason: str = ""
    replacements: list[tuple[str, str]] = field(default_factory=list)


def _blocks(lines: list[str]) -> list[tuple[int, list[str], str]]:
    """(first line number, lines, the comment text just before) of every code block."""
    out = []
    i = 0
    while i < len(lines):
        line = lines[i]
        before = "\n".join(lines[max(0, i - 3):i])
        if line.startswith("```"):
            j = i + 1
            while j < len(lines) and not lines[j].startswith("```"):
                j += 1
            out.append((i + 2, lines[i + 1:j], before))
            i = j + 1
            continue
        if line.startswith("    ") and (i == 0 or not lines[i - 1].strip()):
            j = i
            body = []
            while j < len(lines) and (lines[j].startswith("    ") or not lines[j].strip()):
                body.append(lines[j][4:] if lines[j].startswith("    ") else "")
                j += 1
            while body and not body[-1].strip():
                body.pop()
            out.append((i + 1, body, before))
            i = j
            continue
        i += 1
    return out


def parse_readme(text: str) -> list[Session]:
    lines = text.split("\n")
    sessions = []
    for first, body, before in _blocks(lines):
        content = [b for b in body if b.strip()]
        if not content or not content[0].startswith("$ "):
            continue
        commands: list[Command] = []
        k = 0
        while k < len(body):
            b = body[k]
            if b.startswith("$ "):
                text, start = b[2:], first + k
                while text.endswith("\\") and k + 1 < len(body):
                    k += 1
                    text = text[:-1] + "\n" + body[k]
                commands.append(Command(start, text))
            elif commands:
                commands[-1].expected.append(b)
            k += 1
        session = Session(first, commands)
        marks = MARKER.findall(before.split("```")[-1] if "```" in before else before)
        if marks:
            kind, rest = marks[-1]
            session.mode = kind
            if kind == "replace":
                pairs = shlex.split(rest)
                n = len(pairs) - (len(pairs) % 2)
                session.replacements = [(pairs[i], pairs[i + 1]) for i in range(0, n, 2) if i + 1 < len(pairs)]
                session.reason = " ".join(pairs[n:])
            else:
                session.reason = rest.strip()
        sessions.append(session)
    return sessions


def normalise(lines: list[str], run: Path) -> list[str]:
    out = []
    for ln in lines:
        if "━" in ln:
            continue
        ln = ln.replace(str(run), "<run>")
        ln = DATE.sub("<date>", ln)
        ln = TIME.sub("<t>", ln)
        out.append(ln.rstrip())
    while out and not out[-1]:
        out.pop()
    return out


def matches(expected: list[str], actual: list[str]) -> bool:
    """`...` in expected matches any run of actual lines; other lines must be equal, in order."""
    if not expected:
        return not actual
    head, rest = expected[0], expected[1:]
    if head.strip() == "...":
        return any(matches(rest, actual[i:]) for i in range(len(actual) + 1))
    return bool(actual) and actual[0] == head and matches(rest, actual[1:])


def _layout(tmp: Path) -> Path:
    """A folder shaped like a clone beside shared/: <tmp>/shared and <tmp>/clone/{src,docs} links."""
    (tmp / "shared").symlink_to(SHARED)
    clone = tmp / "clone"
    clone.mkdir()
    for name in ("src", "docs"):
        (clone / name).symlink_to(REPO / name)
    return clone


def test_readme_is_parsed_as_sessions():
    sessions = parse_readme(README.read_text())
    assert len(sessions) >= 8 and sum(len(s.commands) for s in sessions) >= 15
    assert all(s.reason for s in sessions if s.mode != "run")  # every marker says why
    sample = parse_readme("x\n\n<!-- readme-test: replace \"--rows 9\" \"--rows 1\" smaller -->\n\n"
                          "    $ a --rows 9 \\\n      --seed 1\n    out 1\n    ...\n\n")
    assert sample[0].mode == "replace" and sample[0].replacements == [("--rows 9", "--rows 1")]
    assert sample[0].reason == "smaller" and sample[0].commands[0].text == "a --rows 9 \n  --seed 1"
    assert sample[0].commands[0].expected == ["out 1", "..."]
    assert matches(["a", "...", "d"], ["a", "b", "c", "d"]) and not matches(["a", "d"], ["a", "b", "d"])
    assert matches(["a", "  ...", "d"], ["a", "d"])
    assert normalise(["took 27.5 s, 0:00:08 ━━━", "(0.18 s) at Thu Dec 17 04:53:27 2026"], Path("/x")) == [
        "(<t>) at <date>"]


@pytest.mark.slow
def test_readme_commands_run_as_shown(tmp_path):
    run = _layout(tmp_path)
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}",
           "SOURCE_DATE_EPOCH": "1700000000", "NO_COLOR": "1", "COLUMNS": "100", "TERM": "dumb"}
    env.pop("FORCE_COLOR", None)
    failures = []
    for session in parse_readme(README.read_text()):
        if session.mode == "skip":
            continue
        for cmd in session.commands:
            text = cmd.text
            for a, b in session.replacements:
                text = text.replace(a, b)
            proc = subprocess.run(["bash", "-c", text], cwd=run, env=env, capture_output=True, text=True,
                                  timeout=900)
            shown_error = bool(cmd.expected) and cmd.expected[0].startswith("soccerdecide: error:")
            actual = normalise((proc.stdout + proc.stderr).split("\n"), run)
            if (proc.returncode != 0) != shown_error:
                failures.append(f"README line {cmd.line}: `{text}` exited {proc.returncode}:\n"
                                + "\n".join(actual[-15:]))
                continue
            if session.mode == "run" and not matches(normalise(cmd.expected, run), actual):
                failures.append(f"README line {cmd.line}: `{text}` printed\n" + "\n".join(actual)
                                + "\n--- the README shows ---\n" + "\n".join(cmd.expected))
    assert not failures, "\n\n".join(failures)
