"""Seed A's full experiment: wall time (256,000 rows, 10-fold CV in two protocols, engine options on the
validation placements, 100 test trials x every controller), the decision latency of each engine kind
(median and p99), and the per-cycle cost of an engine controller per cycle / with a hold / with a period.

Environment knobs (defaults = the issue's full size): BENCH_EXPERIMENT_ROWS (256000),
BENCH_EXPERIMENT_TRIALS (100), BENCH_EXPERIMENT_JOBS (2), BENCH_EXPERIMENT_OUT (a temporary folder).
Latency is measured twice: inside the trials (every cycle of every engine trial, as the robot uses
it) and standalone (the same 20,000 recorded feature rows through each engine, 3 rounds; the median
round is reported). The machine is shared; its load average is printed next to the numbers.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

import numpy as np

TARGET_S = 600.0
STANDALONE_ROWS = 20_000


def _standalone_latency(models: Path, X: np.ndarray) -> dict[str, tuple[float, float, float]]:
    from soccerdecide.engine.humanoid import load_humanoid_engine

    out = {}
    for kind in ("frbcs", "c45", "mlp"):
        rounds = []
        for _ in range(3):
            engine = load_humanoid_engine(models / f"{kind}.json")
            for x in X:
                engine.decide(x)
            us = engine.latencies_ns() / 1000.0
            rounds.append((float(np.median(us)), float(np.percentile(us, 99)), float(us.sum() / 1e6)))
        rounds.sort()
        out[kind] = rounds[1]
    return out


def _controller_cost(models: Path, states, field) -> list[tuple[str, float, float]]:
    """us per act() of an EngineController over recorded states: per cycle, hold 5, period 10 (median of 3)."""
    from soccerdecide.engine.consistency import Consistency
    from soccerdecide.engine.humanoid import EngineController, load_humanoid_engine

    out = []
    for label, cons in (("per cycle (hold 1, period 1)", Consistency()), ("hold 5", Consistency(hold=5)),
                        ("period 10", Consistency(period=10))):
        rounds = []
        for _ in range(3):
            ctl = EngineController(load_humanoid_engine(models / "frbcs.json"), consistency=cons)
            ctl.reset(0, field)
            t0 = time.perf_counter_ns()
            for st in states:
                ctl.act(st)
            rounds.append((time.perf_counter_ns() - t0) / 1000.0 / len(states))
        rounds.sort()
        out.append((label, rounds[1], float(ctl.engine.latencies_ns().size) / len(states)))
    return out


def main() -> str:
    from soccerdecide.data.io import read_dataset
    from soccerdecide.experiments.humanoid_experiment import ExperimentConfig, run_experiment

    rows = int(os.environ.get("BENCH_EXPERIMENT_ROWS", "256000"))
    trials = int(os.environ.get("BENCH_EXPERIMENT_TRIALS", "100"))
    jobs = int(os.environ.get("BENCH_EXPERIMENT_JOBS", "2"))
    out = Path(os.environ.get("BENCH_EXPERIMENT_OUT") or tempfile.mkdtemp(prefix="bench_experiment_"))
    load_before = os.getloadavg()
    t0 = time.perf_counter()
    res = run_experiment(ExperimentConfig(rows=rows, alpha=10, trials=trials, seed=0, jobs=jobs), out,
                         show_progress=False)
    wall = time.perf_counter() - t0
    load_after = os.getloadavg()
    r = res.results
    t = r["timings_s"]

    ds = read_dataset(out / "dataset.parquet")
    pick = np.random.default_rng(0).choice(ds.n_rows, size=min(STANDALONE_ROWS, ds.n_rows), replace=False)
    standalone = _standalone_latency(out / "models", np.ascontiguousarray(ds.X[np.sort(pick)]))

    from soccerdecide.humanoid.episode import run_episode
    from soccerdecide.humanoid.operators import make_controller
    from soccerdecide.humanoid.worlds import make_world

    world = make_world("kinematic", "t1", "simspark")
    ep = run_episode(world, make_controller("expert"), 5, keep_trace=True)
    states = [st for st, _ in ep.trace] * max(1, 20_000 // max(1, len(ep.trace)))
    cost = _controller_cost(out / "models", states, world.field)

    full = rows == 256_000 and trials == 100
    met = "met" if wall <= TARGET_S else "NOT met"
    lines = [
        "## Experiment (seed A's Tables 2, 4, 5)",
        "",
        f"`soccerdecide humanoid experiment --rows {rows} --alpha 10 --trials {trials} --seed 0 --world kinematic "
        f"--jobs {jobs}`{'' if full else ' (reduced size: not the issue target)'}; load average "
        f"{load_before[0]:.1f} before, {load_after[0]:.1f} after (2 cores, shared with other work).",
        "",
        "| Phase | Wall time (s) |",
        "|---|---:|",
        *[f"| {name.replace('_', ' ')} | {t[name]:.1f} |" for name in
          ("data", "cross_validation", "learning_curve", "final_models", "validation", "trials", "report")],
        f"| **total** | **{wall:.1f}** |",
        "",
        f"Target: full experiment <= {TARGET_S:.0f} s on this machine: **{met}** ({wall:.0f} s, {jobs} jobs"
        f"{'' if full else ', reduced size'}).",
        "",
        "| Engine | Median in trials (us) | p99 in trials (us) | Decisions in trials | "
        f"Median standalone (us) | p99 standalone (us) | Standalone: {len(pick)} decisions (s) |",
        "|---|---:|---:|---:|---:|---:|---:|",
    ]
    for kind in ("frbcs", "c45", "mlp"):
        lt = r["latency"][f"{kind}_engine"]
        med, p99, total = standalone[kind]
        lines.append(f"| {kind} | {lt['median_us']:.1f} | {lt['p99_us']:.1f} | {lt['decisions']} | {med:.1f} | "
                     f"{p99:.1f} | {total:.2f} |")
    lines += ["", "Latency = time inside `DecisionEngine.decide` (model fast path; the features are computed "
              "before). A 20 ms cycle leaves the budget untouched for every kind; p99 in trials includes "
              "preemption by other processes on the loaded machine.", "",
              f"Engine controller per cycle (FRBCS, `EngineController.act` on {len(states)} recorded states of an "
              "expert episode: features + model + hold/period filter; median of 3 rounds, side by side):", "",
              "| Options | us per cycle | Model consultations per cycle |", "|---|---:|---:|",
              *[f"| {label} | {us:.2f} | {frac:.2f} |" for label, us, frac in cost], "",
              "The hold costs a few integer comparisons per cycle beyond the model; a period p skips the "
              "features and the model on p - 1 cycles in p."]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":  # pragma: no cover
    print(main())
