"""Scale-out on Dask (`--cluster`): throughput of a fixed workload with 1 and 2 workers, side by side.

The workload is the trials phase of seed A's experiment, reduced: the expert and the naive controller on
the same `CLUSTER_BENCH_TRIALS` placements (default 40) of the kinematic T1 world, `run_trials` in
tasks of 5 trials (`humanoid.trials`). Each repeat times, one after the other, the in-process run
(`--jobs 1`) and the same calls on a LocalCluster of 1 and of 2 single-threaded worker processes on
127.0.0.1 (`soccerdecide.cluster`, what `--cluster local:N` starts; both clusters started before the
repeats, their start-up timed apart), and checks that all three give the same trial results. Medians
of `REPEATS`; the scaling ratio is trials/s with 2 workers over trials/s with 1.
"""

from __future__ import annotations

import os
import statistics
import time

REPEATS = int(os.environ.get("CLUSTER_BENCH_REPEATS", "3"))
TRIALS = int(os.environ.get("CLUSTER_BENCH_TRIALS", "40"))
SEED = 0


def _workload():
    from soccerdecide.humanoid.trials import OperatorSpec, TrialThresholds, run_trials

    specs = [OperatorSpec("expert"), OperatorSpec("naive")]
    out = run_trials(specs, TRIALS, SEED, thresholds=TrialThresholds(timeout_s=60.0))
    return {name: [r.row() for r in o.results] for name, o in out.items()}


def _timed(context) -> tuple[float, dict]:
    with context:
        t = time.perf_counter()
        results = _workload()
        return time.perf_counter() - t, results


def main() -> str:
    import contextlib

    from soccerdecide.cluster import ClusterSpec, activated, connect

    load_before = os.getloadavg()[0]
    started, startup = {}, []
    for n in (1, 2):  # what `--cluster local:N` starts; timed until every worker is registered
        t = time.perf_counter()
        started[n] = connect(ClusterSpec(f"local:{n}", local_workers=n))
        startup.append(time.perf_counter() - t)
    times: dict[str, list[float]] = {"serial": [], "1": [], "2": []}
    reference = None
    try:
        for _ in range(REPEATS + 1):  # the first round warms the workers (imports, numba cache): not counted
            for key, ctx in (("serial", contextlib.nullcontext()), ("1", activated(started[1])),
                             ("2", activated(started[2]))):
                secs, results = _timed(ctx)
                reference = reference or results
                assert results == reference, f"{key}: results differ from the in-process run"
                times[key].append(secs)
    finally:
        for c in started.values():
            c.close()
    load_after = os.getloadavg()[0]
    n_trials = 2 * TRIALS
    med = {k: statistics.median(v[1:]) for k, v in times.items()}
    rate = {k: n_trials / v for k, v in med.items()}
    lines = [
        "## Scale-out on Dask (`--cluster`)",
        "",
        f"Fixed workload: the trials phase of seed A's experiment, reduced (expert and naive controllers on the "
        f"same {TRIALS} placements of the kinematic T1 world, {n_trials} trials in tasks of 5; "
        "`humanoid.trials.run_trials`). Side by side in one run, interleaved, median of "
        f"{REPEATS} repeats after a warm-up round; every run gave the same trial results as the in-process one.",
        "",
        "| run | median s | trials/s | vs 1 worker |",
        "|---|---|---|---|",
        f"| in-process (`--jobs 1`) | {med['serial']:.2f} | {rate['serial']:.1f} | {rate['serial'] / rate['1']:.2f} x |",
        f"| `--cluster local:1` (1 worker) | {med['1']:.2f} | {rate['1']:.1f} | 1.00 x |",
        f"| `--cluster local:2` (2 workers) | {med['2']:.2f} | {rate['2']:.1f} | {rate['2'] / rate['1']:.2f} x |",
        "",
        f"Scaling ratio, 2 workers over 1: **{rate['2'] / rate['1']:.2f} x** (ideal 2 on 2 idle cores). "
        f"Starting a local cluster (scheduler + workers, until they are registered): median "
        f"{statistics.median(startup):.1f} s, paid once per command. 1-minute load average {load_before:.1f} "
        f"before, {load_after:.1f} after (2 cores; above ~1, other work competed for them).",
        "",
        "The full seed A experiment on the real T1 world (`--world mujoco`, `--jobs 2`): 4,011 s on this machine, "
        "section experiment_t1.",
    ]
    return "\n".join(lines)
