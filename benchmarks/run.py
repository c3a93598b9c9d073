"""`make bench`: run the benchmark scripts and assemble BENCHMARKS.md.

Each `benchmarks/bench_<name>.py` defines `main() -> str`, returning a Markdown section (numbers it
measured in this run, medians and side-by-side ratios). Its section is saved to
`benchmarks/results/<name>.md`; BENCHMARKS.md is rebuilt from all saved sections, so running one
benchmark (`make bench ONLY=frbcs`) keeps the others' last figures. A saved section is a file there
that opens with its `<!-- section NAME -->` line; other files in results/ (whole experiment reports,
game lines) are linked from the sections and docs, not copied into BENCHMARKS.md. A note added to a
section by hand goes into its results file, or the next rebuild drops it (a test checks that
BENCHMARKS.md is exactly what `render()` builds; `python benchmarks/run.py --assemble` rebuilds it
after such an edit without running a benchmark).
"""

from __future__ import annotations

import importlib.util
import os
import platform
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"
OUTPUT = HERE.parent / "BENCHMARKS.md"


SECTION_MARK = "<!-- section "
HEADER = ("# Benchmarks\n\nProduced by `make bench` (all) or `make bench ONLY=<name>` (one section); "
          "each section says when and on what it was measured. Timings are medians of repeated runs "
          "on a shared, noisy 2-core machine; compare ratios measured side by side in one run.\n\n")


def machine_line() -> str:
    return f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, {platform.system()}"


def run_one(path: Path) -> str:
    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    spec.loader.exec_module(module)
    started = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    body = module.main().rstrip()
    name = path.stem.removeprefix("bench_")
    return (f"<!-- section {name} -->\n{body}\n\n_Measured {started} on {machine_line()}; "
            f"command: `make bench ONLY={name}`._\n")


def write_atomically(path: Path, text: str) -> None:
    """Write `text` to `path` through a temporary file and a rename: a crash leaves the old file."""
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def saved_sections() -> list[str]:
    """The saved sections, by name: the results/*.md files that open with their section line."""
    texts = (p.read_text() for p in sorted(RESULTS.glob("*.md")))
    return [t for t in texts if t.startswith(SECTION_MARK)]


def render() -> str:
    """BENCHMARKS.md's text: the header, then every saved section."""
    return HEADER + "\n".join(saved_sections())


def assemble() -> None:
    write_atomically(OUTPUT, render())


def main(argv: list[str]) -> int:
    """Run the named benchmarks (all without names) and rebuild BENCHMARKS.md; `--assemble`: only rebuild."""
    RESULTS.mkdir(exist_ok=True)
    if argv == ["--assemble"]:
        assemble()
        print(f"wrote {OUTPUT}")
        return 0
    only = set(argv)
    scripts = sorted(HERE.glob("bench_*.py"))
    if only:
        scripts = [s for s in scripts if s.stem.removeprefix("bench_") in only]
        if not scripts:
            print(f"no benchmark named {', '.join(sorted(only))}", file=sys.stderr)
            return 2
    for script in scripts:
        name = script.stem.removeprefix("bench_")
        print(f"== benchmark {name}", flush=True)
        section = run_one(script)
        write_atomically(RESULTS / f"{name}.md", section)
        print(section)
    assemble()
    print(f"wrote {OUTPUT}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
