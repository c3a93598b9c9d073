"""Seed B's team: 10 seeded full games, scheme team against base team (sides alternate).

Reports the scores, goals per team, kick-offs and how fast the ball left the centre circle after
each (stuck = more than 100 cycles), wall time per game and the ball holder's decision time
(egocentric world model + 35 attributes + action choice) per decision. Games run two at a time
(two worker processes), so wall times are measured under that load.
"""

from __future__ import annotations

import statistics
from concurrent.futures import ProcessPoolExecutor

GAMES = 10
TARGET_STUCK = 100


def main() -> str:
    from soccerdecide.soccer2d.games import scheme_vs_base

    with ProcessPoolExecutor(max_workers=2) as pool:
        reports = list(pool.map(scheme_vs_base, range(1, GAMES + 1)))
    rows = ["| seed | left | right | score | kick-offs | slowest kick-off escape (cycles) | wall s | "
            "median decision ms |", "|---|---|---|---|---|---|---|---|"]
    goals = {"scheme": 0, "base": 0}
    wins = {"scheme": 0, "base": 0, "draw": 0}
    decisions: list[float] = []
    stuck = 0
    for r in reports:
        goals[r.left] += r.score[0]
        goals[r.right] += r.score[1]
        if r.score[0] == r.score[1]:
            wins["draw"] += 1
        else:
            wins[r.left if r.score[0] > r.score[1] else r.right] += 1
        decisions += r.decision_seconds
        stuck += r.stuck_kick_offs
        med = statistics.median(r.decision_seconds) * 1e3 if r.decision_seconds else float("nan")
        rows.append(f"| {r.seed} | {r.left} | {r.right} | {r.score[0]}-{r.score[1]} | {len(r.kick_off_escape)} | "
                    f"{max(r.kick_off_escape) if r.kick_off_escape else '-'} | {r.wall_seconds:.1f} | {med:.2f} |")
    walls = [r.wall_seconds for r in reports]
    dec_ms = sorted(s * 1e3 for s in decisions)
    p95 = dec_ms[int(0.95 * (len(dec_ms) - 1))] if dec_ms else float("nan")
    both = goals["scheme"] > 0 and goals["base"] > 0
    out = [
        "## 2D team: scheme team vs base team (seed B)", "",
        f"{GAMES} full games (6000 cycles, noise on), seeds 1..{GAMES}, sides alternating; two games at a "
        "time on 2 cores, shared with other work (timings under load).", "",
        *rows, "",
        f"- goals: scheme {goals['scheme']}, base {goals['base']}; wins: scheme {wins['scheme']}, "
        f"base {wins['base']}, draws {wins['draw']}",
        f"- both teams score: {'yes' if both else 'NO'} (target: yes)",
        f"- kick-offs where the ball stayed in the centre circle > {TARGET_STUCK} cycles: {stuck} (target: 0)",
        f"- wall time per game: median {statistics.median(walls):.1f} s",
        f"- ball-holder decision (egocentric model + 35 attributes + action choice): median "
        f"{statistics.median(dec_ms):.2f} ms, 95th percentile {p95:.2f} ms over {len(dec_ms)} decisions",
    ]
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    print(main())
