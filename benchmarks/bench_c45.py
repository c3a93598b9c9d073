"""C4.5 Release 8: the `soccerdecide c45` process against the C program, start-up, fit time, prediction latency.

Issue 22 targets: the whole `soccerdecide c45 -f STEM` process >= 10x faster than the whole `c4.5 -f
STEM` process on the 256,000-row set with the identical printed output, never slower on 20,000 rows;
`soccerdecide --help` <= 0.3 s and `soccerdecide c45 -f iris` <= 0.5 s wall (idle machine). Every
process is timed from outside (wall, and its CPU from the children's rusage), ours and the C
program's alternately, in one run.

Targets (issue 4): fit <= 20 s on make_classification(n_samples=256000, n_features=8, n_informative=6,
n_redundant=1, n_classes=6, n_clusters_per_class=2, random_state=1) (the original C program takes about
60 s there); report the 20,000-row set (random_state=0; C about 0.7 s); single-row prediction
<= 10 microseconds through the decision-engine fast path (`decide_one`).

The original C4.5 binary (env C45_BINARY, /tmp/c45r8/c4.5, or shared/c45/c4.5 beside the repository) is
timed on the same files side by side and its printed output is compared with ours.
"""

from __future__ import annotations

import os
import resource
import shutil
import statistics
import subprocess
import sys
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


def c_binary_or_shared() -> Path | None:
    found = c_binary()
    if found is not None:
        return found
    shared = Path(__file__).resolve().parents[2] / "shared" / "c45" / "c4.5"
    return shared if shared.is_file() and os.access(shared, os.X_OK) else None


def ours_command() -> list[str]:
    exe = Path(sys.executable).with_name("soccerdecide")
    return [str(exe)] if exe.is_file() else [sys.executable, "-m", "soccerdecide"]


def timed(cmd: list[str], cwd: Path) -> tuple[float, float, str]:
    """(wall s, CPU s of the process and its children, stdout) of one run."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    out = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, check=True).stdout
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, out


def after_header(text: str) -> str:
    """The report without its first lines (title with the date): what must equal the C program's."""
    return text.split("\n", 3)[3]


def whole_process(binary: Path | None, folder: Path) -> list[str]:
    """`soccerdecide c45 -f STEM` against `c4.5 -f STEM`, alternately, on the benchmark sets and iris."""
    import compileall

    import soccerdecide

    # a user's second run: bytecode written (this environment may set PYTHONDONTWRITEBYTECODE) and
    # numba's kernel cache filled by one run on a big set
    compileall.compile_dir(str(Path(soccerdecide.__file__).parent), quiet=1)
    ours = ours_command()
    sets = []
    for n, seed, repeats in ((256_000, 1, 3), (20_000, 0, 5)):
        sub = folder / f"n{n}"
        sub.mkdir()
        write_c45_files(sub, *dataset(n, seed))
        sets.append((f"{n:,} x 8", sub, repeats))
    iris = folder / "iris"
    iris.mkdir()
    for ext in ("names", "data"):
        shutil.copy(Path(__file__).resolve().parents[1] / "tests" / "learn" / "c45" / "data" / f"iris.{ext}",
                    iris / f"iris.{ext}")
    sets.append(("iris (150 x 4)", iris, 7))
    timed([*ours, "c45", "-f", "bench"], sets[1][1])  # warm-up: numba's cache, the OS file cache
    help_runs = [timed([*ours, "--help"], folder)[:2] for _ in range(7)]
    rows = []
    for label, sub, repeats in sets:
        stem = "iris" if sub == iris else "bench"
        our_runs, c_runs, same = [], [], "n/a (no C binary)"
        for r in range(repeats):
            wall, cpu, out = timed([*ours, "c45", "-f", stem], sub)
            our_runs.append((wall, cpu))
            if binary is not None and (r < 2 or sub != sets[0][1]):  # the C program: 2 runs of ~40 s on 256,000
                c_wall, c_cpu, c_out = timed([str(binary), "-f", stem], sub)
                c_runs.append((c_wall, c_cpu))
                same = "yes" if after_header(out) == after_header(c_out) else "NO"
        rows.append((label, our_runs, c_runs, same))
    med = statistics.median
    lines = ["### Whole process against the C program (issue 22)", "",
             "`soccerdecide c45 -f STEM` and the original `c4.5 -f STEM` (Release 8, built with gcc -O2), run "
             "alternately in one run, each a fresh process timed from outside: wall, and CPU (user + system) "
             "from the child's rusage. \"Same output\": everything after the title line (the date) is "
             "character for character the C program's: options, both trees, evaluation table.", "",
             "| data | runs (ours / C) | ours, median wall | ours, median CPU | C, median wall | C, median CPU | "
             "C / ours (wall) | C / ours (CPU) | same output |",
             "|---|---|---:|---:|---:|---:|---:|---:|---|"]
    for label, our_runs, c_runs, same in rows:
        ow, oc = med([r[0] for r in our_runs]), med([r[1] for r in our_runs])
        if c_runs:
            cw, cc = med([r[0] for r in c_runs]), med([r[1] for r in c_runs])
            lines.append(f"| {label} | {len(our_runs)} / {len(c_runs)} | {ow:.2f} s | {oc:.2f} s | {cw:.2f} s | "
                         f"{cc:.2f} s | {cw / ow:.1f}x | {cc / max(oc, 1e-9):.1f}x | {same} |")
        else:
            lines.append(f"| {label} | {len(our_runs)} / 0 | {ow:.2f} s | {oc:.2f} s | | | | | {same} |")
    hw, hc = med([r[0] for r in help_runs]), med([r[1] for r in help_runs])
    lines += ["", f"`soccerdecide --help`: {hw:.2f} s wall, {hc:.2f} s CPU (median of {len(help_runs)}; "
              "target <= 0.3 s wall)."]
    iris_row = rows[-1]
    iw = med([r[0] for r in iris_row[1]])
    lines.append(f"`soccerdecide c45 -f iris`: {iw:.2f} s wall, {med([r[1] for r in iris_row[1]]):.2f} s CPU "
                 "(target <= 0.5 s wall).")
    big = rows[0]
    if big[2]:
        ratio = med([r[0] for r in big[2]]) / med([r[0] for r in big[1]])
        small = rows[1]
        small_ratio = med([r[0] for r in small[2]]) / med([r[0] for r in small[1]]) if small[2] else float("nan")
        lines.append(f"Targets: >= 10x the C program on 256,000 rows: **{'met' if ratio >= 10 else 'NOT met'}** "
                     f"({ratio:.1f}x wall); never slower on 20,000 rows: "
                     f"**{'met' if small_ratio >= 1 else 'NOT met'}** ({small_ratio:.1f}x).")
    return lines + [""] + phases(sets[0][1] / "bench")


def phases(stem: Path) -> list[str]:
    """Where the 256,000-row run spends its CPU: `run_report`'s steps, timed one by one in this process
    (as `run_report` runs them: the garbage collector paused, the same readers and writers)."""
    import gc

    from soccerdecide.data.c45names import read_names
    from soccerdecide.learn.c45 import kernels
    from soccerdecide.learn.c45.export import payload_head, print_tree, write_tree_model_nodes
    from soccerdecide.learn.c45.fastread import read_cases
    from soccerdecide.learn.c45.prune import prune_tree
    from soccerdecide.learn.c45.report import evaluation_table, internal_matrix, tree_attributes
    from soccerdecide.learn.c45.tree import GrowOptions, grow_tree
    from soccerdecide.learn.c45.treefile import save_trees

    laps: list[tuple[str, float]] = []
    clock = [time.process_time()]

    def lap(name: str) -> None:
        now = time.process_time()
        laps.append((name, now - clock[0]))
        clock[0] = now

    gc.disable()
    try:
        names = read_names(f"{stem}.names")
        cases = read_cases(f"{stem}.data", names)
        lap("read STEM.names, STEM.data (40 MB; pyarrow's CSV reader, its import included)")
        attrs, classes, Z = tree_attributes(names), list(names.class_names), internal_matrix(names, cases)
        kernels.use_compiled(float("inf"))
        lap("load the compiled kernels (ahead-of-time module, else numba)")
        unpruned = grow_tree(Z, cases.y, attrs, classes, GrowOptions())
        lap("grow (FormTree)")
        pruned, changed = prune_tree(unpruned, Z, cases.y, 0.25)
        lap("prune (EstimateErrors)")
        print_tree(unpruned), print_tree(pruned)
        lap("print both trees")
        save_trees(f"{stem}.unpruned", [unpruned.root], attrs, classes)
        head = payload_head(attrs, [None] * len(attrs), classes, "dataframe",
                            {"min_objs": 2, "cf": 0.25, "subset": False, "gain_ratio": True, "prune": True}, changed)
        write_tree_model_nodes(f"{stem}.tree", head, pruned.root, unpruned.root, attrs, classes)
        lap("write STEM.unpruned and STEM.tree (JSON)")
        evaluation_table([(unpruned.root, pruned.root)], Z, cases.y, 0, False, classes, 0)
        lap("evaluate both trees on the training cases")
    finally:
        gc.enable()
    total = sum(t for _, t in laps)
    out = ["Where our 256,000-row process spends its CPU (the steps of `run_report`, timed one by one in "
           "the benchmark's process; Python start-up and imports come on top):", "",
           "| step | CPU s | share |", "|---|---:|---:|"]
    out += [f"| {name} | {t:.2f} | {100 * t / total:.0f} % |" for name, t in laps]
    out.append(f"| total | {total:.2f} | |")
    return out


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
    lines = ["## C4.5 Release 8 (`soccerdecide c45`, `C45Classifier`)", ""]
    binary = c_binary_or_shared()
    tmp = Path(tempfile.mkdtemp(prefix="c45whole"))
    try:
        lines += whole_process(binary, tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    lines += ["", "### In-process fit (`C45Classifier.fit`) and prediction", ""]
    rows = []
    results = {}
    for n, seed, repeats in ((256_000, 1, 3), (20_000, 0, 5)):
        X, y = dataset(n, seed)
        walls, cpus, model = fit_times(X, y, repeats)
        results[n] = (X, y, model)
        rows.append((n, statistics.median(walls), statistics.median(cpus), model.tree_unpruned_.size(),
                     model.tree_pruned_.size()))
    lines += ["| rows | fit, median wall | fit, median CPU | unpruned size | pruned size |",
              "|---:|---:|---:|---:|---:|"]
    for n, wall, cpu, us, ps in rows:
        lines.append(f"| {n:,} | {wall:.2f} s | {cpu:.2f} s | {us} | {ps} |")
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
              f"Measured under load: 2 cores shared with other engineers' jobs (1-minute load average "
              f"{os.getloadavg()[0]:.1f} at the end), so wall times are noisy; CPU time is the steadier figure. "
              "FormTree, EstimateErrors and Classify run compiled for big jobs (`learn/c45/kernels.py`: built "
              "ahead of time by numba.pycc, see `learn/_aot.py`, else numba-compiled; plain Python for small "
              "files, `learn/_jit.py`)."]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    print(main())
