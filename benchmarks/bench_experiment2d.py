"""Seed B's full experiment (`soccerdecide soccer2d experiment`, default sizes): wall time per phase.

Environment knobs: BENCH_EXPERIMENT2D_JOBS (2), BENCH_EXPERIMENT2D_OUT (a temporary folder). The
machine is shared; its load average is printed next to the numbers. Target: the default run well
under 10-15 minutes on 2 cores (the issue); we hold it to 600 s.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

TARGET_S = 600.0


def main() -> str:
    from soccerdecide.experiments.soccer2d_experiment import Soccer2dExperimentConfig, run_experiment

    jobs = int(os.environ.get("BENCH_EXPERIMENT2D_JOBS", "2"))
    out = Path(os.environ.get("BENCH_EXPERIMENT2D_OUT") or tempfile.mkdtemp(prefix="bench_experiment2d_"))
    cfg = Soccer2dExperimentConfig(jobs=jobs)
    load_before = os.getloadavg()
    t0 = time.perf_counter()
    res = run_experiment(cfg, out, show_progress=False)
    wall = time.perf_counter() - t0
    load_after = os.getloadavg()
    r = res.results
    t = r["timings_s"]
    n_train = cfg.games
    n_test = len(cfg.sizes) * cfg.test_draws * 2 * cfg.test_games
    lanes = "lanes_tree" in t
    n_test += 2 * cfg.test_games if lanes else 0  # the seedb+lanes tree's own test games (pruned, unpruned)
    n_match = len(r["table4"]["games"])
    n_games = n_train + n_test + n_match
    met = "met" if wall <= TARGET_S else "NOT met"
    return "\n".join([
        "## 2D experiment (seed B's Tables 1-4)",
        "",
        f"`soccerdecide soccer2d experiment --jobs {jobs}` (defaults: {cfg.games} training games, sizes "
        f"{','.join(map(str, cfg.sizes))} x {cfg.draws} draws, {cfg.match_games} Table 4 games per team and "
        f"opponent; {n_games} full games of 6000 cycles in all); load average {load_before[0]:.1f} before, "
        f"{load_after[0]:.1f} after (2 cores, shared with other work).",
        "",
        "| Phase | Wall time (s) |",
        "|---|---:|",
        f"| training games + replay + labelling ({n_train} games, {r['data']['examples']} examples) | {t['data']:.1f} |",
        f"| C4.5 trees ({len(cfg.sizes) * cfg.draws}, each written as two model files) | {t['trees']:.1f} |",
        *([f"| seedb+lanes extension: its choice on held-out training games (6 candidates) and its tree | "
           f"{t['lanes_tree']:.1f} |"] if lanes else []),
        f"| Table 3 test games ({n_test}) + replay + labelling + classification | {t['test_games']:.1f} |",
        f"| Table 4 games ({n_match}, no logs) + every tree on the held-out set + FRBCS, MLP | "
        f"{t['table4_and_learners']:.1f} |",
        f"| report and plots | {t['report']:.1f} |",
        f"| **total** | **{wall:.1f}** |",
        "",
        "Profile: the summed wall seconds of each kind of task in its worker (with 2 jobs a stage takes about "
        "half its tasks' sum; one pool runs every stage, and Table 4's scheme-team games are filler work "
        "queued at the start, so they run inside the earlier stages' wall times):",
        "",
        "| Tasks | Seconds |",
        "|---|---:|",
        *[f"| {k.replace('_', ' ')} | {v:.1f} |" for k, v in t["task_s"].items() if not isinstance(v, dict)],
        *[f"| Table 4: {k} (wall; CPU of its worker) | {v:.1f}; {t['task_s'].get('table4_games_cpu', {}).get(k, 0.0):.1f} |"
          for k, v in t["task_s"]["table4_games"].items()],
        *[f"| {k} fits | {v:.1f} |" for k, v in t["task_s"]["learners"].items()],
        "",
        f"Target: default run <= {TARGET_S:.0f} s on this machine: **{met}** ({wall:.0f} s, {jobs} jobs)"
        + (" - measured under load, not the idle machine's figure." if max(load_before[0], load_after[0]) > 2.5
           else "."),
        "",
    ]) + "\n"

if __name__ == "__main__":  # pragma: no cover
    print(main())
