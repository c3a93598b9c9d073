"""Can a decision rule make the `rows-every` engine as fast as its teacher? (issue 16, third round)

Judged on **validation placements only** (`trials.trial_placements(n, SEED, namespace="validation")`,
by default of seed 12345: neither the experiment's validation placements (seed 0) nor its test
placements), beside the simulated expert:

    python benchmarks/diagnose_engine_options.py MODEL.json [N_PLACEMENTS] [CANDIDATES] [SEED]
    python benchmarks/diagnose_engine_options.py results/models/frbcs_rows.json 30 \
        2x25,3x15,2x25c5,2x25c10,1x25,1x50,3x20,2x25c5r2

A candidate is `HxP` (hold x period), `HxPcC` (`engine.Consistency`'s confirm c: a pending answer is
asked again after c cycles) or `HxPcCrR` (a prototype measured here only, not in the package: after R
reversals in a row, A -> B -> A, every consultation comes c cycles after the last one, until a third
skill is chosen: "react sooner while oscillating"). For each: successes, action changes, falls, the
mean time to the goal state over the expert's, the goal criteria met, and where the time goes (the
mean time to reach the ball, the mean final alignment after it, and the share of the excess time that
comes from the trials more than 10 s slower than the expert). Not a benchmark (not run by
`make bench`); docs/experiment.md ("Reacting sooner") has its output.
"""

import sys
import time
from dataclasses import dataclass

import numpy as np

from soccerdecide.engine.consistency import Consistency, DecisionFilter
from soccerdecide.engine.humanoid import EngineSpec
from soccerdecide.experiments.humanoid_experiment import goal_check, summarise_trials
from soccerdecide.humanoid.trials import OperatorSpec, TrialThresholds, WorldSpec, run_trials


class ReversalFilter(DecisionFilter):
    """The prototype: after `reversals` switches back to the previous skill in a row, consult every
    `confirm` steps (the period is suspended) until a switch to a third skill."""

    def __init__(self, consistency: Consistency, reversals: int) -> None:
        self.reversals = reversals
        super().__init__(consistency)

    def reset(self) -> None:
        super().reset()
        self._previous, self._in_a_row = -1, 0

    def offer(self, answer: int) -> int:
        old = self.current
        out = super().offer(answer)
        if old >= 0 and out != old:
            self._in_a_row = self._in_a_row + 1 if out == self._previous else 0
            self._previous = old
        if self._in_a_row >= self.reversals:
            self._phase = self._pending_phase
        return out


@dataclass(frozen=True)
class ReversalConsistency(Consistency):
    reversals: int = 0

    def new_filter(self) -> DecisionFilter:
        return ReversalFilter(self, self.reversals) if self.reversals else DecisionFilter(self)


def parse(text: str) -> Consistency:
    body, _, r = text.partition("r")
    h, _, rest = body.partition("x")
    p, _, c = rest.partition("c")
    return ReversalConsistency(int(h), int(p), int(c) if c else None, int(r) if r else 0)


def main(argv: list[str]) -> None:
    model = argv[0]
    n = int(argv[1]) if len(argv) > 1 else 30
    names = (argv[2] if len(argv) > 2 else "2x25,3x15,2x25c5,2x25c10,1x25,1x50,3x20,2x25c5r2").split(",")
    seed = int(argv[3]) if len(argv) > 3 else 12345
    specs: list = [EngineSpec.from_file(model, name=c, consistency=parse(c)) for c in names]
    specs.append(OperatorSpec("expert"))
    t0 = time.perf_counter()
    out = run_trials(specs, n, seed, world=WorldSpec(), thresholds=TrialThresholds(), jobs=1, namespace="validation")
    expert = out["expert"].results
    e_end = np.array([r.metrics.end_time for r in expert])
    se = summarise_trials(expert)
    print(f"{n} validation placements of seed {seed}; expert (simulated): {se['successes']}/{n}, "
          f"{se['action_changes']['mean']:.1f} changes, {se['falls']['mean']:.2f} falls, "
          f"{se['end_time']['mean']:.1f} s to the goal state; {time.perf_counter() - t0:.0f} s\n")
    print("| Candidate | Success | Changes | Falls | Time to the goal state / expert's | Criteria met | "
          "Reach the ball (s) | Final alignment (s) | Excess from trials > 10 s slower |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for c in ["expert", *names]:
        res = out[c].results
        m = [r.metrics for r in res]
        reach = np.array([x.time_dis for x in m], dtype=float)
        end = np.array([x.end_time for x in m], dtype=float)
        excess = end - e_end
        share = np.sum(excess[excess > 10]) / np.sum(excess) if np.sum(excess) > 0 else float("nan")
        if c == "expert":
            print(f"| expert (simulated) | {n}/{n} | {se['action_changes']['mean']:.1f} | {se['falls']['mean']:.2f} | "
                  f"1.00 | - | {np.nanmean(reach):.1f} | {np.nanmean(end - reach):.1f} | - |")
            continue
        g = goal_check(res, expert)
        print(f"| {c} | {g['successes']}/{n} | {g['changes']:.1f} | {g['falls']:.2f} | {g['end_time_ratio']:.2f} | "
              f"{g['criteria_met']}/4 | {np.nanmean(reach):.1f} | {np.nanmean(end - reach):.1f} | "
              f"{100 * share:.0f} % |")


if __name__ == "__main__":
    main(sys.argv[1:])
