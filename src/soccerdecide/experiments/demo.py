"""The demo behind `make demo`: reduced but complete runs of both seeds' evaluations.

Seed A: a simulated expert drives the robot for `rows` rows; the critical rows go through 10-fold CV
of FRBCS, MLP and C4.5, grouped by episode and row-level (Table 2); the final models become decision
engines whose hold/period are chosen on 10 validation placements, and run, with the simulated people
and the naive controller, on the same `trials` test placements (Tables 4 and 5). The
full-size run is `soccerdecide humanoid experiment` (256,000 rows, 100 trials).

Seed B: a game of the scheme team against the base team, its kickable-ball situations replayed and
labelled by the scheme, C4.5 trees from 250..750 examples, each tree playing a test game, the
largest one and the scheme team playing base on the same 3 short seeds, and the tree playing the
scheme team (a reduced Table 4: the report says it decides nothing). The full-size run is
`soccerdecide soccer2d experiment`.
The demo calls the experiments' functions (as the two commands do) and prints what those commands print,
each run announced by the command that does the same, and where the reports are.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from pathlib import Path
from typing import Any

DEMO_ROWS = 20_000
DEMO_TRIALS = 12
DEMO_VALIDATION_TRIALS = 10
DEMO_FOLDS = 10
DEMO_JOBS = 2
# seed B reduced: Table 4 plays 3 seeds of 1000 cycles per team and opponent (a full run: 20 of 6000), and
# its report and output say that such a Table 4 decides nothing
DEMO_SEED_B: Mapping[str, Any] = {"games": 1, "cycles": 3000, "sizes": (250, 500, 750), "draws": 2,
                                  "test_games": 1, "test_cycles": 1500, "match_games": 3, "match_cycles": 1000}

# config field -> the command-line option that sets it, where the two names differ
_OPTION = {"consistency_candidates": "--candidates", "gzip_logs": "--plain-logs", "search": "--no-search",
           "compare": "--no-compare"}
_THRESHOLD_OPTION = {"reach_radius": "--reach-radius", "straight_tolerance_deg": "--straight-tolerance",
                     "timeout_s": "--timeout"}


def _options(settings: Mapping[str, Any]) -> list[str]:
    """The command-line options that give these config settings (what the demo shows as its command)."""
    out: list[str] = []
    for name, value in settings.items():
        option = _OPTION.get(name, "--" + name.replace("_", "-"))
        if isinstance(value, bool):
            if value is (not option.startswith(("--no-", "--plain-"))):
                out.append(option)
        elif dataclasses.is_dataclass(value):  # the trial thresholds: only what differs from the defaults
            default = type(value)()
            out += [x for f, opt in _THRESHOLD_OPTION.items() if getattr(value, f) != getattr(default, f)
                    for x in (opt, f"{getattr(value, f):g}")]
        elif isinstance(value, tuple):
            out += [option, ",".join("x".join(map(str, v)) if isinstance(v, tuple) else str(v) for v in value)]
        else:
            out += [option, str(value)]
    return out


@dataclasses.dataclass(frozen=True)
class DemoRun:
    """One of the demo's two runs: the command that does the same from the shell, and what it runs."""

    command: tuple[str, ...]  # after `soccerdecide`
    config: Any  # ExperimentConfig | Soccer2dExperimentConfig
    folder: Path
    show_progress: bool


def demo_runs(out: str | Path, *, rows: int = DEMO_ROWS, trials: int = DEMO_TRIALS, folds: int = DEMO_FOLDS,
              jobs: int = DEMO_JOBS, seed_b: Mapping[str, Any] = DEMO_SEED_B,
              validation_trials: int = DEMO_VALIDATION_TRIALS,
              seed_a: Mapping[str, Any] | None = None) -> tuple[DemoRun, DemoRun]:
    """Seed A's and seed B's runs. `seed_a` and `seed_b` are further settings of `ExperimentConfig` /
    `Soccer2dExperimentConfig` (field name -> value)."""
    from soccerdecide.experiments.humanoid_experiment import ExperimentConfig
    from soccerdecide.experiments.soccer2d_experiment import Soccer2dExperimentConfig

    out = Path(out)
    settings_a = {"rows": rows, "alpha": 10, "trials": trials, "validation_trials": validation_trials, "folds": folds,
                  **(seed_a or {}), "seed": 0, "world": "kinematic", "jobs": jobs}
    settings_b = {**seed_b, "seed": 0, "jobs": jobs}
    folder_a, folder_b = out / "experiment", out / "soccer2d"
    return (DemoRun(("humanoid", "experiment", *_options(settings_a), "--out", str(folder_a)),
                    ExperimentConfig(**settings_a), folder_a, True),
            DemoRun(("soccer2d", "experiment", *_options(settings_b), "--no-progress", "--out", str(folder_b)),
                    Soccer2dExperimentConfig(**settings_b), folder_b, False))


def run_demo(out: str | Path, **settings: Any) -> int:
    """Both experiments, reduced, through the experiments' own functions (no command line: the CLI sits on
    top of the experiments, not under them); prints what their commands print. `settings`: as `demo_runs`."""
    from soccerdecide.experiments import (
        humanoid_experiment,
        humanoid_report,
        soccer2d_experiment,
        soccer2d_report,
    )

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    run_a, run_b = demo_runs(out, **settings)
    for run, experiment, report, gap in ((run_a, humanoid_experiment, humanoid_report, ""),
                                         (run_b, soccer2d_experiment, soccer2d_report, "\n")):
        print(f"{gap}$ soccerdecide {' '.join(run.command)}", flush=True)
        res = experiment.run_experiment(run.config, run.folder, show_progress=run.show_progress)
        print("\n".join(report.printed_summary(res.results)))
        print(f"\nreport: {res.report.resolve()} (wall time {res.results['timings_s']['total']:.0f} s)")
    print(f"\ndemo output in {out.resolve()}; the reports are {(run_a.folder / 'report.md').resolve()} "
          f"(seed A) and {(run_b.folder / 'report.md').resolve()} (seed B)")
    return 0
