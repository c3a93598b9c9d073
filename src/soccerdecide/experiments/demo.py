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
The demo prints the tables and where the reports are.
"""

from __future__ import annotations

from pathlib import Path

from soccerdecide.cli import main as cli

DEMO_ROWS = 20_000
DEMO_TRIALS = 12
DEMO_VALIDATION_TRIALS = 10
DEMO_FOLDS = 10
DEMO_JOBS = 2
# seed B reduced: Table 4 plays 3 seeds of 1000 cycles per team and opponent (a full run: 20 of 6000), and
# its report and output say that such a Table 4 decides nothing
DEMO_SEED_B: tuple[str, ...] = ("--games", "1", "--cycles", "3000", "--sizes", "250,500,750", "--draws", "2",
                                "--test-games", "1", "--test-cycles", "1500", "--match-games", "3",
                                "--match-cycles", "1000")


def run_demo(out: str | Path, *, rows: int = DEMO_ROWS, trials: int = DEMO_TRIALS, folds: int = DEMO_FOLDS,
             jobs: int = DEMO_JOBS, seed_b: tuple[str, ...] = DEMO_SEED_B,
             validation_trials: int = DEMO_VALIDATION_TRIALS, seed_a: tuple[str, ...] = ()) -> int:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    argv = ["humanoid", "experiment", "--rows", str(rows), "--alpha", "10", "--trials", str(trials),
            "--validation-trials", str(validation_trials), "--folds", str(folds), *seed_a, "--seed", "0",
            "--world", "kinematic", "--jobs", str(jobs), "--out", str(out / "experiment")]
    print(f"$ soccerdecide {' '.join(argv)}", flush=True)
    rc = cli(argv)
    if rc:
        return rc
    argv_b = ["soccer2d", "experiment", *seed_b, "--seed", "0", "--jobs", str(jobs), "--no-progress",
              "--out", str(out / "soccer2d")]
    print(f"\n$ soccerdecide {' '.join(argv_b)}", flush=True)
    rc = cli(argv_b)
    if rc:
        return rc
    print(f"\ndemo output in {out.resolve()}; the reports are {(out / 'experiment' / 'report.md').resolve()} "
          f"(seed A) and {(out / 'soccer2d' / 'report.md').resolve()} (seed B)")
    return 0
