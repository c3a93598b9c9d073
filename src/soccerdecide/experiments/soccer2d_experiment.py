"""Seed B's evaluation end to end: games -> labelled examples -> trees -> test games -> report.

Steps (`run_experiment`):
1. training data: `games` seeded games of the scheme team against the base team (sides alternate),
   logged to out/logs/ (.rcg.gz + .rcl.gz); every kickable-ball situation of the chosen sides is
   replayed (`soccer2d.replay`, the supervisor's path) and labelled by the supervision scheme ->
   out/examples.csv. Or an existing examples file (`examples`), labelled by any labeller;
2. Table 1: training sets of each size in `sizes`, `draws` random draws each (without replacement,
   seeded per size and draw) and their class distributions;
3. Table 2: a C4.5 tree per set: size and training error before and after pruning;
4. Table 3 + Figure 6: the first `test_draws` draws' trees, pruned and unpruned, play `test_games`
   games (`model:PATH`-style team vs the base team); the tree team's situations in those logs are
   labelled by the scheme ("ground truth") and re-predicted with the same model file from the logged
   attributes; what the team chose online is recorded too and compared where the situation matches;
5. Table 4: the largest size's pruned tree (draw 0) against the base and the scheme team;
6. the printed tree (tree.txt, the c4.5 program's layout);
7. FRBCS and MLP learned on the same training sets (draw 0 of each size), scored offline on the
   test situations next to C4.5 (unknown attribute values imputed, see `impute_unknowns`);
8. report.md, CSVs, results.json and the PNGs.

If the training data hold fewer examples than the largest size, the run stops with one line saying
how many there are and how to get more (it does not play more games by itself: the number of games
is part of the configuration, so the same configuration always means the same data).

Every random thing (game seeds, draws, MLP weights) derives from `seed` through `SeedSequence`, and
every task is a pure function of its arguments run through `parallel.ordered_map`, so the numbers
are the same for any `jobs`; only wall-clock times vary (results.json keeps them under `timings_s`).
"""

from __future__ import annotations

import csv
import json
import math
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from soccerdecide.atomicio import atomic_write
from soccerdecide.errors import SoccerdecideError
from soccerdecide.experiments.results_json import jsonable
from soccerdecide.soccer2d.attributes import UNSEEN_DISTANCE, impute_unknowns  # noqa: F401 (re-exported)

N_ACTIONS = 15
LABELS: tuple[str, ...] = tuple(str(a) for a in range(1, N_ACTIONS + 1))  # model labels: action numbers
VARIANTS: tuple[str, ...] = ("pruned", "unpruned")
PHASES = {"train": 1, "draw": 2, "test": 3, "match": 4, "learner": 5}
TREE_TEAM, BASE_TEAM, SCHEME_TEAM = "tree", "base", "scheme"


@dataclass(frozen=True)
class Soccer2dExperimentConfig:
    """What to run. The defaults are seed B's sizes (500..3000, several draws) at a cost of a few
    minutes on two cores; `reduced()` is the configuration the tests use."""

    games: int = 4
    cycles: int = 6000
    examples: str | None = None
    label_sides: str = "both"  # 'both' teams' ball holders, or only the 'scheme' team's
    sizes: tuple[int, ...] = (500, 1000, 1500, 2000, 2500, 3000)
    draws: int = 3
    test_draws: int = 1
    test_games: int = 1
    test_cycles: int = 6000
    match_games: int = 2
    match_cycles: int = 6000
    compare: bool = True
    seed: int = 0
    jobs: int = 1
    kick_off_wait: int | None = None
    gzip_logs: bool = True

    @classmethod
    def reduced(cls, **overrides: Any) -> Soccer2dExperimentConfig:
        """A few short games and small sets: the whole pipeline in well under a minute."""
        base = dict(games=1, cycles=1500, sizes=(200, 400), draws=2, test_games=1, test_cycles=400,
                    match_games=1, match_cycles=300, kick_off_wait=2)
        base.update(overrides)
        return cls(**base)

    def check(self) -> None:
        def positive(name: str, value: int) -> None:
            if value < 1:
                raise SoccerdecideError(f"--{name} must be at least 1 (got {value})")

        if not self.sizes:
            raise SoccerdecideError("--sizes needs at least one training-set size")
        bad = [s for s in self.sizes if s < 1]
        if bad:
            raise SoccerdecideError(f"--sizes must be positive numbers of examples (got {bad[0]})")
        if len(set(self.sizes)) != len(self.sizes):
            raise SoccerdecideError("--sizes must not repeat a size")
        if self.examples is None:
            positive("games", self.games)
            positive("cycles", self.cycles)
        for name in ("draws", "test_games", "test_cycles", "match_games", "match_cycles", "jobs", "test_draws"):
            positive(name.replace("_", "-"), getattr(self, name))
        if self.test_draws > self.draws:
            raise SoccerdecideError(f"--test-draws ({self.test_draws}) cannot exceed --draws ({self.draws})")
        if self.label_sides not in ("both", "scheme"):
            raise SoccerdecideError(f"--label-sides must be 'both' or 'scheme' (got '{self.label_sides}')")
        if self.kick_off_wait is not None and self.kick_off_wait < 0:
            raise SoccerdecideError(f"--kick-off-wait must be 0 or more (got {self.kick_off_wait})")

    @property
    def sorted_sizes(self) -> list[int]:
        return sorted(self.sizes)


@dataclass
class Soccer2dExperimentResult:
    out: Path
    report: Path
    results: dict[str, Any]


def derive_seed(master: int, phase: str, *index: int) -> int:
    """A game / draw / learner seed from the master seed (independent streams per phase and index)."""
    state = np.random.SeedSequence([int(master) % 2 ** 32, PHASES[phase], *[int(i) for i in index]])
    return int(state.generate_state(1, dtype=np.uint32)[0] % 2 ** 31)


def _log_paths(folder: Path, stem: str, gz: bool) -> tuple[Path, Path]:
    suffix = ".gz" if gz else ""
    return folder / f"{stem}.rcg{suffix}", folder / f"{stem}.rcl{suffix}"


# ---- tasks (pure functions of their arguments; run through parallel.ordered_map) ---------------------
def play_training_game(index: int, seed: int, cycles: int, logs: str, gz: bool, kick_off_wait: int | None,
                       label_sides: str) -> dict[str, Any]:
    """Scheme team vs base team (the scheme team left in even games), logged and labelled by the scheme."""
    from soccerdecide.soccer2d.labelling import label_with_scheme
    from soccerdecide.soccer2d.match import Match
    from soccerdecide.soccer2d.replay import Replay
    from soccerdecide.soccer2d.teams import make_team

    scheme_side = "l" if index % 2 == 0 else "r"
    teams = [make_team("scheme", SCHEME_TEAM), make_team("base", BASE_TEAM)]
    left, right = teams if scheme_side == "l" else teams[::-1]
    rcg, rcl = _log_paths(Path(logs), f"train_{index:03d}", gz)
    t0 = time.perf_counter()
    result = Match(left, right, seed=seed, rcg=rcg, rcl=rcl, kick_off_wait=kick_off_wait).run(cycles)
    game_s = time.perf_counter() - t0
    replay = Replay.open(rcg)
    sides = ("l", "r") if label_sides == "both" else (scheme_side,)
    examples = label_with_scheme(replay, list(replay.situations(sides=sides)))
    return {"index": index, "seed": seed, "left": result.left, "right": result.right, "score": list(result.score),
            "cycles": result.time, "scheme_side": scheme_side, "agent_errors": result.agent_errors,
            "rcg": rcg.name, "examples": examples, "game_s": game_s, "total_s": time.perf_counter() - t0}


def tree_categories(schema) -> tuple[list[int], dict[int, list[float]]]:
    """Discrete columns and their declared codes (as C4.5's names file declares them); region code 0 is
    unused (regions are 1..11)."""
    discrete = [j for j, f in enumerate(schema.features) if f.kind == "discrete"]
    cats = {}
    for j in discrete:
        f = schema.features[j]
        codes = [float(k) for k in range(len(f.values))]
        if f.name == "MyCurrentPlayingRegion":
            codes = [c for c in codes if c != 0.0]
        cats[j] = codes
    return discrete, cats


def fit_tree(size: int, draw: int, rows: np.ndarray, X: np.ndarray, y: np.ndarray, discrete: list[int],
             cats: dict[int, list[float]], feature_names: list[str], models: str | None) -> dict[str, Any]:
    """C4.5 on the drawn rows: Table 2's sizes and training errors; the model files when `models`."""
    from soccerdecide.experiments.learners import save_model
    from soccerdecide.learn.c45.classifier import C45Classifier

    Xs, ys = X[rows], y[rows]
    # categories may name a code the rows lack (that gives C4.5's empty "(0.0)" branch) but must not
    # miss one they hold
    cats = {j: sorted(set(v) | set(np.unique(Xs[:, j][~np.isnan(Xs[:, j])]).tolist())) for j, v in cats.items()}
    t0 = time.perf_counter()
    model = C45Classifier(discrete_features=discrete, categories=cats, classes=list(range(N_ACTIONS))).fit(Xs, ys)
    fit_s = time.perf_counter() - t0
    out: dict[str, Any] = {
        "size": size, "draw": draw, "fit_s": fit_s,
        "unpruned_size": int(model.tree_unpruned_.size()), "pruned_size": int(model.tree_pruned_.size()),
        "unpruned_errors": int(np.sum(model.predict(Xs, tree="unpruned") != ys)),
        "pruned_errors": int(np.sum(model.predict(Xs, tree="pruned") != ys)),
        "files": {},
    }
    out["unpruned_error"] = out["unpruned_errors"] / size
    out["pruned_error"] = out["pruned_errors"] / size
    if models is not None:
        for variant in VARIANTS:
            model.prune = variant == "pruned"
            model._finish()
            path = Path(models) / f"c45_{size}_d{draw}_{variant}.json"
            save_model("c45", model, path, feature_names=feature_names, label_names=list(LABELS), domain="soccer2d")
            out["files"][variant] = f"models/{path.name}"
        model.prune = True
        model._finish()
        out["tree_text"] = model.export_text(tree="pruned", feature_names=feature_names,
                                             class_names=list(LABELS))
    return out


class RecordingSelector:
    """The model team's action selector, remembering what it chose online: (time, unum) -> action."""

    def __init__(self, inner) -> None:
        self.inner = inner
        self.chosen: dict[tuple[int, int], int] = {}

    def __call__(self, attributes: np.ndarray, ego) -> int:
        action = self.inner(attributes, ego)
        self.chosen[(int(ego.time), int(ego.unum))] = int(action)
        return action


def _tree_game(model_file: str, opponent: str, index: int, seed: int, cycles: int, rcg: Path, rcl: Path,
               kick_off_wait: int | None):
    from soccerdecide.engine.soccer2d import ModelSelector
    from soccerdecide.soccer2d.match import Match
    from soccerdecide.soccer2d.teams import make_team
    from soccerdecide.soccer2d.teams.base import BaseTeam

    selector = RecordingSelector(ModelSelector(model_file))
    tree = BaseTeam(TREE_TEAM, action_selector=selector)
    other = make_team(opponent, BASE_TEAM if opponent == "base" else SCHEME_TEAM)
    tree_side = "l" if index % 2 == 0 else "r"
    left, right = (tree, other) if tree_side == "l" else (other, tree)
    result = Match(left, right, seed=seed, rcg=rcg, rcl=rcl, kick_off_wait=kick_off_wait).run(cycles)
    return result, selector, tree_side


def play_test_game(size: int, draw: int, variant: str, index: int, seed: int, cycles: int, model_file: str,
                   logs: str, gz: bool, kick_off_wait: int | None) -> dict[str, Any]:
    """One test game of a tree vs the base team; its tree-side situations: scheme vs tree vs online."""
    from soccerdecide.engine.soccer2d import ModelSelector
    from soccerdecide.soccer2d.labelling import label_with_scheme
    from soccerdecide.soccer2d.replay import Replay

    rcg, rcl = _log_paths(Path(logs), f"test_{size}_d{draw}_{variant}_{index:02d}", gz)
    t0 = time.perf_counter()
    result, selector, tree_side = _tree_game(model_file, "base", index, seed, cycles, rcg, rcl, kick_off_wait)
    replay = Replay.open(rcg)
    situations = list(replay.situations(sides=(tree_side,)))
    truth = [int(e.action) for e in label_with_scheme(replay, situations)]
    offline = ModelSelector(model_file)  # the same model file, a fresh engine
    rows = []
    for s, t in zip(situations, truth, strict=True):
        pred = offline(s.attributes, s.ego)
        online = selector.chosen.get((s.time, s.unum), 0)
        rows.append({"size": size, "draw": draw, "variant": variant, "game": index, "log": replay.name,
                     "cycle": s.time, "unum": s.unum, "scheme": t, "tree": pred, "online": online})
    X = np.array([s.attributes for s in situations], dtype=np.float64).reshape(len(situations), -1)
    tree_goals, other_goals = result.score if tree_side == "l" else result.score[::-1]
    return {"size": size, "draw": draw, "variant": variant, "game": index, "seed": seed, "tree_side": tree_side,
            "score": [int(tree_goals), int(other_goals)], "cycles": result.time,
            "agent_errors": result.agent_errors, "online_decisions": len(selector.chosen), "rows": rows,
            "X": X, "rcg": rcg.name, "total_s": time.perf_counter() - t0}


def play_match_game(opponent: str, index: int, seed: int, cycles: int, model_file: str, logs: str, gz: bool,
                    kick_off_wait: int | None) -> dict[str, Any]:
    """One Table 4 game: the tree team against `opponent` (base or scheme)."""
    rcg, rcl = _log_paths(Path(logs), f"match_{opponent}_{index:02d}", gz)
    t0 = time.perf_counter()
    result, selector, tree_side = _tree_game(model_file, opponent, index, seed, cycles, rcg, rcl, kick_off_wait)
    tree_goals, other_goals = result.score if tree_side == "l" else result.score[::-1]
    return {"opponent": opponent, "game": index, "seed": seed, "tree_side": tree_side,
            "score": [int(tree_goals), int(other_goals)], "cycles": result.time, "agent_errors": result.agent_errors,
            "rcg": rcg.name, "total_s": time.perf_counter() - t0}


def fit_and_score_learner(kind: str, size: int, X: np.ndarray, y: np.ndarray, rows: np.ndarray,
                          X_test: np.ndarray, feature_names: list[str], seed: int, discrete: list[int],
                          cats: dict[int, list[float]]) -> dict[str, Any]:
    """A learner on the drawn rows, its predictions for the test situations (offline agreement)."""
    from soccerdecide.experiments.crossval import quiet_convergence
    from soccerdecide.experiments.learners import model_size

    t0 = time.perf_counter()
    if kind == "c45":
        from soccerdecide.learn.c45.classifier import C45Classifier

        cats = {j: sorted(set(v) | set(np.unique(X[rows][:, j][~np.isnan(X[rows][:, j])]).tolist()))
                for j, v in cats.items()}
        model = C45Classifier(discrete_features=discrete, categories=cats, classes=list(range(N_ACTIONS)))
        model.fit(X[rows], y[rows])
        train_pred = model.predict(X[rows])
        pred = model.predict(X_test) if len(X_test) else np.zeros(0, dtype=np.int64)
    elif np.unique(y[rows]).size < 2:  # FRBCS needs two classes; the answer is that one class anyway
        only = int(y[rows][0])
        return {"kind": kind, "size": size, "fit_s": time.perf_counter() - t0, "model_size": 0, "train_acc": 1.0,
                "pred": np.full(len(X_test), only + 1, dtype=np.int64)}
    else:
        from soccerdecide.experiments.learners import make_learner

        model = make_learner(kind, seed, N_ACTIONS)
        Xi = impute_unknowns(X[rows], feature_names)
        with quiet_convergence():
            model.fit(Xi, y[rows])
        train_pred = model.predict(Xi)
        pred = model.predict(impute_unknowns(X_test, feature_names)) if len(X_test) else np.zeros(0, np.int64)
    return {"kind": kind, "size": size, "fit_s": time.perf_counter() - t0, "model_size": model_size(kind, model),
            "train_acc": float(np.mean(np.asarray(train_pred) == y[rows])),
            "pred": np.asarray(pred, dtype=np.int64) + 1}


# ---- pipeline -----------------------------------------------------------------------------------------
def _progress(console, enabled: bool):
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    return Progress(TextColumn("{task.description:<30}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                    console=console, disable=not enabled, transient=False)


def _too_few(n: int, largest: int, cfg: Soccer2dExperimentConfig, source: str) -> SoccerdecideError:
    if cfg.examples is not None:
        how = "label more logs into it (soccerdecide soccer2d label --append) or choose smaller --sizes"
    else:
        per = n / max(1, cfg.games)
        more = math.ceil(largest / per) if per > 0 else "more"
        how = (f"play more games (--games {more} or more; about {per:.0f} examples per game of {cfg.cycles} "
               "cycles here) or choose smaller --sizes")
    what = f"{source} holds" if cfg.examples is not None else f"the {cfg.games} training game(s) gave"
    return SoccerdecideError(f"{what} {n} examples, fewer than the largest training set ({largest}): {how}")


def draw_rows(n: int, size: int, draw: int, seed: int) -> np.ndarray:
    """The rows of training set (size, draw): `size` distinct rows of `n`, sorted."""
    rng = np.random.default_rng(derive_seed(seed, "draw", size, draw))
    return np.sort(rng.choice(n, size=size, replace=False))


def run_experiment(cfg: Soccer2dExperimentConfig, out: str | Path, *, console=None,
                   show_progress: bool = True) -> Soccer2dExperimentResult:
    """Run seed B's evaluation into folder `out` (see the module docstring)."""
    from rich.console import Console

    from soccerdecide.data import make_provenance
    from soccerdecide.parallel import ordered_map
    from soccerdecide.soccer2d.examples import read_examples_dataset, to_dataset, write_examples

    cfg.check()
    # a given examples file is read first: a bad one is one line, before any folder or progress bar
    given = read_examples_dataset(cfg.examples) if cfg.examples is not None else None
    out = Path(out)
    logs, models = out / "logs", out / "models"
    for folder in (out, logs, models):
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise SoccerdecideError(f"{folder}: cannot create the output folder ({exc.strerror})") from None
    console = console or Console(stderr=True, highlight=False)
    timings: dict[str, float] = {}
    t_start = time.perf_counter()
    sizes = cfg.sorted_sizes
    largest = sizes[-1]
    training_games: list[dict[str, Any]] = []
    with _progress(console, show_progress) as bar:
        # 1. training data
        t = time.perf_counter()
        if given is not None:
            ds = given
            source = cfg.examples
        else:
            task = bar.add_task("training games (scheme vs base)", total=cfg.games)
            calls = [(play_training_game, (i, derive_seed(cfg.seed, "train", i), cfg.cycles, str(logs), cfg.gzip_logs,
                                           cfg.kick_off_wait, cfg.label_sides)) for i in range(cfg.games)]
            examples = []
            for g in ordered_map(cfg.jobs, calls):
                examples.extend(g.pop("examples"))
                g["examples"] = None
                training_games.append(g)
                bar.advance(task)
            for g, n in zip(training_games, _examples_per_game(training_games, examples), strict=True):
                g["examples"] = n
            prov = make_provenance("soccerdecide soccer2d experiment", cfg.seed, games=cfg.games, cycles=cfg.cycles,
                                   labeller="scheme", sides=cfg.label_sides)
            write_examples(examples, out / "examples.csv", prov)
            ds = to_dataset(examples, prov)
            source = "examples.csv"
        timings["data"] = time.perf_counter() - t
        if ds.n_rows < largest:
            raise _too_few(ds.n_rows, largest, cfg, str(cfg.examples))
        X, y = ds.X, ds.y
        feature_names = list(ds.feature_names)
        discrete, cats = tree_categories(ds.schema)

        # 2-3. draws and trees
        t = time.perf_counter()
        draws = {(s, d): draw_rows(ds.n_rows, s, d, cfg.seed) for s in sizes for d in range(cfg.draws)}
        task = bar.add_task("C4.5 trees (Tables 1, 2)", total=len(draws))
        calls = [(fit_tree, (s, d, rows, X, y, discrete, cats, feature_names,
                             str(models) if d < cfg.test_draws else None)) for (s, d), rows in draws.items()]
        fits = []
        for f in ordered_map(cfg.jobs, calls):
            fits.append(f)
            bar.advance(task)
        timings["trees"] = time.perf_counter() - t

        # 4. test games
        t = time.perf_counter()
        file_of = {(f["size"], f["draw"], v): str(out / p) for f in fits for v, p in f["files"].items()}
        test_keys = [(s, d, v, k) for s in sizes for d in range(cfg.test_draws) for v in VARIANTS
                     for k in range(cfg.test_games)]
        task = bar.add_task("test games (tree vs base)", total=len(test_keys))
        calls = [(play_test_game, (s, d, v, k, derive_seed(cfg.seed, "test", k), cfg.test_cycles,
                                   file_of[(s, d, v)], str(logs), cfg.gzip_logs, cfg.kick_off_wait))
                 for s, d, v, k in test_keys]
        tests = []
        for g in ordered_map(cfg.jobs, calls):
            tests.append(g)
            bar.advance(task)
        timings["test_games"] = time.perf_counter() - t

        # 5 + 7. Table 4 games and the learner comparison
        t = time.perf_counter()
        best = file_of[(largest, 0, "pruned")]
        match_calls = [(play_match_game, (opp, k, derive_seed(cfg.seed, "match", k), cfg.match_cycles, best,
                                          str(logs), cfg.gzip_logs, cfg.kick_off_wait))
                       for opp in ("base", "scheme") for k in range(cfg.match_games)]
        ref = [g for g in tests if g["size"] == largest and g["draw"] == 0 and g["variant"] == "pruned"]
        X_test = np.vstack([g["X"] for g in ref]) if ref else np.zeros((0, X.shape[1]))
        kinds = ("c45", "frbcs", "mlp") if cfg.compare else ()
        learner_calls = [(fit_and_score_learner, (kind, s, X, y, draws[(s, 0)], X_test, feature_names,
                                                  derive_seed(cfg.seed, "learner", s), discrete, cats))
                         for kind in kinds for s in sizes]
        task = bar.add_task("Table 4 games, FRBCS and MLP", total=len(match_calls) + len(learner_calls))
        matches, learners = [], []
        for r in ordered_map(cfg.jobs, match_calls + learner_calls):
            (learners if "kind" in r else matches).append(r)
            bar.advance(task)
        timings["table4_and_learners"] = time.perf_counter() - t

    t = time.perf_counter()
    truth_ref = np.array([r["scheme"] for g in ref for r in g["rows"]], dtype=np.int64)
    results = _results(cfg, ds, source, training_games, sizes, draws, fits, tests, matches, learners, truth_ref)
    _write_csvs(out, results, fits, tests, matches)
    tree_text = next(f["tree_text"] for f in fits if f["size"] == largest and f["draw"] == 0)
    with atomic_write(out / "tree.txt") as fh:
        fh.write("Decision Tree:\n\n" + tree_text)
    from soccerdecide.experiments import soccer2d_plots

    pngs = soccer2d_plots.write_all(out, results)
    timings["report"] = time.perf_counter() - t
    timings["total"] = time.perf_counter() - t_start
    results["timings_s"] = timings
    results["pngs"] = [p.name for p in pngs]
    from soccerdecide.experiments.soccer2d_report import write_report

    report = write_report(out / "report.md", results, tree_text)
    with atomic_write(out / "results.json") as fh:
        fh.write(json.dumps(jsonable(results), indent=1, allow_nan=False) + "\n")
    return Soccer2dExperimentResult(out, report, results)


def _examples_per_game(games: list[dict[str, Any]], examples) -> list[int]:
    counts = {g["rcg"]: 0 for g in games}
    for e in examples:
        counts[e.log] = counts.get(e.log, 0) + 1
    return [counts[g["rcg"]] for g in games]


# ---- summaries ----------------------------------------------------------------------------------------
def mean_sd(values: Sequence[float]) -> dict[str, float]:
    v = np.asarray(values, dtype=np.float64)
    return {"mean": float(v.mean()), "sd": float(v.std(ddof=1)) if v.size > 1 else 0.0, "n": int(v.size)}


def _distribution(y: np.ndarray) -> list[int]:
    return np.bincount(y, minlength=N_ACTIONS).astype(int).tolist()


def classification(truth: Sequence[int], pred: Sequence[int]) -> dict[str, Any]:
    """Overall ratio and, per action (the scheme's category), situations and how many the model matched."""
    t, p = np.asarray(truth, dtype=np.int64), np.asarray(pred, dtype=np.int64)
    per = {}
    for a in range(1, N_ACTIONS + 1):
        m = t == a
        if m.any():
            per[str(a)] = {"situations": int(m.sum()), "correct": int((p[m] == a).sum()),
                           "ratio": float((p[m] == a).mean())}
    n = int(t.size)
    majority = int(np.bincount(t, minlength=N_ACTIONS + 1).argmax()) if n else 0
    return {"situations": n, "correct": int((t == p).sum()), "ratio": float((t == p).mean()) if n else float("nan"),
            "per_action": per, "majority_action": majority,
            "majority_ratio": float((t == majority).mean()) if n else float("nan"),
            "mean_per_action": float(np.mean([d["ratio"] for d in per.values()])) if per else float("nan")}


def _results(cfg, ds, source, training_games, sizes, draws, fits, tests, matches, learners, truth_ref):
    from soccerdecide import __version__
    from soccerdecide.soccer2d.actions import ACTION_NAMES

    y = ds.y
    table1 = []
    for c, s in enumerate(sizes, start=1):
        dists = np.array([_distribution(y[draws[(s, d)]]) for d in range(cfg.draws)])
        table1.append({"category": c, "size": s, "class_counts_mean": dists.mean(axis=0).tolist(),
                       "class_counts_per_draw": dists.tolist()})
    table2 = []
    for c, s in enumerate(sizes, start=1):
        fs = [f for f in fits if f["size"] == s]
        table2.append({"category": c, "size": s,
                       "draws": [{k: f[k] for k in ("draw", "unpruned_size", "unpruned_errors", "unpruned_error",
                                                    "pruned_size", "pruned_errors", "pruned_error")} for f in fs],
                       **{k: mean_sd([f[k] for f in fs])
                          for k in ("unpruned_size", "unpruned_error", "pruned_size", "pruned_error")}})
    table3 = []
    for c, s in enumerate(sizes, start=1):
        row: dict[str, Any] = {"category": c, "size": s}
        for v in VARIANTS:
            gs = [g for g in tests if g["size"] == s and g["variant"] == v]
            rows = [r for g in gs for r in g["rows"]]
            cl = classification([r["scheme"] for r in rows], [r["tree"] for r in rows])
            matched = [r for r in rows if r["online"]]
            cl["online_matched"] = len(matched)
            cl["online_agree"] = sum(r["online"] == r["tree"] for r in matched)
            cl["online_decisions"] = sum(g["online_decisions"] for g in gs)
            last = {(g["game"], g["draw"]): g["cycles"] for g in gs}
            cl["online_unmatched_last_cycle"] = sum(not r["online"] and r["cycle"] == last[(r["game"], r["draw"])]
                                                    for r in rows)
            cl["per_draw"] = [classification([r["scheme"] for g in gs if g["draw"] == d for r in g["rows"]],
                                             [r["tree"] for g in gs if g["draw"] == d for r in g["rows"]])["ratio"]
                              for d in range(cfg.test_draws)]
            cl["games"] = [{"game": g["game"], "draw": g["draw"], "tree_side": g["tree_side"], "score": g["score"],
                            "situations": len(g["rows"]), "agent_errors": g["agent_errors"]} for g in gs]
            row[v] = cl
        table3.append(row)
    table4 = [{"opponent": m["opponent"], "game": m["game"], "tree_side": m["tree_side"], "score": m["score"],
               "cycles": m["cycles"], "agent_errors": m["agent_errors"]} for m in matches]
    totals = {}
    for opp in ("base", "scheme"):
        ms = [m for m in matches if m["opponent"] == opp]
        w = sum(m["score"][0] > m["score"][1] for m in ms)
        d_ = sum(m["score"][0] == m["score"][1] for m in ms)
        totals[opp] = {"games": len(ms), "goals_for": sum(m["score"][0] for m in ms),
                       "goals_against": sum(m["score"][1] for m in ms), "wins": w, "draws": d_,
                       "losses": len(ms) - w - d_}
    comparison = {}
    for kind in ("c45", "frbcs", "mlp"):
        ls = [r for r in learners if r["kind"] == kind]
        if not ls:
            continue
        comparison[kind] = [{"size": r["size"], "model_size": r["model_size"], "train_acc": r["train_acc"],
                             **{k: v for k, v in classification(truth_ref, r["pred"]).items()}} for r in ls]
    majority = (int(np.bincount(truth_ref, minlength=N_ACTIONS + 1).argmax()) if truth_ref.size else 0)
    largest = sizes[-1]
    return {
        "config": {**asdict(cfg), "sizes": list(cfg.sizes)},
        "version": __version__,
        "action_names": list(ACTION_NAMES),
        "data": {"source": str(source), "examples": int(ds.n_rows), "class_counts": _distribution(y),
                 "labellers": sorted(set(ds.meta["labeller"].tolist())) if "labeller" in ds.meta else [],
                 "logs": int(np.unique(ds.meta["log"]).size) if "log" in ds.meta else 0},
        "training_games": [{k: v for k, v in g.items() if not k.endswith("_s")} for g in training_games],
        "sizes": sizes,
        "table1": table1,
        "table2": table2,
        "table3": table3,
        "table4": table4,
        "table4_totals": totals,
        "comparison": comparison,
        "comparison_situations": int(truth_ref.size),
        "comparison_majority": {"action": majority,
                                "ratio": float(np.mean(truth_ref == majority)) if truth_ref.size else float("nan")},
        "tree": {"size": largest, "draw": 0, "file": f"models/c45_{largest}_d0_pruned.json"},
    }


def _write_csv(path: Path, header: list[str], rows: list[dict[str, Any]]) -> None:
    with atomic_write(path) as fh:
        w = csv.DictWriter(fh, fieldnames=header, lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in r.items() if k in header})


def _write_csvs(out: Path, results: dict[str, Any], fits, tests, matches) -> None:
    names = results["action_names"]
    t1 = [{"category": r["category"], "size": r["size"], "draw": d, **{names[a]: c for a, c in enumerate(counts)}}
          for r in results["table1"] for d, counts in enumerate(r["class_counts_per_draw"])]
    _write_csv(out / "table1_training_sets.csv", ["category", "size", "draw", *names], t1)
    t2 = [{"category": r["category"], "size": r["size"], **d} for r in results["table2"] for d in r["draws"]]
    _write_csv(out / "table2_trees.csv", ["category", "size", "draw", "unpruned_size", "unpruned_errors",
                                          "unpruned_error", "pruned_size", "pruned_errors", "pruned_error"], t2)
    rows = [r for g in tests for r in g["rows"]]
    _write_csv(out / "table3_test_situations.csv", ["size", "draw", "variant", "game", "log", "cycle", "unum",
                                                    "scheme", "tree", "online"], rows)
    t4 = [{"opponent": m["opponent"], "game": m["game"], "tree_side": m["tree_side"], "tree_goals": m["score"][0],
           "opponent_goals": m["score"][1], "cycles": m["cycles"]} for m in matches]
    _write_csv(out / "table4_games.csv", ["opponent", "game", "tree_side", "tree_goals", "opponent_goals", "cycles"],
               t4)
