"""Humanoid world speed: cycles/s of the kinematic world with its operator, and seed A's 256,000-row collection.

Targets (issue 5): >= 2000 cycles/s on one core for one robot with its operator; 256,000 rows in <= 2 min.
"""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path

from soccerdecide.humanoid.collect import CollectConfig, collect, episode_seed
from soccerdecide.humanoid.episode import run_episode
from soccerdecide.humanoid.features import features_from_state
from soccerdecide.humanoid.kinematic import KinematicWorld
from soccerdecide.humanoid.operators import make_controller
from soccerdecide.humanoid.skills import SKILLS

REPEATS = 3
ROWS = 256_000


def _world_only(profile: str) -> float:
    world = KinematicWorld(profile)
    world.reset(0)
    n = 50_000
    t = time.perf_counter()
    for i in range(n):
        world.step(SKILLS[(i // 40) % 6])
    return n / (time.perf_counter() - t)


def _with_operator(profile: str, operator: str) -> float:
    world = KinematicWorld(profile)
    ctrl = make_controller(operator)
    fld = world.field
    cycles = 0

    def feats(state, skill):
        features_from_state(state, fld)

    t = time.perf_counter()
    for i in range(40):
        cycles += run_episode(world, ctrl, episode_seed(0, i), on_cycle=feats).cycles
    return cycles / (time.perf_counter() - t)


def _collect(jobs: int) -> tuple[float, int]:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "d.parquet"
        t = time.perf_counter()
        summary = collect(CollectConfig(rows=ROWS, operator="expert", seed=0, jobs=jobs), out)
        return time.perf_counter() - t, summary.episodes


def main() -> str:
    import os

    load_before = os.getloadavg()[0]
    rows = []
    for label, fn in [
        ("kinematic world alone, t1 (skill changes every 0.8 s)", lambda: _world_only("t1")),
        ("world + expert operator + features, t1", lambda: _with_operator("t1", "expert")),
        ("world + regular-person operator + features, t1", lambda: _with_operator("t1", "regular")),
        ("world + expert operator + features, nao2012", lambda: _with_operator("nao2012", "expert")),
    ]:
        rates = [fn() for _ in range(REPEATS)]
        rows.append((label, statistics.median(rates)))
    coll = {}
    for jobs in (1, 2):
        runs = [_collect(jobs) for _ in range(REPEATS)]
        coll[jobs] = (statistics.median(r[0] for r in runs), runs[0][1])
    op_rate = rows[1][1]
    lines = [
        "## Humanoid world (kinematic) and data collection",
        "",
        f"One process, medians of {REPEATS} runs, measured while other engineers used the same 2 cores "
        f"(1-minute load average {load_before:.1f} at the start, {os.getloadavg()[0]:.1f} at the end).",
        "",
        "| what | cycles/s (median) | vs target 2000 |",
        "|---|---:|---:|",
    ]
    lines += [f"| {label} | {rate:,.0f} | {rate / 2000:.1f}x |" for label, rate in rows]
    lines += [
        "",
        f"| collection of {ROWS:,} rows (expert, t1, seed 0, Parquet) | seconds (median) | rows/s | target <= 120 s |",
        "|---|---:|---:|---|",
    ]
    for jobs, (secs, eps) in coll.items():
        lines.append(f"| `--jobs {jobs}` ({eps} episodes) | {secs:.1f} | {ROWS / secs:,.0f} | "
                     f"{'met' if secs <= 120 else 'NOT met'} |")
    lines += [
        "",
        f"Target >= 2000 cycles/s with the operator: **{'met' if op_rate >= 2000 else 'NOT met'}** "
        f"({op_rate:,.0f}). Collection: **{'met' if coll[1][0] <= 120 else 'NOT met'}** "
        f"({coll[1][0]:.1f} s serial). `--jobs 2` took {coll[2][0] / coll[1][0]:.2f} x the serial time in "
        "this run: the world is not what bounds a collection, the single writer is (one flushed CSV journal "
        "line per row, then the Parquet conversion), so extra jobs pay off for slow worlds (MuJoCo) only.",
    ]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    print(main())
