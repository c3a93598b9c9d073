"""C4.5 Release 8 (`C45Classifier`): fit time on the 256,000 x 8 and 20,000 x 8 sets, prediction latency.

Targets (issue 4): fit <= 20 s on make_classification(n_samples=256000, n_features=8, n_informative=6,
n_redundant=1, n_classes=6, n_clusters_per_class=2, random_state=1) (the original C program takes about
60 s there); report the 20,000-row set (random_state=0; C about 0.7 s); single-row prediction
<= 10 microseconds through the decision-engine fast path (`decide_one`).

If a compiled original C4.5 binary is found (env C45_BINARY, or /tmp/c45r8/c4.5) it is timed on the same
data side by side and its printed tree is compared with ours.
"""

from __future__ import annotations

import os
import shutil
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np
from sklearn.datasets import make_classification

from soccerdecide.learn.c45 import C45Classifier


def dataset(n: int, seed: int):
    return make_classification(n_samples=n, n_features=8, n_informative=6, n_redundant=1, n_classes=6,
                               n_clusters_per_class=2, random_state=seed)


def c_binary() -> Path | None:
    cand = os.environ.get("C45_BINARY") or "/tmp/c45r8/c4.5"
    p = Path(cand)
    return p if p.is_file() and os.access(p, os.X_OK) else None


def write_c45_files(folder: Path, X: np.ndarray, y: np.ndarray) -> Path:
    stem = folder / "bench"
    names = ", ".join(str(c) for c in range(6)) + ".\n\n" + "".join(f"x{j}: continuous.\n" for j in range(8))
    (folder / "bench.names").write_text(names)
    X32 = X.astype(np.float32)
    with open(folder / "bench.data", "w") as fh:
        for row, label in zip(X32, y, strict=True):
            fh.write(",".join(repr(float(v)) for v in row) + f",{label}\n")
    return stem


def time_c(binary: Path, stem: Path) -> tuple[float, str]:
    t0 = time.perf_counter()
    out = subprocess.run([str(binary), "-f", str(stem)], capture_output=True, text=True, check=True).stdout
    return time.perf_counter() - t0, out


def fit_times(X, y, repeats: int) -> tuple[list[float], list[float], C45Classifier]:
    walls, cpus = [], []
    model = None
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        model = C45Classifier().fit(X, y)
        walls.append(time.perf_counter() - t0)
        cpus.append(time.process_time() - c0)
    assert model is not None
    return walls, cpus, model


def main() -> str:
    C45Classifier().fit(*dataset(2000, 0))  # compile the numba kernels (cached afterwards)
    lines = ["## C4.5 Release 8 (`C45Classifier`)", ""]
    binary = c_binary()
    rows = []
    results = {}
    for n, seed, repeats, c_ref in ((256_000, 1, 3, "about 60 s"), (20_000, 0, 5, "about 0.7 s")):
        X, y = dataset(n, seed)
        walls, cpus, model = fit_times(X, y, repeats)
        results[n] = (X, y, model)
        c_time, same = c_ref + " (issue figure, not measured here)", ""
        if binary is not None:
            tmp = Path(tempfile.mkdtemp(prefix="c45bench"))
            try:
                stem = write_c45_files(tmp, X, y)
                secs, out = time_c(binary, stem)
                c_time = f"{secs:.2f} s (measured, same run)"
                from soccerdecide.learn.c45.report import Option, run_report

                ours = run_report(str(stem), [Option("f", str(stem))], date="D").text
                same = "yes" if out.split("Decision Tree:")[1:] == ours.split("Decision Tree:")[1:] else "NO"
            finally:
                shutil.rmtree(tmp, ignore_errors=True)
        rows.append((n, statistics.median(walls), statistics.median(cpus), model.tree_unpruned_.size(),
                     model.tree_pruned_.size(), c_time, same))
    lines += ["| rows | fit, median wall | fit, median CPU | unpruned size | pruned size | original C program | same printed trees |",
              "|---:|---:|---:|---:|---:|---|---|"]
    for n, wall, cpu, us, ps, c_time, same in rows:
        lines.append(f"| {n:,} | {wall:.2f} s | {cpu:.2f} s | {us} | {ps} | {c_time} | {same or 'n/a (no binary)'} |")
    X, y, model = results[256_000]
    Xq = X[:20000]
    t0 = time.perf_counter()
    batch = model.predict(Xq)
    batch_us = (time.perf_counter() - t0) / len(Xq) * 1e6
    rows_list = [r for r in Xq[:5000]]
    per_row = []
    for _ in range(5):
        t0 = time.perf_counter()
        for r in rows_list:
            model.decide_one(r)
        per_row.append((time.perf_counter() - t0) / len(rows_list) * 1e6)
    fast = statistics.median(per_row)
    assert [model.decide_one(r) for r in rows_list[:500]] == batch[:500].tolist()
    t0 = time.perf_counter()
    for r in rows_list[:300]:
        model.predict(r[None, :])
    single_predict = (time.perf_counter() - t0) / 300 * 1e6
    fit_wall = rows[0][1]
    lines += ["", "| prediction (256,000-row model, depth %d) | per row |" % model.tree_.root.depth(),  # noqa: UP031
              "|---|---:|",
              f"| `decide_one(x)` fast path (numpy row in, median of 5 x 5,000 rows) | {fast:.2f} us |",
              f"| `predict(X)` batch of 20,000 rows | {batch_us:.2f} us |",
              f"| `predict(x[None])` one row with validation | {single_predict:.0f} us |",
              "",
              "Targets: fit on 256,000 rows <= 20 s: **%s** (%.1f s median wall); single-row prediction "  # noqa: UP031
              "<= 10 us: **%s** (%.2f us)." % ("met" if fit_wall <= 20 else "NOT met", fit_wall,
                                                "met" if fast <= 10 else "NOT met", fast),
              "",
              "Measured under load: 2 cores shared with other engineers' jobs, so wall times are noisy; "
              "CPU time (process time) is the steadier figure. Inner loops are numba-compiled "
              "(`learn/c45/kernels.py`); numba's compile cache is warmed before timing."]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    print(main())
