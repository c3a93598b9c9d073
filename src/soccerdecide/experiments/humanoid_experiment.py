"""Seed A's evaluation end to end: dataset -> critical rows -> Table 2 (10-fold CV) -> final models ->
Tables 4 and 5 (the same placements for every controller) -> report.md, CSVs and PNGs.

Steps (`run_experiment`):
1. collect `rows` rows with a simulated operator (`humanoid.collect`, identical for any --jobs) or
   read a dataset file (`data`);
2. keep the critical rows (alpha before and after each skill change, within an episode);
3. stratified k-fold CV (one seed, the same folds) for FRBCS, MLP and C4.5, and a learning curve
   (accuracy vs rows collected, fold 0 as the fixed test set);
4. final models trained on all critical rows, saved as JSON model files (models/<kind>.json);
5. trials: the three engines (each a `DecisionEngine` consulted every cycle), the simulated operators
   (expert, footballer, regular person) and the naive controller on the same `trials` placements;
6. report.md (tables, seed A's numbers beside ours for reference, thresholds under each table, the
   verdict on seed A's claim as measured), cv.csv, learning_curve.csv, trials.csv, results.json, PNGs.

Everything random is seeded from `seed`; learners, folds and trials are pure functions of their
inputs, so the same configuration gives the same numbers for any `jobs` (only wall-clock times vary;
they are the only values written with a unit "s" or "us" in the tables).
"""

from __future__ import annotations

import csv
import json
import time
from dataclasses import asdict, dataclass
from dataclasses import field as dc_field
from pathlib import Path
from typing import Any

import numpy as np

from soccerdecide.atomicio import atomic_write
from soccerdecide.errors import DataError, SoccerdecideError
from soccerdecide.experiments.crossval import (
    FitScore,
    confusion,
    cross_validate,
    learning_curve,
    out_of_fold_predictions,
)
from soccerdecide.experiments.learners import KINDS, model_size, save_model
from soccerdecide.experiments.results_json import jsonable
from soccerdecide.humanoid.trials import OperatorSpec, TrialResult, TrialThresholds, WorldSpec, run_trials

OPERATORS: tuple[str, ...] = ("expert", "footballer", "regular", "naive")
CONTROLLER_ORDER: tuple[str, ...] = ("frbcs_engine", "c45_engine", "mlp_engine", *OPERATORS)
METRICS: tuple[str, ...] = ("time_total", "angle", "time_dis", "action_changes", "falls")


@dataclass(frozen=True)
class ExperimentConfig:
    """What to run. Defaults are seed A's sizes (256,000 rows, 10 folds, 100 trials)."""

    rows: int = 256_000
    alpha: int = 10
    trials: int = 100
    seed: int = 0
    world: str = "kinematic"
    profile: str = "t1"
    field: str = "simspark"
    operator: str = "expert"
    folds: int = 10
    jobs: int = 1
    data: str | None = None
    thresholds: TrialThresholds = dc_field(default_factory=TrialThresholds)
    curve_points: int = 5
    plot_placements: int = 4

    def check(self) -> None:
        if self.data is None and self.rows < 1:
            raise SoccerdecideError(f"--rows must be at least 1 (got {self.rows})")
        if self.alpha < 1:
            raise SoccerdecideError(f"--alpha must be at least 1 (got {self.alpha})")
        if self.trials < 1:
            raise SoccerdecideError(f"--trials must be at least 1 (got {self.trials})")
        if self.folds < 2:
            raise SoccerdecideError(f"--folds must be at least 2 (got {self.folds})")
        if self.jobs < 1:
            raise SoccerdecideError(f"--jobs must be at least 1 (got {self.jobs})")
        if self.operator not in OPERATORS[:3]:
            raise SoccerdecideError(f"--operator must be one of {', '.join(OPERATORS[:3])} (got '{self.operator}')")


@dataclass
class ExperimentResult:
    out: Path
    report: Path
    results: dict[str, Any]
    trials: dict[str, list[TrialResult]]


# ---- statistics ---------------------------------------------------------------------------------------
def mean_std(values: np.ndarray) -> tuple[float, float, int]:
    """Mean, sample standard deviation and count of the finite values (NaN where none)."""
    v = np.asarray(values, dtype=np.float64)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return float("nan"), float("nan"), 0
    return float(v.mean()), float(v.std(ddof=1)) if v.size > 1 else 0.0, int(v.size)


def summarise_trials(results: list[TrialResult]) -> dict[str, Any]:
    rows = [r.metrics for r in results]
    out: dict[str, Any] = {"trials": len(rows), "successes": int(sum(m.success for m in rows))}
    for name in METRICS:
        m, s, n = mean_std(np.array([getattr(x, name) for x in rows], dtype=np.float64))
        out[name] = {"mean": m, "std": s, "n": n}
    return out


def paired_comparison(a: list[TrialResult], b: list[TrialResult], metric: str) -> dict[str, Any]:
    """Engine `a` vs operator `b` on the placements where both have the metric; Wilcoxon signed-rank."""
    from scipy.stats import wilcoxon

    va = np.array([getattr(r.metrics, metric) for r in a], dtype=np.float64)
    vb = np.array([getattr(r.metrics, metric) for r in b], dtype=np.float64)
    ok = np.isfinite(va) & np.isfinite(vb)
    n = int(ok.sum())
    if n == 0:
        return {"n": 0, "a": float("nan"), "b": float("nan"), "p": float("nan")}
    d = va[ok] - vb[ok]
    p = 1.0 if np.all(d == 0) else float(wilcoxon(va[ok], vb[ok]).pvalue)
    return {"n": n, "a": float(va[ok].mean()), "b": float(vb[ok].mean()), "p": p}


# ---- pipeline -----------------------------------------------------------------------------------------
def _progress(console, enabled: bool):
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    return Progress(TextColumn("{task.description:<28}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                    console=console, disable=not enabled, transient=False)


def _load_or_collect(cfg: ExperimentConfig, out: Path, bar) -> tuple[Any, Path, str]:
    from soccerdecide.data.io import read_dataset
    from soccerdecide.humanoid.collect import CollectConfig, collect

    if cfg.data is not None:
        path = Path(cfg.data)
        ds = read_dataset(path)
        operator = str(ds.provenance.extra.get("operator", cfg.operator)) if ds.provenance else cfg.operator
        return ds, path, operator
    path = out / "dataset.parquet"
    ccfg = CollectConfig(rows=cfg.rows, operator=cfg.operator, seed=cfg.seed, world=cfg.world,
                         profile=cfg.profile, field=cfg.field, timeout_s=cfg.thresholds.timeout_s, jobs=cfg.jobs)
    task = bar.add_task(f"collecting ({cfg.operator})", total=cfg.rows)
    summary = collect(ccfg, path, lambda rows, episodes: bar.update(task, completed=rows))
    if summary.interrupted:
        raise KeyboardInterrupt
    return read_dataset(path), path, cfg.operator


def _check_dataset(ds, source: Path) -> None:
    from soccerdecide.humanoid.features import FEATURE_NAMES
    from soccerdecide.humanoid.skills import N_SKILLS

    if list(ds.feature_names) != list(FEATURE_NAMES):
        raise DataError(f"{source}: not a humanoid dataset (features {', '.join(ds.feature_names[:3])}..., "
                        f"expected {', '.join(FEATURE_NAMES[:3])}...)")
    if len(ds.schema.classes) != N_SKILLS:
        raise DataError(f"{source}: label has {len(ds.schema.classes)} classes, expected the {N_SKILLS} skills")


def run_experiment(cfg: ExperimentConfig, out: str | Path, *, console=None, show_progress: bool = True) -> ExperimentResult:
    """Run the whole evaluation into folder `out` (see the module docstring)."""
    from rich.console import Console

    from soccerdecide.data.critical import critical_mask, select_critical
    from soccerdecide.data.folds import fold_ids
    from soccerdecide.engine.humanoid import DOMAIN, EngineSpec
    from soccerdecide.humanoid.features import FEATURE_NAMES
    from soccerdecide.humanoid.skills import N_SKILLS, SKILL_NAMES

    cfg.check()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "models").mkdir(exist_ok=True)
    console = console or Console(stderr=True, highlight=False)
    timings: dict[str, float] = {}
    t_start = time.perf_counter()
    with _progress(console, show_progress) as bar:
        t = time.perf_counter()
        ds, data_path, operator = _load_or_collect(cfg, out, bar)
        _check_dataset(ds, data_path)
        timings["data"] = time.perf_counter() - t

        episodes = ds.meta["episode"] if "episode" in ds.meta else np.zeros(ds.n_rows, dtype=np.int64)
        mask = critical_mask(ds.y, episodes, cfg.alpha)
        crit, crit_report = select_critical(ds, cfg.alpha)
        source_row = np.flatnonzero(mask)
        X, y = crit.X, crit.y
        present = np.unique(y)
        if present.size < 2:
            raise SoccerdecideError(f"the critical rows ({crit.n_rows}) hold fewer than 2 skills; collect more "
                                    "rows or raise --alpha")
        folds = fold_ids(y, cfg.folds, cfg.seed)

        t = time.perf_counter()
        cv_task = bar.add_task(f"{cfg.folds}-fold CV x {len(KINDS)} learners", total=cfg.folds * len(KINDS))
        cv = cross_validate(KINDS, X, y, folds, seed=cfg.seed, n_classes=N_SKILLS, jobs=cfg.jobs,
                            progress=lambda r: bar.advance(cv_task))
        timings["cross_validation"] = time.perf_counter() - t

        t = time.perf_counter()
        sizes = curve_sizes(ds.n_rows, cfg.curve_points)
        lc_task = bar.add_task("learning curve", total=len(sizes) * len(KINDS))
        curve = learning_curve(KINDS, X, y, source_row, folds, sizes, seed=cfg.seed, n_classes=N_SKILLS,
                               jobs=cfg.jobs, progress=lambda r: bar.advance(lc_task))
        timings["learning_curve"] = time.perf_counter() - t

        t = time.perf_counter()
        fm_task = bar.add_task("final models", total=len(KINDS))
        finals = _train_final_models(KINDS, X, y, cfg, out / "models", FEATURE_NAMES, SKILL_NAMES, DOMAIN,
                                     lambda: bar.advance(fm_task))
        timings["final_models"] = time.perf_counter() - t

        t = time.perf_counter()
        specs = [EngineSpec.from_file(out / "models" / f"{k}.json") for k in ("frbcs", "c45", "mlp")]
        specs += [OperatorSpec(name) for name in OPERATORS]
        tr_task = bar.add_task(f"trials ({len(specs)} controllers)", total=len(specs) * cfg.trials)
        outputs = run_trials(specs, cfg.trials, cfg.seed, world=WorldSpec(cfg.world, cfg.profile, cfg.field),
                             thresholds=cfg.thresholds, jobs=cfg.jobs, keep_trajectories=cfg.plot_placements,
                             progress=lambda name, n: bar.advance(tr_task, n))
        timings["trials"] = time.perf_counter() - t
    trials = {name: o.results for name, o in outputs.items()}
    latency = {name: _latency(o.latencies_ns) for name, o in outputs.items() if o.latencies_ns.size}
    labels = {s.name: s.label for s in specs}

    t = time.perf_counter()
    oof = {k: out_of_fold_predictions(cv[k], crit.n_rows) for k in KINDS}
    confusions = {k: confusion(y, oof[k], N_SKILLS) for k in KINDS}
    results = _results(cfg, ds, data_path, operator, crit_report, cv, curve, sizes, finals, trials, labels,
                       latency, confusions)
    _write_csvs(out, cv, curve, sizes, trials)
    from soccerdecide.experiments import humanoid_plots

    pngs = humanoid_plots.write_all(out, results, trials, confusions, SKILL_NAMES, cfg)
    timings["report"] = time.perf_counter() - t
    timings["total"] = time.perf_counter() - t_start
    results["timings_s"] = timings
    results["pngs"] = [p.name for p in pngs]
    from soccerdecide.experiments.humanoid_report import write_report

    report = write_report(out / "report.md", results)
    with atomic_write(out / "results.json") as fh:
        fh.write(json.dumps(jsonable(results), indent=1, allow_nan=False) + "\n")
    return ExperimentResult(out, report, results, trials)


def curve_sizes(n_rows: int, points: int) -> list[int]:
    """Rows collected at each learning-curve point: n/2^(points-1), ..., n/2, n."""
    return sorted({max(1, int(round(n_rows / 2 ** k))) for k in range(points)})


def _fit_final(kind: str, X: np.ndarray, y: np.ndarray, seed: int, n_classes: int, path: Path,
               feature_names, label_names, domain: str) -> dict[str, Any]:
    from soccerdecide.experiments.crossval import quiet_convergence
    from soccerdecide.experiments.learners import make_learner

    model = make_learner(kind, seed, n_classes)
    t0 = time.perf_counter()
    with quiet_convergence():
        model.fit(X, y)
    fit_s = time.perf_counter() - t0
    save_model(kind, model, path, feature_names=feature_names, label_names=label_names, domain=domain)
    return {"kind": kind, "fit_s": fit_s, "size": model_size(kind, model),
            "train_acc": float(np.mean(np.asarray(model.predict(X)) == y)), "file": f"models/{path.name}"}


def _train_final_models(kinds, X, y, cfg: ExperimentConfig, folder: Path, feature_names, label_names, domain,
                        tick) -> dict[str, dict[str, Any]]:
    from soccerdecide.humanoid.skills import N_SKILLS
    from soccerdecide.parallel import ordered_map

    calls = [(_fit_final, (k, X, y, cfg.seed, N_SKILLS, folder / f"{k}.json", list(feature_names),
                           list(label_names), domain)) for k in kinds]
    finals = {}
    for res in ordered_map(cfg.jobs, calls):
        finals[res["kind"]] = res
        tick()
    return finals


def _latency(ns: np.ndarray) -> dict[str, float]:
    us = ns.astype(np.float64) / 1000.0
    return {"decisions": int(us.size), "median_us": float(np.median(us)), "p99_us": float(np.percentile(us, 99))}


def _cv_summary(scores: list[FitScore]) -> dict[str, Any]:
    tr = np.array([s.train_acc for s in scores])
    te = np.array([s.test_acc for s in scores])
    return {"train_acc": float(tr.mean()), "test_acc": float(te.mean()),
            "test_std": float(te.std(ddof=1)) if te.size > 1 else 0.0,
            "fit_s": float(np.mean([s.fit_s for s in scores])),
            "size": float(np.mean([s.size for s in scores])),
            "folds": [{"fold": s.split, "n_train": s.n_train, "n_test": s.n_test, "train_acc": s.train_acc,
                       "test_acc": s.test_acc, "size": s.size} for s in scores]}


def _results(cfg, ds, data_path, operator, crit_report, cv, curve, sizes, finals, trials, labels, latency,
             confusions) -> dict[str, Any]:
    from soccerdecide import __version__

    engine = "frbcs_engine"
    comparison = {m: paired_comparison(trials[engine], trials[operator], m)
                  for m in ("time_total", "time_dis", "action_changes", "falls")}
    prov = ds.provenance
    return {
        "config": {**{k: v for k, v in asdict(cfg).items() if k != "thresholds"},
                   "thresholds": asdict(cfg.thresholds)},
        "version": __version__,
        "dataset": {"file": str(data_path), "rows": int(ds.n_rows),
                    "episodes": int(np.unique(ds.meta["episode"]).size) if "episode" in ds.meta else 1,
                    "operator": operator, "source": prov.source if prov else None,
                    "seed": prov.seed if prov else None},
        "critical": {"alpha": crit_report.alpha, "rows_before": crit_report.rows_before,
                     "rows_after": crit_report.rows_after, "changes": crit_report.changes,
                     "histogram": crit_report.as_table()},
        "cv": {k: _cv_summary(v) for k, v in cv.items()},
        "learning_curve": {k: [{"rows_collected": sizes[s.split], "n_train": s.n_train, "train_acc": s.train_acc,
                                "test_acc": s.test_acc} for s in v] for k, v in curve.items()},
        "final_models": finals,
        "controllers": [{"name": n, "label": labels[n], **summarise_trials(trials[n])}
                        for n in CONTROLLER_ORDER if n in trials],
        "latency": latency,
        "learned_from": operator,
        "comparison": comparison,
        "confusion": {k: v.tolist() for k, v in confusions.items()},
    }


def _write_csv(path: Path, rows: list[dict[str, Any]]) -> None:
    with atomic_write(path) as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]) if rows else ["empty"], lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in r.items()})


def _write_csvs(out: Path, cv, curve, sizes, trials) -> None:
    _write_csv(out / "cv.csv", [{"learner": s.kind, "fold": s.split, "n_train": s.n_train, "n_test": s.n_test,
                                 "train_acc": s.train_acc, "test_acc": s.test_acc, "size": s.size}
                                for k in cv for s in cv[k]])
    _write_csv(out / "learning_curve.csv", [{"learner": s.kind, "rows_collected": sizes[s.split],
                                             "n_train": s.n_train, "n_test": s.n_test, "train_acc": s.train_acc,
                                             "test_acc": s.test_acc} for k in curve for s in curve[k]])
    _write_csv(out / "trials.csv", [r.row() for n in CONTROLLER_ORDER if n in trials for r in trials[n]])
