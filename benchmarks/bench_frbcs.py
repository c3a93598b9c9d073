"""FRBCS benchmark: fit time per step and peak memory, batch predict rate, single-row latency.

Data: make_classification(n_samples=256000, n_features=8, n_informative=6, n_redundant=1,
n_classes=6, n_clusters_per_class=2, random_state=1), the size of seed A's data set.
Fit: L=2, Q=100 per class, e(R), CF_II, single winner, 3 weight-learning passes.
Each fit runs in a fresh child process (peak RSS read from the child's own getrusage). The first
child may compile the numba kernels (cached on disk afterwards); it is reported apart.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

PARAMS = dict(max_length=2, rules_per_class=100, criterion="e", rule_weight="CF_II",
              reasoning="single_winner", weight_passes=3)
TARGETS = {"fit_s": 10.0, "peak_gib": 2.0, "rows_per_s": 1e6, "single_us": 20.0}
#: Issue 22: the same fit in <= 3 s, with the same rules as before its faster weight-learning kernels:
#: SHA-256 of the model payload (json, sorted keys) that the kernels of commit 1821fcc wrote.
FIT_TARGET_22 = 3.0
RULES_SHA_BEFORE_22 = "972cf2558f47918ad4083b43165360037b12f207aa73292d29304130a1897f6b"


def data():
    from sklearn.datasets import make_classification

    return make_classification(n_samples=256000, n_features=8, n_informative=6, n_redundant=1, n_classes=6,
                               n_clusters_per_class=2, random_state=1)


def child(model_path: str) -> None:
    """Fit once and print a JSON line with wall/CPU seconds, steps, peak RSS and model size."""
    import resource

    from soccerdecide.learn.fuzzy import FuzzyRuleClassifier
    from soccerdecide.learn.fuzzy.export import save_model

    X, y = data()
    t, c = time.perf_counter(), time.process_time()
    clf = FuzzyRuleClassifier(**PARAMS).fit(X, y)
    wall, cpu = time.perf_counter() - t, time.process_time() - c
    save_model(clf, model_path)
    print(json.dumps({
        "wall": wall, "cpu": cpu, "steps_wall": clf.fit_times_, "steps_cpu": clf.fit_cpu_times_,
        "peak_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
        "n_candidates": clf.n_candidates_, "n_selected": clf.n_selected_, "n_rules": clf.n_rules_,
        "passes": [[h.changed, h.removed, h.train_correct] for h in clf.weight_history_],
        "train_acc_strict": clf.score_strict(X, y),
    }))


#: Side by side (issue 22): `FRBCS_BASELINE=/path/to/other/checkout/src make bench ONLY=frbcs` also fits
#: with that tree's package (e.g. main's), alternating with this one's, and reports the ratios.
BASELINE_ENV = "FRBCS_BASELINE"


def run_child(model_path: str, src: str | None = None) -> dict:
    env = dict(os.environ, PYTHONHASHSEED="0")
    if src:
        env["PYTHONPATH"] = src
    out = subprocess.run([sys.executable, __file__, "--child", model_path], capture_output=True, text=True,
                         env=env, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> str:
    from soccerdecide.learn.fuzzy.export import load_model

    load = os.getloadavg()[0]
    tmp = Path(tempfile.mkdtemp(prefix="bench_frbcs_"))
    model = str(tmp / "model.json")
    baseline = os.environ.get(BASELINE_ENV, "").strip() or None
    base_model = str(tmp / "baseline.json")
    first = run_child(model)
    base_runs: list[dict] = []
    if baseline:
        run_child(base_model, baseline)  # its first fit (compilation) is not counted either
    runs = []
    for _ in range(3 if baseline else 2):
        runs.append(run_child(model))
        if baseline:
            base_runs.append(run_child(base_model, baseline))
    med = lambda key: float(np.median([r[key] for r in runs]))  # noqa: E731
    steps = list(runs[0]["steps_wall"])
    step_rows = [(s, float(np.median([r["steps_wall"][s] for r in runs])),
                  float(np.median([r["steps_cpu"][s] for r in runs]))) for s in steps]
    peak = max(r["peak_mib"] for r in runs + [first])

    import hashlib

    payload = json.loads(Path(model).read_text())["model"]
    same_rules = hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest() == RULES_SHA_BEFORE_22
    X, y = data()
    clf = load_model(model)
    comp = clf.compiled_
    reps = 5

    def rate(f) -> tuple[float, float]:
        walls, cpus = [], []
        for _ in range(reps):
            t, c = time.perf_counter(), time.process_time()
            f()
            walls.append(time.perf_counter() - t)
            cpus.append(time.process_time() - c)
        return len(X) / float(np.median(walls)), len(X) / float(np.median(cpus))

    pred_rate = rate(lambda: clf.predict(X))
    kernel_rate = rate(lambda: comp.decide(X))
    comp.use_numba = False
    numpy_rate = rate(lambda: comp.decide_values(X, want_values=False))

    def latency(f, rows) -> tuple[float, float]:
        ts = np.empty(len(rows))
        for k, x in enumerate(rows):
            t = time.perf_counter_ns()
            f(x)
            ts[k] = time.perf_counter_ns() - t
        return float(np.median(ts)) / 1000, float(np.percentile(ts, 99)) / 1000

    rows = [np.ascontiguousarray(x) for x in X[:20000]]
    numpy_lat = latency(clf.decide_one, rows)
    comp.use_numba = True
    fast_lat = latency(clf.decide_one, rows)
    agree = bool((clf.predict(X[:20000]) == np.array([clf.decide_one(x) for x in rows])).all())
    side = side_by_side(runs, base_runs, baseline, model, base_model) if baseline else []

    ok = lambda b: "met" if b else "NOT met"  # noqa: E731
    fit_wall, fit_cpu = med("wall"), med("cpu")
    lines = [
        "## FRBCS (`FuzzyRuleClassifier`, seed A)",
        "",
        "Data: `make_classification(n_samples=256000, n_features=8, n_informative=6, n_redundant=1, "
        "n_classes=6, n_clusters_per_class=2, random_state=1)`. Fit: L=2, Q=100 per class, e(R), CF_II, "
        "single winner, 3 weight-learning passes; each fit in a fresh child process.",
        (f"Measured under load: 1-minute load average {load:.1f} on 2 cores at the start (other engineers' "
         "jobs), so wall times are inflated; CPU seconds (process time) are given next to them."
         if load >= 1.5 else
         f"Measured on the idle machine (1-minute load average {load:.1f} on 2 cores at the start); CPU "
         "seconds (process time) are given next to the wall times."),
        "",
        "| target | measured (median) | target | |",
        "|---|---|---|---|",
        f"| fit, wall | {fit_wall:.2f} s (CPU {fit_cpu:.2f} s) | <= {TARGETS['fit_s']:.0f} s | "
        f"{ok(fit_wall <= TARGETS['fit_s'])} (CPU: {ok(fit_cpu <= TARGETS['fit_s'])}) |",
        f"| fit, wall (issue 22) | {fit_wall:.2f} s (CPU {fit_cpu:.2f} s) | <= {FIT_TARGET_22:.0f} s | "
        f"{ok(fit_wall <= FIT_TARGET_22)} (CPU: {ok(fit_cpu <= FIT_TARGET_22)}) |",
        f"| same rules as before issue 22's kernels (model payload SHA-256) | "
        f"{'yes' if same_rules else 'NO'} | identical | {ok(same_rules)} |",
        f"| fit, peak RSS | {peak / 1024:.2f} GiB | <= {TARGETS['peak_gib']:.0f} GiB | "
        f"{ok(peak / 1024 <= TARGETS['peak_gib'])} |",
        f"| batch predict (`predict`, with validation) | {pred_rate[0] / 1e6:.2f} M rows/s | >= 1 M rows/s | "
        f"{ok(pred_rate[0] >= TARGETS['rows_per_s'])} |",
        f"| single-row decision (`decide_one`), median / p99 | {fast_lat[0]:.1f} / {fast_lat[1]:.1f} us | "
        f"<= 20 us | {ok(fast_lat[0] <= TARGETS['single_us'])} (p99 {ok(fast_lat[1] <= TARGETS['single_us'])}) |",
        "",
        f"First fit in a fresh process (may include numba compilation): {first['wall']:.2f} s wall, "
        f"{first['cpu']:.2f} s CPU.",
        f"Rules: {runs[0]['n_candidates']} candidates -> {runs[0]['n_selected']} selected -> "
        f"{runs[0]['n_rules']} after weight learning; passes (changed, weight 0, training patterns right): "
        f"{runs[0]['passes']}; training accuracy (rejects as errors) {runs[0]['train_acc_strict']:.4f}.",
        "",
        "| fit step | wall s (median) | CPU s (median) |",
        "|---|---|---|",
        *[f"| {s} | {w:.3f} | {c:.3f} |" for s, w, c in step_rows],
        "",
        "| decision path (same model, same rows) | rows/s wall | rows/s per CPU second |",
        "|---|---|---|",
        f"| `predict` (validation + compiled kernel, 2 threads) | {pred_rate[0]:,.0f} | {pred_rate[1]:,.0f} |",
        f"| compiled kernel only (`compiled_.decide`) | {kernel_rate[0]:,.0f} | {kernel_rate[1]:,.0f} |",
        f"| numpy reference (`compiled_.decide_values`) | {numpy_rate[0]:,.0f} | {numpy_rate[1]:,.0f} |",
        f"| ratio kernel / numpy | {kernel_rate[0] / numpy_rate[0]:.2f} | |",
        "",
        "| single row, 20,000 calls | median us | p99 us |",
        "|---|---|---|",
        f"| `decide_one` (compiled) | {fast_lat[0]:.2f} | {fast_lat[1]:.2f} |",
        f"| `decide_one` (numpy path) | {numpy_lat[0]:.2f} | {numpy_lat[1]:.2f} |",
        "",
        f"`decide_one` agrees with `predict` on all 20,000 rows: {agree}.",
        *side,
    ]
    return "\n".join(lines)


def side_by_side(runs: list[dict], base_runs: list[dict], baseline: str, model: str, base_model: str) -> list[str]:
    """Medians of this tree's fits and the baseline tree's, alternated in one run, and their ratios."""
    med = lambda rs, key: float(np.median([r[key] for r in rs]))  # noqa: E731
    step = lambda rs, kind, s: float(np.median([r[kind].get(s, 0.0) for r in rs]))  # noqa: E731
    same = json.loads(Path(model).read_text())["model"] == json.loads(Path(base_model).read_text())["model"]
    rows = [("fit", med(runs, "wall"), med(base_runs, "wall"), med(runs, "cpu"), med(base_runs, "cpu"))]
    rows += [(s, step(runs, "steps_wall", s), step(base_runs, "steps_wall", s), step(runs, "steps_cpu", s),
              step(base_runs, "steps_cpu", s)) for s in runs[0]["steps_wall"]]
    ratio = lambda a, b: f"{b / a:.2f}" if a > 0 else "-"  # noqa: E731
    return [
        "",
        f"Side by side in this run ({len(runs)} fits each, alternating, each in a fresh process): this tree "
        f"against `{BASELINE_ENV}={baseline}`; same model payload: {same}.",
        "",
        "| fit step | this tree wall s | baseline wall s | speed-up (wall) | this tree CPU s | baseline CPU s | "
        "speed-up (CPU) |",
        "|---|---|---|---|---|---|---|",
        *[f"| {s} | {w:.3f} | {bw:.3f} | {ratio(w, bw)} | {c:.3f} | {bc:.3f} | {ratio(c, bc)} |"
          for s, w, bw, c, bc in rows],
    ]


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--child":
        child(sys.argv[2])
    else:
        print(main())
