"""Embedded 2D simulator: wall time of a full 6000-cycle 11 v 11 game between two `simple` teams.

Target (issue 9): <= 44 s per game including the teams' decisions (the real rcssserver with two
HELIOS-base teams needs ~44 s on this machine). Measured with and without writing the .rcg + .rcl.
"""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path

RUNS = 3
TARGET_S = 44.0


def one_game(seed: int, folder: Path | None) -> tuple[float, int, int, tuple[int, int]]:
    from soccerdecide.soccer2d.match import Match
    from soccerdecide.soccer2d.teams import make_teams

    left, right = make_teams("simple", "simple")
    rcg = folder / f"g{seed}.rcg" if folder else None
    rcl = folder / f"g{seed}.rcl" if folder else None
    started = time.perf_counter()
    match = Match(left, right, seed=seed, rcg=rcg, rcl=rcl)
    result = match.run()
    wall = time.perf_counter() - started
    return wall, result.steps, result.time, result.score


def main() -> str:
    rows = []
    medians = {}
    with tempfile.TemporaryDirectory() as tmp:
        for label, folder in (("no logs", None), ("with .rcg + .rcl", Path(tmp))):
            walls, steps, scores = [], [], []
            for seed in range(RUNS):
                wall, n_steps, t, score = one_game(seed, folder)
                assert t == 6000
                walls.append(wall)
                steps.append(n_steps)
                scores.append(f"{score[0]}-{score[1]}")
            med = statistics.median(walls)
            medians[label] = med
            rate = statistics.median(s / w for s, w in zip(steps, walls, strict=True))
            rows.append(f"| {label} | {med:.1f} | {min(walls):.1f} | {max(walls):.1f} | {rate:.0f} | "
                        f"{', '.join(scores)} |")
    worst = max(medians.values())
    ratio = medians["with .rcg + .rcl"] / medians["no logs"]
    return "\n".join([
        "## soccer2d: full game in the embedded simulator",
        "",
        f"Full 6000-cycle games, `simple` vs `simple`, seeds 0..{RUNS - 1}, noise on, {RUNS} runs each; "
        "wall time includes the 22 agents' decisions. Measured while other engineers were using the "
        "machine (2 cores), so the times are noisy: medians.",
        "",
        "| logging | median s / game | min s | max s | cycles/s (median) | scores |",
        "|---|---:|---:|---:|---:|---|",
        *rows,
        "",
        f"Logging costs x{ratio:.2f}. Target: <= {TARGET_S:.0f} s per game (the real rcssserver with two "
        f"HELIOS-base teams, ~44 s here): **{'met' if worst <= TARGET_S else 'NOT met'}** "
        f"({worst:.1f} s, {TARGET_S / worst:.1f}x faster than the real server's game).",
    ])


if __name__ == "__main__":
    print(main())
