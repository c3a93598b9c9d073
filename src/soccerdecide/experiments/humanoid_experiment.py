"""Seed A's evaluation end to end: dataset -> critical rows -> Table 2 (two CV protocols) -> final
models -> engine options chosen on validation placements -> Tables 4 and 5 on the test placements ->
report.md, CSVs and PNGs.

Steps (`run_experiment`; each a function returning a dataclass: `prepare_data` -> `ExperimentData`,
`cross_validate_protocols` -> `CrossValidation`, `choose_engine_options` -> `EngineChoice`,
`run_test_trials` -> `TrialOutcomes`, `write_outputs`):
1. collect `rows` rows with a simulated person (`humanoid.collect`, identical for any --jobs) or read a
   dataset file (`data`);
2. keep the critical rows (alpha before and after each skill change, within an episode);
3. Table 2 twice, the same learners: **episode-grouped folds** (the primary protocol: no episode in
   two folds, stratified where whole episodes allow; accuracy on the critical rows and on *every* row
   of the held-out episodes; per-class recall) and seed A's **row-level folds** (random stratified rows:
   neighbouring 20 ms cycles of one episode fall on both sides; the learners' default settings, as
   seed A ran it). In the grouped protocol each fold's learner settings are chosen on that fold's
   training rows only (`experiments.search`, nested). The extensions
   (`extensions`: FRBCS on the `ego` and `skill` input sets, `humanoid.feature_sets`) get their own
   rows in the grouped table. A learning curve (grouped fold 0 held out, default settings);
4. final models on all critical rows (settings chosen the same way) saved as models/<learner>.json;
5. engine options: every engine runs every (hold, period) candidate of `consistency_candidates` on
   the **validation placements** (`trials.trial_placements(..., namespace="validation")`, never a
   test placement) beside the operator it learned from; `choose_consistency` picks one per engine by
   the rule written in the report;
6. trials on the test placements: every engine with its chosen options (`<kind>_engine`) and, on seed
   A's inputs, per cycle (`<kind>_engine_per_cycle`, hold 1, period 1), extensions with their chosen
   options (`frbcs_engine_ego`, ...), the simulated
   people (expert, footballer, regular person) and the naive controller;
7. report.md (tables, seed A's numbers for reference, thresholds, the goal and the verdict on seed A's
   claim per configuration with paired tests), cv.csv, cv_by_episode.csv, validation.csv,
   learning_curve.csv, trials.csv, results.json, PNGs.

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
from soccerdecide.engine.consistency import Consistency
from soccerdecide.errors import DataError, SoccerdecideError
from soccerdecide.experiments import rows_every as rows_ext
from soccerdecide.experiments.crossval import (
    FitScore,
    confusion,
    cross_validate,
    learner_kind,
    learning_curve,
    out_of_fold_predictions,
    recall_per_class,
)
from soccerdecide.experiments.results_json import jsonable
from soccerdecide.humanoid.trials import OperatorSpec, TrialResult, TrialThresholds, WorldSpec, run_trials
from soccerdecide.learn.kinds import KINDS, model_size, save_model

OPERATORS: tuple[str, ...] = ("expert", "footballer", "regular", "naive")
METRICS: tuple[str, ...] = ("time_total", "angle", "time_dis", "action_changes", "falls")
#: (hold, period) candidates tried on the validation placements; (1, 1) is the per-cycle engine.
DEFAULT_CANDIDATES: tuple[tuple[int, int], ...] = ((1, 1), (3, 1), (8, 1), (1, 10), (2, 10), (1, 25), (2, 25))
#: Extensions run by default, each in its own rows: the FRBCS on other training rows (`rows-every`: critical
#: + every N-th row, `experiments.rows_every`; `rows-every-ego`: the same rows on the `ego` inputs). The input-set extensions (`ego`, `skill`, ...,
#: `humanoid.feature_sets`) are opt-in: measured in a full run (docs/experiment.md: 15/100 and 3/100 test
#: successes), they cost about a third of the run's time (their engines mostly run to the timeout).
EXTENSIONS: tuple[str, ...] = (rows_ext.EXTENSION, rows_ext.EXTENSION_EGO)
#: The goal of issue 16, as fractions/ratios: successes >= 95 % of trials, changes and falls <= the
#: operator's means, mean time total <= 1.15 x the operator's on the placements where both have it.
GOAL_SUCCESS = 0.95
GOAL_TIME_RATIO = 1.15


def learner_names(extensions: tuple[str, ...]) -> list[str]:
    """frbcs, mlp, c45 (seed A's inputs), then frbcs_<set> per extension input set, frbcs_rows for the
    `rows-every` extension (seed A's inputs, other training rows) and frbcs_rows_ego for `rows-every-ego`."""
    from soccerdecide.humanoid.feature_sets import SUFFIX

    return [*KINDS, *(rows_ext.VARIANTS[e][0] if e in rows_ext.VARIANTS else f"frbcs{SUFFIX[e]}" for e in extensions)]


def input_extensions(extensions: tuple[str, ...]) -> tuple[str, ...]:
    """The extensions that are input sets (every one but `rows-every` and `rows-every-ego`)."""
    return tuple(e for e in extensions if e not in rows_ext.VARIANTS)


def feature_sets_needed(extensions: tuple[str, ...]) -> tuple[str, ...]:
    """The input sets whose columns the run derives: seed A's, the input-set extensions', the rows variants'."""
    rows_sets = (rows_ext.VARIANTS[e][1] for e in extensions if e in rows_ext.VARIANTS)
    return tuple(dict.fromkeys(("seed", *input_extensions(extensions), *rows_sets)))


def feature_set_of_learner(name: str) -> str:
    from soccerdecide.humanoid.feature_sets import SUFFIX

    if name in rows_ext.LEARNERS:
        return rows_ext.LEARNERS[name]
    tail = name[len(learner_kind(name)):]
    return next(k for k, v in SUFFIX.items() if v == tail)


def engine_name(learner: str, per_cycle: bool = False) -> str:
    """frbcs -> frbcs_engine, frbcs_ego -> frbcs_engine_ego (+ _per_cycle)."""
    kind = learner_kind(learner)
    return f"{kind}_engine{learner[len(kind):]}{'_per_cycle' if per_cycle else ''}"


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
    validation_trials: int = 30
    consistency_candidates: tuple[tuple[int, ...], ...] = DEFAULT_CANDIDATES
    extensions: tuple[str, ...] = EXTENSIONS
    search: bool = True
    #: `rows-every` extension: the N candidates (chosen on the training episodes) and its engine's
    #: (hold, period) candidates on the validation placements.
    rows_every: tuple[int, ...] = rows_ext.DEFAULT_EVERY
    rows_candidates: tuple[tuple[int, ...], ...] = rows_ext.DEFAULT_CANDIDATES

    def check(self) -> None:
        from soccerdecide.humanoid.feature_sets import FEATURE_SETS

        if self.data is None and self.rows < 1:
            raise SoccerdecideError(f"--rows must be at least 1 (got {self.rows})")
        if self.alpha < 1:
            raise SoccerdecideError(f"--alpha must be at least 1 (got {self.alpha})")
        if self.trials < 1:
            raise SoccerdecideError(f"--trials must be at least 1 (got {self.trials})")
        if self.validation_trials < 1:
            raise SoccerdecideError(f"--validation-trials must be at least 1 (got {self.validation_trials})")
        if self.folds < 2:
            raise SoccerdecideError(f"--folds must be at least 2 (got {self.folds})")
        if self.jobs < 1:
            raise SoccerdecideError(f"--jobs must be at least 1 (got {self.jobs})")
        if self.operator not in OPERATORS[:3]:
            raise SoccerdecideError(f"--operator must be one of {', '.join(OPERATORS[:3])} (got '{self.operator}')")
        if not self.consistency_candidates:
            raise SoccerdecideError("--candidates needs at least one hold x period pair")
        for c in self.consistency_candidates:
            Consistency(*c)  # one-line error for a bad value
        for e in self.extensions:
            if e not in rows_ext.VARIANTS and (e not in FEATURE_SETS or e == "seed"):
                raise SoccerdecideError(f"unknown extension '{e}' (expected any of: "
                                        f"{', '.join([*(k for k in FEATURE_SETS if k != 'seed'), *rows_ext.VARIANTS])})")
        if not self.rows_every:
            raise SoccerdecideError("--rows-every needs at least one N")
        for n in self.rows_every:
            if isinstance(n, bool) or not isinstance(n, int) or n < 1:
                raise SoccerdecideError(f"--rows-every: N must be a whole number >= 1 (got {n!r})")
        if not self.rows_candidates:
            raise SoccerdecideError("--rows-candidates needs at least one hold x period pair")
        for c in self.rows_candidates:
            Consistency(*c)

    def candidates_of(self, learner: str) -> tuple[tuple[int, ...], ...]:
        """The (hold, period[, confirm]) candidates tried for one learner's engine on the validation placements."""
        return self.rows_candidates if learner in rows_ext.LEARNERS else self.consistency_candidates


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
    for name in (*METRICS, "end_time"):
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


def goal_check(engine: list[TrialResult], operator: list[TrialResult]) -> dict[str, Any]:
    """Issue 16's goal for one engine against the operator it learned from (see GOAL_*)."""
    se, so = summarise_trials(engine), summarise_trials(operator)
    t = paired_comparison(engine, operator, "time_total")
    ratio = t["a"] / t["b"] if t["n"] and t["b"] > 0 else float("nan")
    out = {
        "successes": se["successes"], "trials": se["trials"],
        "success_ok": se["successes"] >= GOAL_SUCCESS * se["trials"],
        "changes": se["action_changes"]["mean"], "operator_changes": so["action_changes"]["mean"],
        "changes_ok": se["action_changes"]["mean"] <= so["action_changes"]["mean"],
        "falls": se["falls"]["mean"], "operator_falls": so["falls"]["mean"],
        "falls_ok": se["falls"]["mean"] <= so["falls"]["mean"],
        "time_ratio": ratio, "time_n": t["n"],
    }
    # the time criterion is the time to the goal state (the timeout where it was not reached), which every
    # trial has: seed A's time total (shown beside it) is missing where the goal state came before a
    # lined-up moment, and a mean over only the trials that have it favours the engines that end that way
    e = paired_comparison(engine, operator, "end_time")
    out["end_time_ratio"] = e["a"] / e["b"] if e["n"] and e["b"] > 0 else float("nan")
    out["time_ok"] = bool(np.isfinite(out["end_time_ratio"]) and out["end_time_ratio"] <= GOAL_TIME_RATIO)
    out["met"] = all(out[k] for k in ("success_ok", "changes_ok", "falls_ok", "time_ok"))
    out["criteria_met"] = int(sum(out[k] for k in ("success_ok", "changes_ok", "falls_ok", "time_ok")))
    return out


def candidate_key(c: Consistency) -> str:
    """'2x25' (hold x period), '2x25c5' when a pending answer is confirmed sooner than the period."""
    return f"{c.hold}x{c.period}" + (f"c{c.confirm}" if c.confirm != c.period else "")


def choose_consistency(candidates: dict[tuple[int, ...], list[TrialResult]],
                       operator: list[TrialResult]) -> tuple[tuple[int, int, int], list[dict[str, Any]]]:
    """The rule (validation placements only): the most successes; ties: the most of the goal's four
    criteria met against the operator, then the lower mean end time (time to the goal state, the
    timeout where not reached), then fewer action changes, then the earlier candidate."""
    rows = []
    for key, res in candidates.items():
        c = Consistency(*key)
        g = goal_check(res, operator)
        s = summarise_trials(res)
        rows.append({"hold": c.hold, "period": c.period, "confirm": c.confirm, **g, "end_time": s["end_time"]["mean"]})
    best = min(range(len(rows)), key=lambda i: (-rows[i]["successes"], -rows[i]["criteria_met"],
                                               round(rows[i]["end_time"], 9), round(rows[i]["changes"], 9), i))
    for i, r in enumerate(rows):
        r["chosen"] = i == best
    return (rows[best]["hold"], rows[best]["period"], rows[best]["confirm"]), rows


# ---- pipeline -----------------------------------------------------------------------------------------
def _progress(console, enabled: bool):
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    return Progress(TextColumn("{task.description:<34}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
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


def _episode_folds(episodes: np.ndarray, crit_episodes: np.ndarray, crit_folds: np.ndarray) -> np.ndarray:
    """The grouped fold of every row of the full dataset (its episode's fold; -1: no critical row)."""
    lookup = dict(zip(crit_episodes.tolist(), crit_folds.tolist(), strict=True))
    return np.array([lookup.get(e, -1) for e in episodes.tolist()], dtype=np.int64)


@dataclass
class ExperimentData:
    """Phase 1-2: the dataset, its input sets, the critical rows and both protocols' folds."""

    ds: Any
    data_path: Path
    operator: str
    crit: Any
    crit_report: Any
    X_sets: dict[str, np.ndarray]  # input set -> columns for every row
    mask: np.ndarray  # which rows are critical
    source_row: np.ndarray  # the dataset row of each critical row
    y: np.ndarray  # labels of the critical rows
    groups: np.ndarray  # episode of each critical row
    folds_row: np.ndarray  # seed A's row-level folds
    folds_ep: np.ndarray  # episode-grouped folds (critical rows)
    all_folds: np.ndarray  # the grouped folds carried to every row of the dataset
    episodes: np.ndarray  # episode of every row of the dataset


@dataclass
class CrossValidation:
    """Phase 3: Table 2 under both protocols, and the learning curve."""

    by_episode: dict[str, list[FitScore]]
    row_level: dict[str, list[FitScore]]
    curve_sizes: list[int]
    curve: Any
    rows_every: dict[str, Any] | None = None  # the `rows-every` extension's choice of N (None: not run)
    rows_every_ego: dict[str, Any] | None = None  # the `rows-every-ego` extension's (None: not run)

    def every(self) -> dict[str, int]:
        """rows learner -> its chosen N (the rows extensions that ran)."""
        out = {}
        for learner, _, key in rows_ext.VARIANTS.values():
            choice = getattr(self, key)
            if choice:
                out[learner] = choice["chosen"]
        return out


@dataclass
class EngineChoice:
    """Phase 5: each engine's (hold, period) chosen on the validation placements, and every candidate's row."""

    chosen: dict[str, Consistency]
    validation: dict[str, Any]


@dataclass
class TrialOutcomes:
    """Phase 6: every controller on the test placements."""

    specs: list
    outputs: dict[str, Any]


def prepare_data(cfg: ExperimentConfig, out: Path, bar) -> ExperimentData:
    """Phases 1-2: collect or read the dataset, derive every input set, select the critical rows, cut folds."""
    from soccerdecide.data.critical import critical_mask, select_critical
    from soccerdecide.data.folds import fold_ids, group_fold_ids
    from soccerdecide.humanoid.feature_sets import FEATURE_SETS, dataset_columns
    from soccerdecide.humanoid.field import get_field

    ds, data_path, operator = _load_or_collect(cfg, out, bar)
    _check_dataset(ds, data_path)
    episodes = np.asarray(ds.meta["episode"]) if "episode" in ds.meta else np.zeros(ds.n_rows, dtype=np.int64)
    cycles = np.asarray(ds.meta["cycle"]) if "cycle" in ds.meta else np.arange(ds.n_rows)
    goal_xy = get_field(cfg.field).opp_goal
    X_sets = {fs: dataset_columns(ds.X, FEATURE_SETS[fs], goal_xy, episodes=episodes, cycles=cycles, labels=ds.y)
              for fs in feature_sets_needed(cfg.extensions)}
    mask = critical_mask(ds.y, episodes, cfg.alpha)
    crit, crit_report = select_critical(ds, cfg.alpha)
    y = crit.y
    groups = episodes[mask]
    if np.unique(y).size < 2:
        raise SoccerdecideError(f"the critical rows ({crit.n_rows}) hold fewer than 2 skills; collect more "
                                "rows or raise --alpha")
    folds_ep = group_fold_ids(y, groups, cfg.folds, cfg.seed)
    return ExperimentData(ds, data_path, operator, crit, crit_report, X_sets, mask, np.flatnonzero(mask), y, groups,
                          fold_ids(y, cfg.folds, cfg.seed), folds_ep, _episode_folds(episodes, groups, folds_ep),
                          episodes)


def cross_validate_protocols(cfg: ExperimentConfig, data: ExperimentData, learners: list[str], bar,
                             timings: dict[str, float]) -> CrossValidation:
    """Phase 3: Table 2 with episode-grouped folds (every learner, nested search) and seed A's row-level
    folds (the learners' defaults, as seed A ran it), then the learning curve."""
    from soccerdecide.humanoid.skills import N_SKILLS

    t = time.perf_counter()
    rows_learners = [n for n in learners if n in rows_ext.LEARNERS]
    n_inner = (min(rows_ext.INNER_FOLDS, cfg.folds) * len(set(cfg.rows_every)) * len(rows_learners)
               if len(set(cfg.rows_every)) > 1 else 0)
    cv_task = bar.add_task(f"{cfg.folds}-fold CV, 2 protocols",
                           total=cfg.folds * (len(KINDS) + len(learners)) + n_inner)
    tick = lambda r: bar.advance(cv_task)  # noqa: E731
    cv_ep: dict[str, list[FitScore]] = {}
    for fs in ("seed", *input_extensions(cfg.extensions)):
        names = [n for n in learners if feature_set_of_learner(n) == fs and n not in rows_ext.LEARNERS]
        cv_ep.update(cross_validate(names, data.X_sets[fs][data.mask], data.y, data.folds_ep, seed=cfg.seed,
                                    n_classes=N_SKILLS, jobs=cfg.jobs, progress=tick, groups=data.groups,
                                    search=cfg.search, X_all=data.X_sets[fs], y_all=data.ds.y,
                                    all_folds=data.all_folds))
    rows_choices: dict[str, Any] = {}
    for n in rows_learners:  # N on the training episodes (inner folds), then Table 2's row for the chosen N
        X, y_all = data.X_sets[rows_ext.LEARNERS[n]], np.asarray(data.ds.y)
        choice = rows_ext.choose_every(X, y_all, data.mask, data.all_folds, cfg.rows_every, cfg.seed, N_SKILLS,
                                       cfg.jobs, tick, learner=n)
        cv_ep[n] = rows_ext.cross_validate_every(X, y_all, data.mask, data.all_folds, choice["chosen"], cfg.seed,
                                                 N_SKILLS, cfg.jobs, tick, learner=n)
        rows_choices[n] = choice
    cv_row = cross_validate(KINDS, data.X_sets["seed"][data.mask], data.y, data.folds_row, seed=cfg.seed,
                            n_classes=N_SKILLS, jobs=cfg.jobs, progress=tick)
    timings["cross_validation"] = time.perf_counter() - t

    t = time.perf_counter()
    sizes = curve_sizes(data.ds.n_rows, cfg.curve_points)
    lc_task = bar.add_task("learning curve", total=len(sizes) * len(KINDS))
    curve = learning_curve(KINDS, data.X_sets["seed"][data.mask], data.y, data.source_row, data.folds_ep, sizes,
                           seed=cfg.seed, n_classes=N_SKILLS, jobs=cfg.jobs, progress=lambda r: bar.advance(lc_task))
    timings["learning_curve"] = time.perf_counter() - t
    return CrossValidation(cv_ep, cv_row, sizes, curve, rows_choices.get(rows_ext.LEARNER),
                           rows_choices.get(rows_ext.LEARNER_EGO))


def choose_engine_options(cfg: ExperimentConfig, learners: list[str], models: Path, operator: str,
                          world: WorldSpec, bar) -> EngineChoice:
    """Phase 5: every engine x every (hold, period) candidate on the validation placements, beside the
    operator; `choose_consistency` picks one per engine (never a test placement)."""
    from soccerdecide.engine.humanoid import EngineSpec

    cands = {n: [Consistency(*c) for c in cfg.candidates_of(n)] for n in learners}
    vspecs: list = [EngineSpec.from_file(models / f"{n}.json", name=f"{n}@{candidate_key(c)}", consistency=c)
                    for n in learners for c in cands[n]]
    vspecs.append(OperatorSpec(operator))
    va_task = bar.add_task(f"validation ({len(vspecs)} runs)", total=len(vspecs) * cfg.validation_trials)
    vout = run_trials(vspecs, cfg.validation_trials, cfg.seed, world=world, thresholds=cfg.thresholds,
                      jobs=cfg.jobs, progress=lambda name, n: bar.advance(va_task, n), namespace="validation")
    chosen: dict[str, Consistency] = {}
    validation: dict[str, Any] = {}
    for n in learners:
        pick, rows = choose_consistency({(c.hold, c.period, c.confirm): vout[f"{n}@{candidate_key(c)}"].results
                                         for c in cands[n]}, vout[operator].results)
        chosen[n] = Consistency(*pick)
        validation[engine_name(n)] = rows
    return EngineChoice(chosen, validation)


def run_test_trials(cfg: ExperimentConfig, learners: list[str], models: Path, choice: EngineChoice,
                    world: WorldSpec, bar, every: int | dict[str, int] | None = None) -> TrialOutcomes:
    """Phase 6: the chosen engines (and seed A's inputs per cycle), the simulated people and the naive
    controller on the same test placements."""
    from soccerdecide.engine.humanoid import EngineSpec

    specs: list = []
    for n in learners:
        path = models / f"{n}.json"
        label = engine_label(n, EngineSpec.from_file(path).label, every)
        c = choice.chosen[n]
        specs.append(EngineSpec.from_file(path, name=engine_name(n), label=f"{label} ({_options_text(c)})",
                                          consistency=c))
        if n in KINDS:  # seed A's configuration; extensions: the chosen engine only (time budget)
            specs.append(EngineSpec.from_file(path, name=engine_name(n, per_cycle=True), label=f"{label}, per cycle"))
    specs += [OperatorSpec(name) for name in OPERATORS]
    tr_task = bar.add_task(f"trials ({len(specs)} controllers)", total=len(specs) * cfg.trials)
    outputs = run_trials(specs, cfg.trials, cfg.seed, world=world, thresholds=cfg.thresholds, jobs=cfg.jobs,
                         keep_trajectories=cfg.plot_placements, progress=lambda name, n: bar.advance(tr_task, n))
    return TrialOutcomes(specs, outputs)


def write_outputs(cfg: ExperimentConfig, out: Path, data: ExperimentData, cv: CrossValidation, finals,
                  choice: EngineChoice, tests: TrialOutcomes, timings: dict[str, float], t_start: float) -> ExperimentResult:
    """Phase 7: results.json, report.md, CSVs and PNGs."""
    from soccerdecide.engine.humanoid import EngineSpec
    from soccerdecide.experiments import humanoid_plots
    from soccerdecide.experiments.humanoid_report import write_report
    from soccerdecide.humanoid.skills import N_SKILLS, SKILL_NAMES

    trials = {name: o.results for name, o in tests.outputs.items()}
    latency = {name: _latency(o.latencies_ns) for name, o in tests.outputs.items() if o.latencies_ns.size}
    every = cv.every()
    learner_of = {engine_name(n, pc): n for n in finals for pc in (False, True)}
    engine_configs = {s.name: {**s.engine_config(), "training_rows": training_rows_of(learner_of[s.name], every)}
                      for s in tests.specs if isinstance(s, EngineSpec)}
    labels = {s.name: s.label for s in tests.specs}

    t = time.perf_counter()
    oof = {k: out_of_fold_predictions(v, data.crit.n_rows) for k, v in cv.by_episode.items()}
    confusions = {k: confusion(data.y, oof[k], N_SKILLS) for k in KINDS}
    results = _results(cfg, data.ds, data.data_path, data.operator, data.crit_report, cv.row_level, cv.by_episode,
                       cv.curve, cv.curve_sizes, finals, trials, labels, latency, engine_configs, choice.validation,
                       data.y, oof)
    _write_csvs(out, cv.row_level, cv.by_episode, cv.curve, cv.curve_sizes, trials, [s.name for s in tests.specs],
                choice.validation)
    results["rows_every"] = cv.rows_every
    results["rows_every_ego"] = cv.rows_every_ego
    pngs = humanoid_plots.write_all(out, results, trials, confusions, SKILL_NAMES, cfg)
    timings["report"] = time.perf_counter() - t
    timings["total"] = time.perf_counter() - t_start
    results["timings_s"] = timings
    results["pngs"] = [p.name for p in pngs]
    report = write_report(out / "report.md", results)
    with atomic_write(out / "results.json") as fh:
        fh.write(json.dumps(jsonable(results), indent=1, allow_nan=False) + "\n")
    return ExperimentResult(out, report, results, trials)


def run_experiment(cfg: ExperimentConfig, out: str | Path, *, console=None, show_progress: bool = True) -> ExperimentResult:
    """Run the whole evaluation into folder `out` (see the module docstring): the phases in order."""
    from rich.console import Console

    from soccerdecide.engine.humanoid import DOMAIN

    cfg.check()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    models = out / "models"
    models.mkdir(exist_ok=True)
    console = console or Console(stderr=True, highlight=False)
    timings: dict[str, float] = {}
    t_start = time.perf_counter()
    learners = learner_names(cfg.extensions)
    world = WorldSpec(cfg.world, cfg.profile, cfg.field)
    with _progress(console, show_progress) as bar:
        t = time.perf_counter()
        data = prepare_data(cfg, out, bar)
        timings["data"] = time.perf_counter() - t

        cv = cross_validate_protocols(cfg, data, learners, bar, timings)

        t = time.perf_counter()
        fm_task = bar.add_task("final models", total=len(learners))
        every = cv.every()
        finals = _train_final_models(learners, final_training_sets(data, learners, every), cfg, models, DOMAIN,
                                     lambda: bar.advance(fm_task))
        timings["final_models"] = time.perf_counter() - t

        t = time.perf_counter()
        choice = choose_engine_options(cfg, learners, models, data.operator, world, bar)
        timings["validation"] = time.perf_counter() - t

        t = time.perf_counter()
        tests = run_test_trials(cfg, learners, models, choice, world, bar, every)
        timings["trials"] = time.perf_counter() - t
    return write_outputs(cfg, out, data, cv, finals, choice, tests, timings, t_start)


def _options_text(c: Consistency) -> str:
    """'hold 2, period 25' (+ ', confirm 5' when a pending answer is confirmed sooner than the period)."""
    return f"hold {c.hold}, period {c.period}" + (f", confirm {c.confirm}" if c.confirm != c.period else "")


def engine_label(learner: str, base: str, every: int | dict[str, int] | None = None) -> str:
    """'FRBCS engine' or, for an extension, 'FRBCS engine + ego inputs (extension)', 'FRBCS engine,
    critical + every 4th row (extension)' and 'FRBCS engine + ego inputs, critical + every 8th row
    (extension)' (`every`: the rows extensions' N, one or learner -> N)."""
    if learner in rows_ext.LEARNERS:
        n = rows_ext.every_of(learner, every)
        inputs = "" if rows_ext.LEARNERS[learner] == "seed" else f" + {rows_ext.LEARNERS[learner]} inputs"
        return f"{base}{inputs}, {rows_ext.describe(n) if n else 'critical + every N-th row'} (extension)"
    fs = feature_set_of_learner(learner)
    return base if fs == "seed" else f"{base} + {fs} inputs (extension)"


def training_rows_of(learner: str, every: int | dict[str, int] | None) -> str:
    """What a learner's final model was trained on, in words (stored with its engine's config)."""
    n = rows_ext.every_of(learner, every)
    return rows_ext.describe(n) if n else "critical"


def curve_sizes(n_rows: int, points: int) -> list[int]:
    """Rows collected at each learning-curve point: n/2^(points-1), ..., n/2, n."""
    return sorted({max(1, int(round(n_rows / 2 ** k))) for k in range(points)})


def _fit_final(name: str, X: np.ndarray, y: np.ndarray, groups: np.ndarray, seed: int, n_classes: int,
               search: bool, path: Path, feature_names, label_names, domain: str) -> dict[str, Any]:
    from soccerdecide.experiments.search import choose_settings
    from soccerdecide.learn.kinds import make_learner, quiet_convergence

    kind = learner_kind(name)
    params, scores = choose_settings(kind, X, y, groups, seed, n_classes) if search else ({}, [])
    model = make_learner(kind, seed, n_classes, params)
    t0 = time.perf_counter()
    with quiet_convergence():
        model.fit(X, y)
    fit_s = time.perf_counter() - t0
    save_model(kind, model, path, feature_names=feature_names, label_names=label_names, domain=domain)
    return {"learner": name, "kind": kind, "fit_s": fit_s, "size": model_size(kind, model), "params": params,
            "search_scores": scores, "train_acc": float(np.mean(np.asarray(model.predict(X)) == y)),
            "file": f"models/{path.name}"}


def final_training_sets(data: ExperimentData, learners: list[str], every: int | dict[str, int] | None
                        ) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """learner -> (X, y, episode) of its final model's training rows: all critical rows, and for the
    rows extensions the critical rows plus every N-th row of the rest (N: `rows_ext.every_of`)."""
    from soccerdecide.data.critical import critical_plus_every

    out = {}
    for n in learners:
        X = data.X_sets[feature_set_of_learner(n)]
        if n in rows_ext.LEARNERS:
            sel = critical_plus_every(data.mask, int(rows_ext.every_of(n, every) or 1))
            out[n] = (X[sel], np.asarray(data.ds.y)[sel], data.episodes[sel])
        else:
            out[n] = (X[data.mask], data.y, data.groups)
    return out


def _train_final_models(learners, sets: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]], cfg: ExperimentConfig,
                        folder: Path, domain, tick) -> dict[str, dict[str, Any]]:
    from soccerdecide.humanoid.feature_sets import FEATURE_SETS
    from soccerdecide.humanoid.skills import N_SKILLS, SKILL_NAMES
    from soccerdecide.parallel import ordered_map

    calls = [(_fit_final, (n, *sets[n], cfg.seed, N_SKILLS, cfg.search, folder / f"{n}.json",
                           list(FEATURE_SETS[feature_set_of_learner(n)]), list(SKILL_NAMES), domain)) for n in learners]
    finals = {}
    for res in ordered_map(cfg.jobs, calls):
        finals[res["learner"]] = res
        tick()
    return finals


def _latency(ns: np.ndarray) -> dict[str, float]:
    us = ns.astype(np.float64) / 1000.0
    return {"decisions": int(us.size), "median_us": float(np.median(us)), "p99_us": float(np.percentile(us, 99))}


def _cv_summary(scores: list[FitScore]) -> dict[str, Any]:
    tr = np.array([s.train_acc for s in scores])
    te = np.array([s.test_acc for s in scores])
    out = {"train_acc": float(tr.mean()), "test_acc": float(te.mean()),
           "test_std": float(te.std(ddof=1)) if te.size > 1 else 0.0,
           "fit_s": float(np.mean([s.fit_s for s in scores])),
           "search_s": float(np.mean([s.search_s for s in scores])),
           "size": float(np.mean([s.size for s in scores])),
           "folds": [{"fold": s.split, "n_train": s.n_train, "n_test": s.n_test, "train_acc": s.train_acc,
                      "test_acc": s.test_acc, "size": s.size, "params": s.params,
                      **({"all_rows_acc": s.all_acc, "n_all_rows": int(s.all_index.size)}
                         if s.all_index is not None else {})} for s in scores]}
    if all(s.all_index is not None for s in scores):
        acc = np.array([s.all_acc for s in scores])
        out["all_rows_acc"] = float(acc.mean())
        out["all_rows_std"] = float(acc.std(ddof=1)) if acc.size > 1 else 0.0
    return out


def _results(cfg, ds, data_path, operator, crit_report, cv_row, cv_ep, curve, sizes, finals, trials, labels,
             latency, engine_configs, validation, y_crit, oof) -> dict[str, Any]:
    from soccerdecide import __version__
    from soccerdecide.humanoid.skills import N_SKILLS

    engines = [n for n in trials if n in engine_configs]
    comparisons = {e: {m: paired_comparison(trials[e], trials[operator], m)
                       for m in ("time_total", "time_dis", "action_changes", "falls")} for e in engines}
    goals = {e: goal_check(trials[e], trials[operator]) for e in engines}
    by_episode = {k: _cv_summary(v) for k, v in cv_ep.items()}
    for k, v in cv_ep.items():
        by_episode[k]["recall"] = recall_per_class(y_crit, oof[k], N_SKILLS)
        idx = np.concatenate([s.all_index for s in v if s.all_index is not None] or [np.zeros(0, np.int64)])
        pred = np.concatenate([s.all_pred for s in v if s.all_pred is not None] or [np.zeros(0, np.int64)])
        by_episode[k]["recall_all_rows"] = recall_per_class(np.asarray(ds.y)[idx], pred, N_SKILLS)
    prov = ds.provenance
    controllers = []
    for n in trials:
        entry = {"name": n, "label": labels[n], **summarise_trials(trials[n])}
        if n in engine_configs:
            entry["engine_config"] = engine_configs[n]
        controllers.append(entry)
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
        "cv": {k: _cv_summary(v) for k, v in cv_row.items()},
        "cv_by_episode": by_episode,
        "learning_curve": {k: [{"rows_collected": sizes[s.split], "n_train": s.n_train, "train_acc": s.train_acc,
                                "test_acc": s.test_acc} for s in v] for k, v in curve.items()},
        "final_models": finals,
        "validation": validation,
        "controllers": controllers,
        "latency": latency,
        "learned_from": operator,
        "comparison": comparisons.get("frbcs_engine", {}),
        "comparisons": comparisons,
        "goal": goals,
        "confusion": {k: confusion(y_crit, oof[k], N_SKILLS).tolist() for k in oof},
    }


def _write_csv(path: Path, rows: list[dict[str, Any]]) -> None:
    with atomic_write(path) as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]) if rows else ["empty"], lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in r.items()})


def _cv_rows(cv: dict[str, list[FitScore]]) -> list[dict[str, Any]]:
    return [{"learner": s.kind, "fold": s.split, "n_train": s.n_train, "n_test": s.n_test, "train_acc": s.train_acc,
             "test_acc": s.test_acc, "all_rows_acc": s.all_acc, "size": s.size,
             "params": json.dumps(s.params, sort_keys=True)} for k in cv for s in cv[k]]


def _write_csvs(out: Path, cv_row, cv_ep, curve, sizes, trials, order, validation) -> None:
    _write_csv(out / "cv.csv", _cv_rows(cv_row))
    _write_csv(out / "cv_by_episode.csv", _cv_rows(cv_ep))
    _write_csv(out / "learning_curve.csv", [{"learner": s.kind, "rows_collected": sizes[s.split],
                                             "n_train": s.n_train, "n_test": s.n_test, "train_acc": s.train_acc,
                                             "test_acc": s.test_acc} for k in curve for s in curve[k]])
    _write_csv(out / "validation.csv", [{"engine": e, **{k: v for k, v in r.items()}}
                                        for e, rows in validation.items() for r in rows])
    _write_csv(out / "trials.csv", [r.row() for n in order if n in trials for r in trials[n]])
