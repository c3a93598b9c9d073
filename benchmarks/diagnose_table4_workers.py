"""Why Table 4's games cost more per task in the experiment's two workers than one game alone (issue 19).

    python benchmarks/diagnose_table4_workers.py MODEL_FILE [GAMES] [CYCLES]

Plays the same GAMES Table 4 games (tree vs base, scheme vs base; no logs; the experiment's
`play_pairing_game` on seeds 0..GAMES-1) three ways and prints, per task, the wall time, the CPU time of
the worker (process time), and the task's parts measured inside it (first-task imports, model load and team
construction, `Match.run`):

1. one at a time in this process (`--jobs 1`);
2. through `parallel.ordered_map(2, ...)`, the experiment's path (joblib's loky workers).

Each task also times reading and rebuilding the model file from scratch (`ModelSelector(path)`, what every
game did before `soccer2d_matches.selector_for` kept one loaded model per worker).

The CPU seconds of one game alone against the same game beside another one say how much of the gap is
two games sharing the machine (caches, memory bandwidth, other users) and how much is per-task overhead
(imports, model loading, pickling). Not a benchmark (not run by `make bench`); docs/experiment2d.md
("Where Table 4's time goes") has its output.
"""

from __future__ import annotations

import json
import os
import sys
import time


def timed_game(policy: str, team: str, seed: int, side: str, cycles: int) -> dict:
    """One no-log embedded game with its parts timed inside the worker (wall and process time)."""
    w0, c0 = time.perf_counter(), time.process_time()
    fresh = "soccerdecide.soccer2d.server.match" not in sys.modules
    from soccerdecide.engine.soccer2d import ModelSelector
    from soccerdecide.experiments.soccer2d_matches import selector_for
    from soccerdecide.soccer2d.server.match import Match
    from soccerdecide.soccer2d.team.teams import make_team
    from soccerdecide.soccer2d.team.teams.base import BaseTeam

    import_s = time.perf_counter() - w0
    load_s = load_cpu_s = 0.0
    if policy.startswith("model:"):
        t, c = time.perf_counter(), time.process_time()
        ModelSelector(policy[len("model:"):])
        load_s, load_cpu_s = time.perf_counter() - t, time.process_time() - c
    w1, c1 = time.perf_counter(), time.process_time()
    if policy.startswith("model:"):
        ours = BaseTeam(team, action_selector=selector_for(policy[len("model:"):]))
    else:
        ours = make_team(policy, team)
    other = make_team("base", "base")
    left, right = (ours, other) if side == "l" else (other, ours)
    match = Match(left, right, seed=seed, rcg=None, rcl=None)
    w2, c2 = time.perf_counter(), time.process_time()
    result = match.run(cycles)
    w3, c3 = time.perf_counter(), time.process_time()
    del ModelSelector
    return {"pid": os.getpid(), "team": team, "seed": seed, "fresh_worker": fresh, "score": list(result.score),
            "import_s": import_s, "model_load_s": load_s, "setup_s": w2 - w1,
            "setup_cpu_s": c2 - c1, "run_s": w3 - w2, "run_cpu_s": c3 - c2,
            "model_load_cpu_s": load_cpu_s, "wall_s": w3 - w0 - load_s, "cpu_s": c3 - c0 - load_cpu_s}


def main(argv: list[str]) -> dict:
    from soccerdecide.parallel import ordered_map

    model, games = argv[0], int(argv[1]) if len(argv) > 1 else 4
    cycles = int(argv[2]) if len(argv) > 2 else 1500
    calls = [(timed_game, (f"model:{os.path.abspath(model)}" if team == "tree" else "scheme", team, k,
                           "l" if k % 2 == 0 else "r", cycles))
             for team in ("tree", "scheme") for k in range(games)]
    out = {}
    for name, jobs in (("alone (jobs 1)", 1), ("two workers (jobs 2)", 2)):
        t0 = time.perf_counter()
        rows = list(ordered_map(jobs, calls))
        out[name] = {"stage_wall_s": time.perf_counter() - t0, "tasks": rows,
                     "task_wall_sum_s": sum(r["wall_s"] for r in rows), "task_cpu_sum_s": sum(r["cpu_s"] for r in rows)}
    alone, pair = out["alone (jobs 1)"]["tasks"], out["two workers (jobs 2)"]["tasks"]
    assert [r["score"] for r in alone] == [r["score"] for r in pair], "a game's score depends on where it ran"
    out["ratio_cpu_pair_over_alone"] = out["two workers (jobs 2)"]["task_cpu_sum_s"] / out["alone (jobs 1)"]["task_cpu_sum_s"]
    out["ratio_run_cpu_pair_over_alone"] = (sum(r["run_cpu_s"] for r in pair) / sum(r["run_cpu_s"] for r in alone))
    out["load_average"] = os.getloadavg()
    return out


if __name__ == "__main__":  # pragma: no cover
    print(json.dumps(main(sys.argv[1:]), indent=1))
