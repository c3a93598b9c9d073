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


def one_game(seed: int, folder: Path | None) -> tuple[float, float, int, int, tuple[int, int]]:
    from soccerdecide.soccer2d.server.match import Match
    from soccerdecide.soccer2d.team.teams import make_teams

    left, right = make_teams("simple", "simple")
    rcg = folder / f"g{seed}.rcg" if folder else None
    rcl = folder / f"g{seed}.rcl" if folder else None
    started, cpu_started = time.perf_counter(), time.process_time()
    match = Match(left, right, seed=seed, rcg=rcg, rcl=rcl)
    result = match.run()
    wall, cpu = time.perf_counter() - started, time.process_time() - cpu_started
    return wall, cpu, result.steps, result.time, result.score


def main() -> str:
    rows = []
    medians, cpu_medians = {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        for label, folder in (("no logs", None), ("with .rcg + .rcl", Path(tmp))):
            walls, cpus, steps, scores = [], [], [], []
            for seed in range(RUNS):
                wall, cpu, n_steps, t, score = one_game(seed, folder)
                assert t == 6000
                walls.append(wall)
                cpus.append(cpu)
                steps.append(n_steps)
                scores.append(f"{score[0]}-{score[1]}")
            med = statistics.median(walls)
            medians[label] = med
            cpu_medians[label] = statistics.median(cpus)
            rate = statistics.median(s / w for s, w in zip(steps, walls, strict=True))
            rows.append(f"| {label} | {med:.1f} | {min(walls):.1f} | {max(walls):.1f} | "
                        f"{cpu_medians[label]:.1f} | {rate:.0f} | {', '.join(scores)} |")
    worst = max(medians.values())
    ratio = cpu_medians["with .rcg + .rcl"] / cpu_medians["no logs"]
    return "\n".join([
        "## soccer2d: full game in the embedded simulator",
        "",
        f"Full 6000-cycle games, `simple` vs `simple`, seeds 0..{RUNS - 1}, noise on, {RUNS} runs each; "
        "wall time includes the 22 agents' decisions. Measured while other engineers were using the "
        "machine (2 cores), so the times are noisy: medians.",
        "",
        "| logging | median wall s / game | min s | max s | median CPU s | steps/s (median) | scores |",
        "|---|---:|---:|---:|---:|---:|---|",
        *rows,
        "",
        f"Writing the logs costs x{ratio:.2f} in CPU time (CPU time is less disturbed by the other "
        "processes than wall time; a step is one server cycle, including the before-kick-off and "
        f"stopped-clock cycles). Target: <= {TARGET_S:.0f} s per game (the real rcssserver with two "
        f"HELIOS-base teams, ~44 s here): **{'met' if worst <= TARGET_S else 'NOT met'}** "
        f"({worst:.1f} s, {TARGET_S / worst:.1f}x faster than the real server's game).",
    ])


if __name__ == "__main__":
    print(main())
