"""Teach by correcting (DAgger, Ross, Gordon & Bagnell 2011): the engine drives, the operator labels.

An engine trained on its teacher's own episodes fails in the states its own mistakes lead to: the
teacher never went there. DAgger lets the learner drive and asks the teacher what it would do in every
state the learner visits; the labelled states join the data and the learner is trained again.

`run_dagger(cfg, out)`:

* **round 0**: the operator drives `initial_episodes` episodes itself (as `humanoid collect` does:
  `episode_seed(seed, i)`, STOP pauses and all); the engine of round 0 is trained on those rows;
* **round r = 1..R**: the engine of round r-1 (with the chosen hold / period, `engine.Consistency`)
  drives `episodes` episodes from seeds of the `dagger:` namespace (never a test or validation
  placement). On every cycle the operator says which skill it would choose there
  (`ScriptedOperator.would_choose`: its perception and planner, no reaction time, no slip; by default
  without the planner's hysteresis around the skill being executed, which the engine's inputs do not
  show: `label_memory` keeps it) and the engine proposes its own; the **mixing** share says who actually commands the robot: in blocks of
  `MIX_BLOCK_CYCLES` cycles (0.5 s, a person taking over for a moment) the engine drives with
  probability `mixing[r-1]`, else the operator's choice is executed (DAgger's beta = 1 - share).
  Every visited state (not while fallen) becomes a row labelled with the operator's choice, with
  `round` r, `source` operator, the engine's proposal and the driver (`humanoid.corrections`);
  the engine of round r is trained on all rows of rounds 0..r;
* **evaluation**: every round's engine, and the operator, run the same `trials` fixed test placements
  (`trials.run_trials`, namespace "trial"); nothing is chosen on them. `placements="validation"`
  evaluates on the validation list instead: that is where settings are compared.

Instead of a simulated operator's rounds, `corrections` (files of the Trainer's correction mode, or
any humanoid dataset) supply the rounds: their rows keep their `round` (or get the next one), `data`
may replace the simulated round 0. The learner's settings are its defaults; the training rows are every row
(alpha 0) or seed A's critical rows (alpha > 0); hold, period, alpha and the mixing are options. The
defaults (hold 5, alpha 0, labels without the planner's hysteresis) were chosen on the validation
placements (`placements="validation"`); docs/dagger.md has those runs.

Writes `results.json` (`rounds`: one entry per round with `round`, `rows`, `trials`, `successes`,
`time_total`, `action_changes`, `falls`, and more; `operator`: the same for the operator),
`dataset.parquet` (every row with its round and source, appended and flushed per row while the run
goes: a crash keeps what was logged, in `dataset.partial.csv`), `models/round<r>.json`,
`trials.csv`, `dagger.md` (the table) and `dagger.png` (the plot). Every random draw is seeded from
`seed`; the same configuration gives the same files for any `jobs` (wall-clock times are written
apart, to `timings.json`).
"""

from __future__ import annotations

import csv
import json
import random
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from soccerdecide.atomicio import atomic_write
from soccerdecide.engine.consistency import Consistency
from soccerdecide.errors import SoccerdecideError
from soccerdecide.experiments.results_json import jsonable
from soccerdecide.humanoid.trials import TrialResult, TrialThresholds, WorldSpec
from soccerdecide.learn.kinds import KINDS

#: Cycles of one mixing block: who drives is drawn once per block (0.5 s at 50 Hz).
MIX_BLOCK_CYCLES = 25
#: Episodes per worker task: fixed, so that the grouping never depends on the number of jobs.
EPISODES_PER_TASK = 5
SIMULATED_OPERATORS: tuple[str, ...] = ("expert", "footballer", "regular")

# (features, label, engine proposal, driver, cycle, time_s) of one visited state
Row = tuple[tuple[float, ...], int, int, str, int, float]


@dataclass(frozen=True)
class DaggerConfig:
    """What to run. `mixing`: the engine's share of the driving in round 1, 2, ... (the last repeats)."""

    learner: str = "frbcs"
    rounds: int = 3
    episodes: int = 20
    initial_episodes: int | None = None
    operator: str = "expert"
    mixing: tuple[float, ...] = (1.0,)
    hold: int = 5
    period: int = 1
    alpha: int = 0
    trials: int = 100
    seed: int = 0
    world: str = "kinematic"
    profile: str = "t1"
    field: str = "simspark"
    timeout_s: float = 120.0
    jobs: int = 1
    data: str | None = None
    corrections: tuple[str, ...] = ()
    placements: str = "trial"
    label_memory: bool = False

    @property
    def round0_episodes(self) -> int:
        return self.episodes if self.initial_episodes is None else self.initial_episodes

    def check(self) -> None:
        if self.learner not in KINDS:
            raise SoccerdecideError(f"--learner must be one of {', '.join(KINDS)} (got '{self.learner}')")
        if self.rounds < 0:
            raise SoccerdecideError(f"--rounds must be 0 or more (got {self.rounds})")
        for name, v in (("--episodes", self.episodes), ("--initial-episodes", self.round0_episodes),
                        ("--trials", self.trials), ("--jobs", self.jobs)):
            if v < 1:
                raise SoccerdecideError(f"{name} must be at least 1 (got {v})")
        if self.alpha < 0:
            raise SoccerdecideError(f"--alpha must be 0 (every row) or more (got {self.alpha})")
        if self.operator not in SIMULATED_OPERATORS:
            raise SoccerdecideError(f"--operator must be one of {', '.join(SIMULATED_OPERATORS)} "
                                    f"(got '{self.operator}'); human corrections come with --corrections")
        if not self.mixing:
            raise SoccerdecideError("--mixing needs at least one share")
        for m in self.mixing:
            if not (0.0 <= m <= 1.0):
                raise SoccerdecideError(f"--mixing shares must lie in [0, 1] (got {m:g})")
        if not self.timeout_s > 0:
            raise SoccerdecideError(f"--timeout must be positive (got {self.timeout_s})")
        Consistency(self.hold, self.period)
        if self.placements not in ("trial", "validation"):
            raise SoccerdecideError(f"--placements must be trial or validation (got '{self.placements}')")

    def share(self, round_: int) -> float:
        """The engine's share of the driving in round `round_` >= 1."""
        return self.mixing[min(round_ - 1, len(self.mixing) - 1)]


def parse_mixing(text: str) -> tuple[float, ...]:
    """`1`, `0.5,0.75,1` (per round, the last repeats) or `decay:P` (round r: 1 - P^r, Ross's beta = P^r)."""
    text = text.strip()
    try:
        if text.startswith("decay:"):
            p = float(text.removeprefix("decay:"))
            if not 0.0 <= p <= 1.0:
                raise ValueError
            return tuple(1.0 - p ** r for r in range(1, 51))
        return tuple(float(v) for v in text.split(","))
    except ValueError:
        raise SoccerdecideError(f"--mixing '{text}': give shares in [0, 1] like 1 or 0.5,0.75,1, or decay:P "
                                "with P in [0, 1]") from None


def dagger_episode_seed(master_seed: int, round_: int, index: int) -> int:
    """The seed of episode `index` of round `round_` >= 1 (its own namespace: no test placement)."""
    return random.Random(f"dagger:{int(master_seed)}:{int(round_)}:{int(index)}").getrandbits(62)


@dataclass
class EpisodeRows:
    seed: int
    success: bool
    falls: int
    rows: list[Row]


# ---- episodes (pure functions of their arguments: they run in worker processes) ---------------------
class _MixedDriver:
    """Controller for one DAgger episode: logs every visited state, lets the engine or the operator drive."""

    def __init__(self, engine, operator, share: float, label_memory: bool = False) -> None:
        self.engine = engine
        self.operator = operator
        self.share = share
        self.label_memory = label_memory
        self.name, self.label = "dagger", "engine corrected by the operator"
        self.rows: list[Row] = []
        self._field = None

    def reset(self, seed: int, field) -> None:
        self.engine.reset(seed, field)
        self.operator.reset(seed, field)
        self._rng = random.Random(f"dagger-mix:{int(seed)}")
        self._field = field
        self._running = None
        self._engine_drives = True
        self.rows = []

    def act(self, state):
        from soccerdecide.humanoid.features import features_from_state

        proposal = self.engine.act(state)
        label = self.operator.would_choose(state, self._running if self.label_memory else None)
        if state.cycle % MIX_BLOCK_CYCLES == 0:
            self._engine_drives = self._rng.random() < self.share
        skill = proposal if self._engine_drives else label
        if not state.fallen:
            self.rows.append((features_from_state(state, self._field), int(label), int(proposal),
                              "engine" if self._engine_drives else "operator", state.cycle, state.time_s))
        self._running = skill
        return skill


def _operator_episodes(operator: str, world_spec: WorldSpec, seeds: list[int], timeout_s: float) -> list[EpisodeRows]:
    """Round 0: the operator drives (as `humanoid collect`, STOP pauses and all)."""
    from soccerdecide.humanoid.episode import run_episode
    from soccerdecide.humanoid.features import features_from_state
    from soccerdecide.humanoid.operators import make_controller
    from soccerdecide.humanoid.worlds import make_world

    world = make_world(world_spec.name, world_spec.profile, world_spec.field)
    ctrl = make_controller(operator)
    fld = world.field
    out = []
    for seed in seeds:
        rows: list[Row] = []

        def record(state, skill, rows=rows) -> None:
            if not state.fallen:
                rows.append((features_from_state(state, fld), int(skill), -1, "operator", state.cycle, state.time_s))

        res = run_episode(world, ctrl, seed, timeout_s=timeout_s, on_cycle=record)
        out.append(EpisodeRows(seed, res.success, res.falls, rows))
    world.close()
    return out


def _engine_episodes(model_path: str, consistency: Consistency, operator: str, share: float, label_memory: bool,
                     world_spec: WorldSpec, seeds: list[int], timeout_s: float) -> list[EpisodeRows]:
    """Round r >= 1: the engine drives (share of the blocks), the operator labels every state."""
    from soccerdecide.engine.humanoid import EngineSpec
    from soccerdecide.humanoid.episode import run_episode
    from soccerdecide.humanoid.operators import ScriptedOperator
    from soccerdecide.humanoid.worlds import make_world

    world = make_world(world_spec.name, world_spec.profile, world_spec.field)
    engine = EngineSpec.from_file(model_path, consistency=consistency).build()
    driver = _MixedDriver(engine, ScriptedOperator(operator, pauses=False), share, label_memory)
    out = []
    for seed in seeds:
        res = run_episode(world, driver, seed, timeout_s=timeout_s)
        out.append(EpisodeRows(seed, res.success, res.falls, driver.rows))
    world.close()
    return out


# ---- the aggregated dataset ---------------------------------------------------------------------------
class _Aggregate:
    """Every row so far, in memory (for training) and in the dataset file (appended and flushed)."""

    def __init__(self, recorder, world_name: str, operator_label: str) -> None:
        self.recorder = recorder
        self.world_name = world_name
        self.operator_label = operator_label
        self.X: list[tuple[float, ...]] = []
        self.y: list[int] = []
        self.round: list[int] = []
        self.episode: list[int] = []
        self.next_episode = 0

    def add_episode(self, round_: int, rows: Sequence[Row], source: str = "operator",
                    operator_label: str | None = None) -> int:
        ep = self.next_episode
        self.next_episode += 1
        for feats, label, proposal, driver, cycle, time_s in rows:
            self.recorder.append(feats, label, {"episode": ep, "cycle": cycle, "time_s": time_s,
                                                "operator": operator_label or self.operator_label,
                                                "world": self.world_name, "round": round_, "source": source,
                                                "engine_skill": proposal, "driver": driver})
            self.X.append(feats)
            self.y.append(label)
            self.round.append(round_)
            self.episode.append(ep)
        return ep

    def training_rows(self, up_to_round: int, alpha: int) -> tuple[np.ndarray, np.ndarray]:
        from soccerdecide.data.critical import critical_mask

        X = np.asarray(self.X, dtype=np.float64).reshape(-1, 8)
        y = np.asarray(self.y, dtype=np.int64)
        keep = np.asarray(self.round, dtype=np.int64) <= up_to_round
        X, y, ep = X[keep], y[keep], np.asarray(self.episode, dtype=np.int64)[keep]
        if alpha > 0:
            mask = critical_mask(y, ep, alpha)
            X, y = X[mask], y[mask]
        return X, y


def _fit_and_save(kind: str, X: np.ndarray, y: np.ndarray, seed: int, path: Path) -> dict[str, Any]:
    from soccerdecide.engine.humanoid import DOMAIN
    from soccerdecide.humanoid.features import FEATURE_NAMES
    from soccerdecide.humanoid.skills import N_SKILLS, SKILL_NAMES
    from soccerdecide.learn.kinds import make_learner, model_size, quiet_convergence, save_model

    if np.unique(y).size < 2:
        raise SoccerdecideError(f"the training rows ({y.size}) hold fewer than 2 skills; give more episodes "
                                "or a lower --alpha")
    model = make_learner(kind, seed, N_SKILLS)
    with quiet_convergence():
        model.fit(X, y)
    save_model(kind, model, path, feature_names=list(FEATURE_NAMES), label_names=list(SKILL_NAMES), domain=DOMAIN)
    return {"size": model_size(kind, model), "train_acc": float(np.mean(np.asarray(model.predict(X)) == y))}


# ---- summaries ----------------------------------------------------------------------------------------
def _mean(values: list[float]) -> tuple[float, float, int]:
    v = np.asarray(values, dtype=np.float64)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return float("nan"), float("nan"), 0
    return float(v.mean()), float(v.std(ddof=1)) if v.size > 1 else 0.0, int(v.size)


def trial_summary(results: list[TrialResult]) -> dict[str, Any]:
    """successes, time_total (mean s over the trials that have it), action_changes and falls (means)."""
    m = [r.metrics for r in results]
    t, t_sd, t_n = _mean([x.time_total for x in m])
    c, c_sd, _ = _mean([float(x.action_changes) for x in m])
    f, f_sd, _ = _mean([float(x.falls) for x in m])
    return {"trials": len(m), "successes": int(sum(x.success for x in m)), "time_total": t,
            "time_total_std": t_sd, "time_total_n": t_n, "action_changes": c, "action_changes_std": c_sd,
            "falls": f, "falls_std": f_sd}


@dataclass
class DaggerResult:
    out: Path
    results: dict[str, Any]
    trials: dict[str, list[TrialResult]]


def _provenance(cfg: DaggerConfig, world_info: dict[str, Any], operator_label: str):
    from soccerdecide import __version__
    from soccerdecide.data.schema import Provenance
    from soccerdecide.humanoid.collect import created_at

    extra = {**world_info, "operator": cfg.operator, "operator_label": operator_label, "simulated_operator": True,
             "dagger": {k: v for k, v in asdict(cfg).items() if k not in ("jobs",)},
             "episode_seeds": "round 0: episode_seed(seed, i); round r >= 1: Random('dagger:<seed>:<r>:<i>')"
                              ".getrandbits(62)"}
    return Provenance(source="soccerdecide humanoid dagger", seed=cfg.seed, tool_version=f"soccerdecide {__version__}",
                      created_at=created_at(), extra=extra)


def run_dagger(cfg: DaggerConfig, out: str | Path, *, progress: Callable[[str, int, int], None] | None = None,
               overwrite: bool = False) -> DaggerResult:
    """Run every round into folder `out` (see the module docstring). `progress(phase, done, total)`."""
    from soccerdecide.data.recorder import RowRecorder
    from soccerdecide.engine.humanoid import EngineSpec
    from soccerdecide.humanoid.collect import episode_seed
    from soccerdecide.humanoid.corrections import correction_schema, read_training_rows
    from soccerdecide.humanoid.operators import make_controller
    from soccerdecide.humanoid.trials import OperatorSpec, run_trials
    from soccerdecide.humanoid.worlds import make_world

    cfg.check()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "models").mkdir(exist_ok=True)
    tick = progress or (lambda phase, done, total: None)
    world_spec = WorldSpec(cfg.world, cfg.profile, cfg.field)
    probe = make_world(cfg.world, cfg.profile, cfg.field)  # bad world / profile / field fail here
    world_info, world_name = probe.info(), probe.name
    probe.close()
    op_label = make_controller(cfg.operator).label
    corrections = [read_training_rows(p, default_source="correction") for p in cfg.corrections]  # fail early
    base = read_training_rows(cfg.data) if cfg.data else None
    consistency = Consistency(cfg.hold, cfg.period)
    th = TrialThresholds(timeout_s=cfg.timeout_s)
    timings: dict[str, float] = {}
    t_start = time.perf_counter()
    recorder = RowRecorder(out / "dataset.parquet", correction_schema(), _provenance(cfg, world_info, op_label),
                           overwrite=overwrite)
    agg = _Aggregate(recorder, world_name, op_label)
    rounds: list[dict[str, Any]] = []
    trials: dict[str, list[TrialResult]] = {}
    try:
        # the operator on the test placements, once
        t = time.perf_counter()
        op_out = run_trials([OperatorSpec(cfg.operator)], cfg.trials, cfg.seed, world=world_spec, thresholds=th,
                            jobs=cfg.jobs, namespace=cfg.placements)
        trials["operator"] = op_out[cfg.operator].results
        timings["operator_trials"] = time.perf_counter() - t

        # the rounds' data sources: round 0, then simulated rounds or the correction files
        plan: list[tuple[int, str]] = [(0, "round 0")]
        if corrections:
            numbers = sorted({int(r) for ds in corrections for r in np.unique(ds.meta["round"]) if int(r) > 0})
            plan += [(r, "corrections") for r in (numbers or [1])]
        else:
            plan += [(r, "simulated") for r in range(1, cfg.rounds + 1)]
        for r, kind in plan:
            t = time.perf_counter()
            share = 0.0 if r == 0 else cfg.share(r) if kind == "simulated" else float("nan")
            eps: list[EpisodeRows] = []
            if r == 0 and base is not None:
                _add_dataset(agg, base, only_round=None, round_=0)
            elif r == 0:
                seeds = [episode_seed(cfg.seed, i) for i in range(cfg.round0_episodes)]
                eps = _run_episode_tasks(cfg.jobs, _operator_episodes, (cfg.operator, world_spec), seeds,
                                         cfg.timeout_s, "round 0: operator episodes", tick)
            elif kind == "simulated":
                seeds = [dagger_episode_seed(cfg.seed, r, i) for i in range(cfg.episodes)]
                model = str(out / "models" / f"round{r - 1}.json")
                eps = _run_episode_tasks(cfg.jobs, _engine_episodes, (model, consistency, cfg.operator, share,
                                                                     cfg.label_memory, world_spec), seeds, cfg.timeout_s,
                                         f"round {r}: engine episodes", tick)
            else:
                for ds in corrections:
                    _add_dataset(agg, ds, only_round=r, round_=r, fill_round=(r == plan[1][0]))
            episode_ids = []
            for ep in eps:
                episode_ids.append(agg.add_episode(r, ep.rows))
            timings[f"round{r}_data"] = time.perf_counter() - t

            t = time.perf_counter()
            X, y = agg.training_rows(r, cfg.alpha)
            fit = _fit_and_save(cfg.learner, X, y, cfg.seed, out / "models" / f"round{r}.json")
            timings[f"round{r}_fit"] = time.perf_counter() - t

            t = time.perf_counter()
            spec = EngineSpec.from_file(out / "models" / f"round{r}.json", name=f"round{r}", consistency=consistency)
            res = run_trials([spec], cfg.trials, cfg.seed, world=world_spec, thresholds=th, jobs=cfg.jobs,
                             namespace=cfg.placements)[spec.name].results
            trials[f"round{r}"] = res
            timings[f"round{r}_trials"] = time.perf_counter() - t
            tick("rounds done", r + 1, len(plan))
            rounds.append(_round_entry(r, kind, share, agg, eps, episode_ids, X, fit, res))
    finally:
        if recorder.failed is not None:
            recorder.abandon()
        else:
            recorder.close()
    timings["total"] = time.perf_counter() - t_start
    results = _results(cfg, op_label, trials["operator"], rounds)
    _write_outputs(out, cfg, results, trials, timings)
    return DaggerResult(out, results, trials)


def _run_episode_tasks(jobs: int, fn, head: tuple, seeds: list[int], timeout_s: float, phase: str,
                       tick: Callable[[str, int, int], None]) -> list[EpisodeRows]:
    from soccerdecide.parallel import ordered_map

    groups = [seeds[a:a + EPISODES_PER_TASK] for a in range(0, len(seeds), EPISODES_PER_TASK)]
    out: list[EpisodeRows] = []
    for part in ordered_map(jobs, [(fn, (*head, g, timeout_s)) for g in groups]):
        out.extend(part)
        tick(phase, len(out), len(seeds))
    return out


def _add_dataset(agg: _Aggregate, ds, *, only_round: int | None, round_: int, fill_round: bool = False) -> None:
    """Rows of a file (`read_training_rows`) as episodes of `round_`: its episodes stay episodes.

    `only_round`: take the rows whose own round is this one (and, with `fill_round`, those with round 0
    in a correction file that has no rounds: a Trainer file always numbers them)."""
    rnd = np.asarray(ds.meta["round"], dtype=np.int64)
    keep = np.ones(ds.n_rows, dtype=bool) if only_round is None else (rnd == only_round) | (fill_round & (rnd == 0))
    idx = np.flatnonzero(keep)
    if idx.size == 0:
        return
    ep = np.asarray(ds.meta["episode"])[idx]
    starts = np.concatenate(([0], np.flatnonzero(ep[1:] != ep[:-1]) + 1, [idx.size]))
    for a, b in zip(starts[:-1], starts[1:], strict=True):
        rows = []
        for i in idx[a:b]:
            rows.append((tuple(float(v) for v in ds.X[i]), int(ds.y[i]), int(ds.meta["engine_skill"][i]),
                         str(ds.meta["driver"][i]), int(ds.meta["cycle"][i]), float(ds.meta["time_s"][i])))
        i0 = idx[a]
        agg.add_episode(round_, rows, source=str(ds.meta["source"][i0]), operator_label=str(ds.meta["operator"][i0]))


def _round_entry(r: int, kind: str, share: float, agg: _Aggregate, eps: list[EpisodeRows], episode_ids: list[int],
                 X: np.ndarray, fit: dict[str, Any], res: list[TrialResult]) -> dict[str, Any]:
    rounds = np.asarray(agg.round, dtype=np.int64)
    new = int(np.sum(rounds == r))
    entry: dict[str, Any] = {
        "round": r, "source": kind, "rows": int(np.sum(rounds <= r)), "new_rows": new, "train_rows": int(X.shape[0]),
        "engine_share": share, "episodes": len(eps), "episode_ids": episode_ids,
        "episode_successes": int(sum(e.success for e in eps)),
        "model": f"models/round{r}.json", "model_size": fit["size"], "train_acc": fit["train_acc"],
    }
    if r > 0 and eps:
        labels = np.array([row[1] for e in eps for row in e.rows], dtype=np.int64)
        proposals = np.array([row[2] for e in eps for row in e.rows], dtype=np.int64)
        entry["agreement"] = float(np.mean(labels == proposals)) if labels.size else float("nan")
    return {**entry, **trial_summary(res)}


def _results(cfg: DaggerConfig, op_label: str, op_trials: list[TrialResult], rounds: list[dict[str, Any]]):
    from soccerdecide import __version__
    from soccerdecide.learn.kinds import TITLES

    return {
        "config": {**{k: v for k, v in asdict(cfg).items() if k != "jobs"}, "mixing": list(cfg.mixing[:max(1, cfg.rounds)])},
        "version": __version__,
        "learner": cfg.learner, "learner_title": TITLES[cfg.learner],
        "consistency": Consistency(cfg.hold, cfg.period).as_dict(),
        "operator": {"name": cfg.operator, "label": op_label, **trial_summary(op_trials)},
        "rounds": rounds,
    }


def _write_outputs(out: Path, cfg: DaggerConfig, results: dict[str, Any], trials: dict[str, list[TrialResult]],
                   timings: dict[str, float]) -> None:
    from soccerdecide.experiments import dagger_report

    with atomic_write(out / "results.json") as fh:
        fh.write(json.dumps(jsonable(results), indent=1, allow_nan=False) + "\n")
    with atomic_write(out / "timings.json") as fh:
        fh.write(json.dumps({k: round(v, 3) for k, v in timings.items()}, indent=1) + "\n")
    with atomic_write(out / "trials.csv") as fh:
        rows = [r.row() for name in trials for r in trials[name]]
        for row, name in zip(rows, [n for n in trials for _ in trials[n]], strict=True):
            row["controller"] = name
        w = csv.DictWriter(fh, fieldnames=list(rows[0]), lineterminator="\n")
        w.writeheader()
        for row in rows:
            w.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in row.items()})
    dagger_report.write_table(out / "dagger.md", results)
    dagger_report.write_plot(out / "dagger.png", results)
