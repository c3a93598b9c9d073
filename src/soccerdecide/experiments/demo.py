"""The demo behind `make demo`: runs the pipeline as far as it exists and says where the output is.

Today: seed A's own logged rows (Figure 3 of the paper, shipped with the package) go through the
dataset layer: inspect, select critical rows, convert to every format. Later stages (learners,
worlds, trials) join here as they land.
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

from soccerdecide.cli import main as cli


def sample_path() -> Path:
    """Seed A's Figure 3 rows as a CSV with its schema sidecar."""
    return Path(str(files("soccerdecide.data") / "samples" / "seedA_figure3.csv"))


def run_demo(out: str | Path) -> int:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    sample = sample_path()
    steps = [
        ["data", "info", str(sample)],
        ["data", "critical", str(sample), "--alpha", "3", "-o", str(out / "figure3_critical.parquet")],
        ["data", "convert", str(sample), str(out / "figure3.arff")],
        ["data", "convert", str(sample), str(out / "figure3.names")],
    ]
    for argv in steps:
        print(f"\n$ soccerdecide {' '.join(argv)}")
        rc = cli(argv)
        if rc:
            return rc
    print(f"\ndemo output in {out.resolve()}")
    return 0
