"""DAgger (issue 17): `soccerdecide humanoid dagger` for the FRBCS and the C4.5 engine, full size.

Kinematic world, the simulated expert as the teacher, 3 rounds of 20 engine episodes, 100 fixed test
placements; each command's wall time beside the target (under 10 minutes here), the per-round table
of each run, and the plots copied to docs/img/dagger_<learner>.png (docs/dagger.md shows them).

Environment: BENCH_DAGGER_JOBS (default 1), BENCH_DAGGER_OUT (keep the runs; default: a temp folder),
BENCH_DAGGER_LEARNERS (default "frbcs c45").
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

TARGET_S = 600.0
ROOT = Path(__file__).resolve().parents[1]


def _command(learner: str, out: Path, jobs: int) -> list[str]:
    return ["soccerdecide", "humanoid", "dagger", "--learner", learner, "--rounds", "3", "--episodes", "20",
            "--seed", "0", "--jobs", str(jobs), "--out", str(out)]


def main() -> str:
    import json

    from soccerdecide.experiments.dagger_report import describe, markdown_table

    jobs = int(os.environ.get("BENCH_DAGGER_JOBS", "1"))
    learners = os.environ.get("BENCH_DAGGER_LEARNERS", "frbcs c45").split()
    root = Path(os.environ.get("BENCH_DAGGER_OUT") or tempfile.mkdtemp(prefix="bench_dagger_"))
    exe = str(Path(sys.executable).with_name("soccerdecide"))
    lines = ["## DAgger (teach by correcting)", ""]
    rows, tables = [], []
    for learner in learners:
        out = root / learner
        if out.exists():
            shutil.rmtree(out)
        cmd = _command(learner, out, jobs)
        load_before = os.getloadavg()[0]
        t0 = time.perf_counter()
        subprocess.run([exe, *cmd[1:]], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        wall = time.perf_counter() - t0
        load_after = os.getloadavg()[0]
        res = json.loads((out / "results.json").read_text())
        r0, rl = res["rounds"][0], res["rounds"][-1]
        met = "met" if wall <= TARGET_S else "NOT met"
        rows.append(f"| `{' '.join(cmd)}` | {wall:.0f} | {met} | {load_before:.1f} / {load_after:.1f} | "
                    f"{r0['successes']}/{r0['trials']} -> {rl['successes']}/{rl['trials']} |")
        tables += [f"**{res['learner_title']}.** {describe(res)}", "", markdown_table(res), ""]
        img = ROOT / "docs" / "img" / f"dagger_{learner}.png"
        shutil.copyfile(out / "dagger.png", img)
    lines += ["| Command | Wall time (s) | Target <= 600 s | Load average before / after | Successes, round 0 -> "
              "last round |", "|---|---:|---|---|---|", *rows, "",
              "Measured on the shared 2-core machine (load averages above: other engineers' jobs run beside it); "
              "the wall time includes the operator's 100 trials, every round's episodes, fits and 100 trials.", "",
              *tables]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":  # pragma: no cover
    print(main())
