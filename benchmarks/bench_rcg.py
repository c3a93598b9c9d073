"""Reading game logs (`read_rcg`): a full 6000-cycle game of our simulator as text v6 (plain, gzip) and binary v3.

The game: `Match(simple, simple, seed=0, rcg=...).run(6000)` (both halves, every stopped-clock
repeat). The same game is written as binary format 3 with `write_rcg_v3`. Each file is read 5 times;
the table gives medians of wall time, MB/s (bytes of the file on disk, and of the uncompressed
content) and shows/s. For comparison, the reader on `main` before this change (text only, no
unknown-line bookkeeping) is timed on the same text file in the same run when git can give it.

The experiment reads many such logs; the real server needs about 44 s to play one (README of the
shared rcss2d folder), so a reader at a few seconds per game is never the bottleneck.
"""

from __future__ import annotations

import gzip
import importlib.util
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from soccerdecide.soccer2d.server.logs.rcg import read_rcg
from soccerdecide.soccer2d.server.logs.rcg3 import write_rcg_v3
from soccerdecide.soccer2d.server.match import Match
from soccerdecide.soccer2d.team.teams import make_teams

REPEATS = 5
HERE = Path(__file__).resolve().parent


def timed(fn, repeats: int = REPEATS) -> tuple[float, object]:
    walls, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        walls.append(time.perf_counter() - t0)
    return statistics.median(walls), out


def old_reader(folder: Path, commit: str = "bfae80d", file: str = "src/soccerdecide/soccer2d/logs/rcg.py",
               name: str = "old_rcg"):
    """`read_rcg` as it was at `commit` (default: main before the format-3 / unknown-lines work); None if
    git cannot say or that module no longer imports against today's package (its imports moved)."""
    try:
        src = subprocess.run(["git", "show", f"{commit}:{file}"], cwd=HERE,
                             capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    path = folder / f"{name}.py"
    path.write_text(src)
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    assert spec.loader is not None
    try:
        spec.loader.exec_module(module)
    except ImportError:
        return None
    return module.read_rcg


def main() -> str:
    folder = Path(tempfile.mkdtemp(prefix="bench_rcg"))
    left, right = make_teams("simple", "simple")
    text = folder / "game.rcg"
    t0 = time.perf_counter()
    result = Match(left, right, seed=0, rcg=text).run(6000)
    play = time.perf_counter() - t0
    packed = folder / "game.rcg.gz"
    packed.write_bytes(gzip.compress(text.read_bytes(), compresslevel=6, mtime=0))
    log = read_rcg(text)
    binary = write_rcg_v3(log, folder / "game3.rcg")
    binary_gz = write_rcg_v3(log, folder / "game3.rcg.gz")
    raw_sizes = {text: text.stat().st_size, packed: text.stat().st_size, binary: binary.stat().st_size,
                 binary_gz: binary.stat().st_size}
    rows = []
    n_shows = len(log.shows)
    repeats = log.repeated_cycles()
    old = old_reader(folder)
    # issue 21 split logs/rcg.py by concept: the one-module reader just before, timed beside it
    unsplit = old_reader(folder, "8f90eee", "src/soccerdecide/soccer2d/server/logs/rcg.py", "unsplit_rcg")
    old_walls: list[float] = []
    unsplit_walls: list[float] = []
    for label, path in (("text v6, plain", text), ("text v6, gzip", packed), ("binary v3, plain", binary),
                        ("binary v3, gzip", binary_gz)):
        walls = []
        for k in range(REPEATS):
            if path is text and unsplit is not None and k % 2:  # every other time first: no order effect
                wall, got = timed(lambda: unsplit(text), 1)
                assert len(got.shows) == n_shows
                unsplit_walls.append(wall)
            wall, got = timed(lambda p=path: read_rcg(p), 1)
            assert len(got.shows) == n_shows and not got.unknown_lines
            walls.append(wall)
            if path is text and old is not None:  # interleaved, so both see the same machine load
                wall, got = timed(lambda: old(text), 1)
                assert len(got.shows) == n_shows
                old_walls.append(wall)
            if path is text and unsplit is not None and not k % 2:
                wall, got = timed(lambda: unsplit(text), 1)
                assert len(got.shows) == n_shows
                unsplit_walls.append(wall)
        rows.append((label, path.stat().st_size, raw_sizes[path], statistics.median(walls)))
    old_row = None
    if old_walls:
        old_row = ("text v6, plain: reader on main before", text.stat().st_size, text.stat().st_size,
                   statistics.median(old_walls))
    unsplit_row = None
    if unsplit_walls:
        unsplit_row = ("text v6, plain: reader before the split (8f90eee)", text.stat().st_size,
                       text.stat().st_size, statistics.median(unsplit_walls))

    lines = ["## rcg: reading game logs (`read_rcg`)", "",
             f"One full game of our simulator (`simple` vs `simple`, seed 0, 6000 cycles, {result.score[0]}-"
             f"{result.score[1]}, played in {play:.1f} s): {n_shows} shows ({len(repeats)} cycles repeated "
             f"{'/'.join(sorted({str(n) for n in repeats.values()}))} times while the clock stopped; no show at "
             f"{', '.join(map(str, log.missing_cycles())) or '-'}). Median of {REPEATS} reads each.", "",
             "| file | size on disk | uncompressed | median s | MB/s on disk | MB/s uncompressed | shows/s |",
             "|---|---:|---:|---:|---:|---:|---:|"]
    for label, disk, raw, wall in rows + [r for r in (old_row, unsplit_row) if r]:
        lines.append(f"| {label} | {disk / 1e6:.1f} MB | {raw / 1e6:.1f} MB | {wall:.2f} | {disk / 1e6 / wall:.1f} "
                     f"| {raw / 1e6 / wall:.1f} | {n_shows / wall:,.0f} |")
    text_wall = rows[0][3]
    lines += ["", f"A full game reads in {text_wall:.2f} s as plain text and {rows[2][3]:.2f} s as binary v3; the "
              f"real server takes ~44 s to play one, so reading is {44 / text_wall:.0f}x faster than playing."]
    if old_row:
        lines.append(f"Against the reader before (no unknown-line bookkeeping, no validation of show lines): "
                     f"x{old_row[3] / text_wall:.2f} (>1 = the new reader is faster).")
    if unsplit_row:
        lines.append(f"Against the same reader in one module, before issue 21 split rcg.py by concept (8f90eee), "
                     f"interleaved, each first every other time: x{unsplit_row[3] / text_wall:.2f} (1 = as fast).")
    for p in folder.iterdir():
        p.unlink()
    folder.rmdir()
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    print(main())
