"""Seed B's team: 10 seeded full games, scheme team against base team (sides alternate).

Reports the scores, goals per team, kick-offs and how fast the ball left the centre circle after
each (stuck = more than 100 cycles), wall time per game and the ball holder's decision time
(egocentric world model + 35 attributes + action choice) per decision. Games run two at a time
(two worker processes; `TEAM2D_JOBS=1`: one at a time, on a machine shared with others), so wall times
are measured under that load.
"""

from __future__ import annotations

import os
import statistics
from concurrent.futures import ProcessPoolExecutor

GAMES = 10
JOBS = int(os.environ.get("TEAM2D_JOBS", "2"))
TARGET_STUCK = 100


def main() -> str:
    from soccerdecide.soccer2d.labels.games import scheme_vs_base

    with ProcessPoolExecutor(max_workers=JOBS) as pool:
        reports = list(pool.map(scheme_vs_base, range(1, GAMES + 1)))
    rows = ["| seed | left | right | score | kick-offs | slowest kick-off escape (cycles) | wall s | "
            "scheme median decision ms |", "|---|---|---|---|---|---|---|---|"]
    goals = {"scheme": 0, "base": 0}
    wins = {"scheme": 0, "base": 0, "draw": 0}
    decisions: dict[str, list[float]] = {"scheme": [], "base": []}
    stuck = 0
    for r in reports:
        goals[r.left] += r.score[0]
        goals[r.right] += r.score[1]
        if r.score[0] == r.score[1]:
            wins["draw"] += 1
        else:
            wins[r.left if r.score[0] > r.score[1] else r.right] += 1
        for name, secs in r.decision_seconds.items():
            decisions[name] += secs
        stuck += r.stuck_kick_offs
        med = statistics.median(r.decision_seconds["scheme"]) * 1e3
        rows.append(f"| {r.seed} | {r.left} | {r.right} | {r.score[0]}-{r.score[1]} | {len(r.kick_off_escape)} | "
                    f"{max(r.kick_off_escape) if r.kick_off_escape else '-'} | {r.wall_seconds:.1f} | {med:.2f} |")
    walls = [r.wall_seconds for r in reports]

    def timing(name: str) -> str:
        ms = sorted(s * 1e3 for s in decisions[name])
        return (f"median {statistics.median(ms):.2f} ms, 95th percentile {ms[int(0.95 * (len(ms) - 1))]:.2f} ms "
                f"over {len(ms)} decisions")
    both = goals["scheme"] > 0 and goals["base"] > 0
    out = [
        "## 2D team: scheme team vs base team (seed B)", "",
        f"{GAMES} full games (6000 cycles, noise on), seeds 1..{GAMES}, sides alternating; "
        f"{'one game' if JOBS == 1 else f'{JOBS} games'} at a time on 2 cores, shared with other work "
        "(timings under load).", "",
        *rows, "",
        f"- goals: scheme {goals['scheme']}, base {goals['base']}; wins: scheme {wins['scheme']}, "
        f"base {wins['base']}, draws {wins['draw']}",
        f"- both teams score: {'yes' if both else 'NO'} (target: yes)",
        f"- kick-offs where the ball stayed in the centre circle > {TARGET_STUCK} cycles: {stuck} (target: 0)",
        f"- wall time per game: median {statistics.median(walls):.1f} s",
        "- ball-holder decision per cycle (egocentric model + 35 attributes + action choice): "
        f"scheme team {timing('scheme')}; base team {timing('base')}",
    ]
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    print(main())
