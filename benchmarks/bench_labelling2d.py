"""Seed B's labelling of one logged game, the experiment's way before and after issue 19's pipeline work.

One full training game of the experiment (the scheme team against base, 6000 cycles, the first
training seed of `--seed 0`) is played once with its logs kept in memory as text. Then, interleaved
`REPEATS` times, side by side in this process:

* writing the logs gzipped: gzip level 9 (before) against `LOG_GZIP_LEVEL` (now), on the same text;
* replaying and labelling every kickable situation of both teams: `Replay.open(rcg)` (every show
  parsed, the .rcl read) against `Replay.open(rcg, find_rcl=False, lazy=True)` (the experiment's
  call now: shows parsed where someone can kick, no .rcl), each followed by the situations' world
  models, 35 attributes and the scheme's labels; the two give the same labels and attributes (checked).

Medians and the ratio. The game itself (the simulator and the agents) is not part of this: it is
another issue's (22) and costs the same either way.
"""

from __future__ import annotations

import gzip
import os
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

REPEATS = 3


def main() -> str:
    from soccerdecide.experiments.soccer2d_experiment import derive_seed, scheme_decisions
    from soccerdecide.soccer2d.labels.replay import Replay
    from soccerdecide.soccer2d.server.logs.writer import LOG_GZIP_LEVEL
    from soccerdecide.soccer2d.server.match import Match
    from soccerdecide.soccer2d.team.teams import make_team

    load_before = os.getloadavg()
    folder = Path(tempfile.mkdtemp(prefix="bench_labelling2d_"))
    rcg, rcl = folder / "g.rcg", folder / "g.rcl"
    t0 = time.perf_counter()
    Match(make_team("scheme", "scheme"), make_team("base", "base"), seed=derive_seed(0, "train", 0),
          rcg=rcg, rcl=rcl).run(6000)
    game_s = time.perf_counter() - t0
    texts = [rcg.read_bytes(), rcl.read_bytes()]
    gz_rcg, gz_rcl = folder / "g.rcg.gz", folder / "g.rcl.gz"
    gz_rcg.write_bytes(gzip.compress(texts[0], mtime=0))
    gz_rcl.write_bytes(gzip.compress(texts[1], mtime=0))

    def write(level: int) -> int:
        return sum(len(gzip.compress(t, compresslevel=level, mtime=0)) for t in texts)

    def label(**options) -> tuple[list, np.ndarray]:
        replay = Replay.open(gz_rcg, **options)
        situations = list(replay.situations())
        actions = [int(d.action) for d in scheme_decisions(situations)]
        return actions, np.array([s.attributes for s in situations])

    times: dict[str, list[float]] = {"gz9": [], "gznow": [], "eager": [], "lazy": []}
    sizes: dict[str, int] = {}
    results = {}
    for _ in range(REPEATS):
        for name, fn in (("gz9", lambda: write(9)), ("gznow", lambda: write(LOG_GZIP_LEVEL)),
                         ("eager", lambda: label()), ("lazy", lambda: label(find_rcl=False, lazy=True))):
            t = time.perf_counter()
            out = fn()
            times[name].append(time.perf_counter() - t)
            if name.startswith("gz"):
                sizes[name] = out
            else:
                results[name] = out
    same = results["eager"][0] == results["lazy"][0] and np.array_equal(results["eager"][1], results["lazy"][1],
                                                                          equal_nan=True)
    med = {k: statistics.median(v) for k, v in times.items()}
    load_after = os.getloadavg()
    n = len(results["lazy"][0])
    loaded = max(load_before[0], load_after[0]) > 2.5
    return "\n".join([
        "## Labelling a logged 2D game (the experiment's replay path)",
        "",
        f"One experiment training game (scheme vs base, 6000 cycles, {n} kickable situations of both teams; "
        f"the game took {game_s:.1f} s and is not part of the figures), {REPEATS} interleaved repeats, medians; "
        f"load average {load_before[0]:.1f} before, {load_after[0]:.1f} after"
        + (" (measured under load: read the ratios)." if loaded else "."),
        "",
        "| Step | Before (s) | Now (s) | Ratio |",
        "|---|---:|---:|---:|",
        f"| gzip the .rcg and .rcl (level 9 -> {LOG_GZIP_LEVEL}; {sizes['gz9'] / 1e6:.2f} -> "
        f"{sizes['gznow'] / 1e6:.2f} MB) | {med['gz9']:.2f} | {med['gznow']:.2f} | {med['gz9'] / med['gznow']:.1f}x |",
        f"| replay + world models + attributes + scheme labels (every show and the .rcl -> lazy shows, no .rcl) | "
        f"{med['eager']:.2f} | {med['lazy']:.2f} | {med['eager'] / med['lazy']:.1f}x |",
        f"| **both** | **{med['gz9'] + med['eager']:.2f}** | **{med['gznow'] + med['lazy']:.2f}** | "
        f"**{(med['gz9'] + med['eager']) / (med['gznow'] + med['lazy']):.1f}x** |",
        "",
        f"Same labels and attributes both ways: {'yes' if same else 'NO'}.",
        "",
    ]) + "\n"


if __name__ == "__main__":  # pragma: no cover
    print(main())
