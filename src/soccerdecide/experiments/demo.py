"""The demo behind `make demo`: a reduced but complete run of seed A's evaluation.

A simulated expert drives the robot for `rows` rows; the critical rows go through 10-fold CV of
FRBCS, MLP and C4.5 (Table 2); the final models become decision engines and run, with the simulated
operators and the naive controller, on the same `trials` placements (Tables 4 and 5). The full-size
run is `soccerdecide humanoid experiment` (256,000 rows, 100 trials). The demo prints the tables and
where the report is.
"""

from __future__ import annotations

from pathlib import Path

from soccerdecide.cli import main as cli

DEMO_ROWS = 20_000
DEMO_TRIALS = 12
DEMO_FOLDS = 10
DEMO_JOBS = 2


def run_demo(out: str | Path, *, rows: int = DEMO_ROWS, trials: int = DEMO_TRIALS, folds: int = DEMO_FOLDS,
             jobs: int = DEMO_JOBS) -> int:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    argv = ["humanoid", "experiment", "--rows", str(rows), "--alpha", "10", "--trials", str(trials),
            "--folds", str(folds), "--seed", "0", "--world", "kinematic", "--jobs", str(jobs),
            "--out", str(out / "experiment")]
    print(f"$ soccerdecide {' '.join(argv)}", flush=True)
    rc = cli(argv)
    if rc:
        return rc
    print(f"\ndemo output in {out.resolve()}; the report is {(out / 'experiment' / 'report.md').resolve()}")
    return 0
