"""BENCHMARKS.md is what `make bench` rebuilds: the saved sections in benchmarks/results/, nothing else.

A note added to BENCHMARKS.md by hand and not to its section's results file is dropped by the next
`make bench ONLY=...` (it rewrites the whole file); a report saved beside the sections must not be
glued into it. Both happened once; these tests keep it from happening again.
"""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _run_module():
    spec = importlib.util.spec_from_file_location("bench_run", ROOT / "benchmarks" / "run.py")
    module = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    spec.loader.exec_module(module)
    return module


def test_benchmarks_md_is_exactly_the_rebuild_of_the_saved_sections():
    run = _run_module()
    assert (ROOT / "BENCHMARKS.md").read_text() == run.render(), (
        "BENCHMARKS.md differs from its rebuild: put hand-written notes into benchmarks/results/<name>.md "
        "and rebuild it with `python benchmarks/run.py --assemble`")


def test_every_section_has_a_benchmark_or_says_its_command_and_reports_are_linked_not_copied():
    run = _run_module()
    benches = {p.stem.removeprefix("bench_") for p in (ROOT / "benchmarks").glob("bench_*.py")}
    text = run.render()
    names = re.findall(r"(?m)^<!-- section (\S+) -->$", text)
    assert len(names) == len(set(names)) and names
    for name in names:
        section = text.split(f"<!-- section {name} -->", 1)[1].split("<!-- section ", 1)[0]
        assert name in benches or "ommand" in section, f"section {name}: no bench_{name}.py and no command"
    for path in (ROOT / "benchmarks" / "results").glob("*.md"):
        if not path.read_text().startswith(run.SECTION_MARK):  # a whole report: linked from somewhere
            assert f"benchmarks/results/{path.name}" in text + "".join(
                p.read_text() for p in (ROOT / "docs").glob("*.md")), f"{path.name} is linked from nowhere"


def test_write_atomically_replaces_the_file_whole(tmp_path):
    run = _run_module()
    target = tmp_path / "B.md"
    target.write_text("old")
    run.write_atomically(target, "new text\n")
    assert target.read_text() == "new text\n"
    assert [p.name for p in tmp_path.iterdir()] == ["B.md"]
