"""Seed B's evaluation end to end: games -> labelled examples -> trees -> test games -> report.

Steps (`run_experiment`, one function per phase, each returning what it made: `collect_training_data`
-> `TrainingData`, `fit_trees` -> `TreeFits`, `play_test_games`, `score_held_out` -> `HeldOut`,
`write_outputs` -> `Soccer2dExperimentResult`):
1. training data: `games` seeded games of the scheme team against the base team (sides alternate),
   logged to out/logs/ (.rcg.gz + .rcl.gz); every kickable-ball situation of the chosen sides is
   replayed (`soccer2d.labels.replay`, the supervisor's path) and labelled by the supervision scheme ->
   out/examples.csv (which rule fired is counted too). Or an existing examples file (`examples`),
   labelled by any labeller;
2. Table 1: training sets of each size in `sizes`, `draws` random draws each (without replacement,
   seeded per size and draw) and their action distributions;
3. Table 2: a C4.5 tree per set: size and training error before and after pruning; every tree is
   written as a model file;
4. Table 3: the first `test_draws` draws' trees, pruned and unpruned, play `test_games` games
   (`model:PATH`-style team vs the base team); the tree team's situations in those logs are labelled
   by the scheme ("ground truth") and re-predicted with the same model file from the logged
   attributes; what the team chose online is recorded too and compared where the situation matches.
   Scored by accuracy (seed B's "classification ratio"), balanced accuracy, macro-F1, per action,
   beside two chance baselines (`classmetrics`);
5. Figure 6: every draw's trees classify one fixed held-out set, all test games' situations pooled:
   mean and spread over the draws, the baselines as lines;
6. Table 4: the largest size's pruned tree (draw 0) in every pairing (`soccer2d_matches`): by default
   the tree team against base and against its teacher (the scheme team) head to head on the same
   `match_games` seeds; goal differences with intervals and paired tests, and the
   learned team's goal (not worse than the teacher);
7. the printed tree (tree.txt, the c4.5 program's layout);
8. FRBCS and MLP learned on the same training sets (draw 0 of each size), scored on the held-out set
   next to C4.5 and the baselines (unknown attribute values imputed, see `impute_unknowns`);
9. report.md, CSVs, results.json and the PNGs.

The seeds of the test and Table 4 games are disjoint from the training games' seeds (`game_seeds`),
and nothing is chosen on the test games: their situations are only scored.

If the training data hold fewer examples than the largest size, the run stops with one line saying
how many there are and how to get more (it does not play more games by itself: the number of games
is part of the configuration, so the same configuration always means the same data).

Every random thing (game seeds, draws, MLP weights, the random baseline) derives from `seed` through
`SeedSequence`, and every task is a pure function of its arguments run through `parallel.ordered_map`,
so the numbers are the same for any `jobs`; only wall-clock times vary (results.json keeps them under
`timings_s`).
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
from soccerdecide.experiments.classmetrics import baseline_scores, headline, scores
from soccerdecide.experiments.results_json import jsonable
from soccerdecide.experiments.soccer2d_matches import FULL_SIZE_GAMES, TEACHER_TEAMS, game_calls, pairing
from soccerdecide.soccer2d.team.attributes import UNSEEN_DISTANCE, impute_unknowns  # noqa: F401 (re-exported)

N_ACTIONS = 15
LABELS: tuple[str, ...] = tuple(str(a) for a in range(1, N_ACTIONS + 1))  # model labels: action numbers
VARIANTS: tuple[str, ...] = ("pruned", "unpruned")
PHASES = {"train": 1, "draw": 2, "test": 3, "match": 4, "learner": 5, "baseline": 6}
TREE_TEAM, BASE_TEAM, SCHEME_TEAM = "tree", "base", "scheme"
ACTION_NUMBERS: tuple[int, ...] = tuple(range(1, N_ACTIONS + 1))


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
    match_games: int = 20
    match_cycles: int = 6000
    opponents: tuple[str, ...] = ("base", "scheme")
    match_logs: bool = False
    compare: bool = True
    seed: int = 0
    jobs: int = 1
    kick_off_wait: int | None = None
    gzip_logs: bool = True
    #: attribute sets whose trees are evaluated: 'seedb' (seed B's 35: Tables 1-4, always) and the
    #: 'seedb+lanes' extension (its own rows, `soccer2d_lanes`)
    attributes: tuple[str, ...] = ("seedb", "seedb+lanes")

    @classmethod
    def reduced(cls, **overrides: Any) -> Soccer2dExperimentConfig:
        """A few short games and small sets: the whole pipeline in well under a minute."""
        base = dict(games=1, cycles=1500, sizes=(150, 300), draws=2, test_games=1, test_cycles=400,
                    match_games=3, match_cycles=200, kick_off_wait=2)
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
        if not self.opponents:
            raise SoccerdecideError("--opponents needs at least one opponent")
        if len(set(self.opponents)) != len(self.opponents):
            raise SoccerdecideError("--opponents must not repeat an opponent")
        for name in self.opponents:
            pairing(name)
        from soccerdecide.soccer2d.team.lanes import ATTRIBUTE_SETS, SEEDB

        for name in self.attributes:
            if name not in ATTRIBUTE_SETS:
                raise SoccerdecideError(f"--attributes: unknown attribute set '{name}' (choose from "
                                        f"{', '.join(ATTRIBUTE_SETS)})")
        if len(set(self.attributes)) != len(self.attributes):
            raise SoccerdecideError("--attributes must not repeat an attribute set")
        if SEEDB not in self.attributes:
            raise SoccerdecideError("--attributes must include seedb (seed B's 35 attributes: Tables 1-4)")

    @property
    def lanes(self) -> bool:
        """The `seedb+lanes` extension runs (it needs training games: its columns come from the replays)."""
        return "seedb+lanes" in self.attributes and self.examples is None

    @property
    def full_size_games(self) -> bool:
        """Table 4 plays enough games per pairing to decide something (20 or more)."""
        return self.match_games >= FULL_SIZE_GAMES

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


def game_seeds(cfg: Soccer2dExperimentConfig) -> dict[str, list[int]]:
    """The game seeds of every phase; test and Table 4 seeds never equal a training game's seed.

    Seed k of a phase is `derive_seed(seed, phase, k)`; in the (rare) case it equals a training seed,
    the next candidate `derive_seed(seed, phase, k, attempt)` is taken, so the games that score a tree
    never replay a game its examples came from.
    """
    train = [derive_seed(cfg.seed, "train", i) for i in range(cfg.games)] if cfg.examples is None else []
    taken = set(train)

    def fresh(phase: str, k: int) -> int:
        value, attempt = derive_seed(cfg.seed, phase, k), 0
        while value in taken:
            attempt += 1
            value = derive_seed(cfg.seed, phase, k, attempt)
        return value

    return {"train": train, "test": [fresh("test", k) for k in range(cfg.test_games)],
            "match": [fresh("match", k) for k in range(cfg.match_games)]}


def _log_paths(folder: Path, stem: str, gz: bool) -> tuple[Path, Path]:
    suffix = ".gz" if gz else ""
    return folder / f"{stem}.rcg{suffix}", folder / f"{stem}.rcl{suffix}"


# ---- tasks (pure functions of their arguments; run through parallel.ordered_map) ---------------------
def play_training_game(index: int, seed: int, cycles: int, logs: str, gz: bool, kick_off_wait: int | None,
                       label_sides: str, lanes: bool = False) -> dict[str, Any]:
    """Scheme team vs base team (the scheme team left in even games), logged and labelled by the scheme;
    with `lanes`, also every situation's `seedb+lanes` candidate columns (from the same ego view)."""
    from soccerdecide.soccer2d.labels.labelling import example_of
    from soccerdecide.soccer2d.labels.replay import Replay
    from soccerdecide.soccer2d.server.match import Match
    from soccerdecide.soccer2d.team.teams import make_team

    scheme_side = "l" if index % 2 == 0 else "r"
    teams = [make_team("scheme", SCHEME_TEAM), make_team("base", BASE_TEAM)]
    left, right = teams if scheme_side == "l" else teams[::-1]
    rcg, rcl = _log_paths(Path(logs), f"train_{index:03d}", gz)
    t0 = time.perf_counter()
    result = Match(left, right, seed=seed, rcg=rcg, rcl=rcl, kick_off_wait=kick_off_wait).run(cycles)
    game_s = time.perf_counter() - t0
    replay = Replay.open(rcg, find_rcl=False, lazy=True)  # no kicks needed (the .rcl stays unread); shows parsed where kickable
    sides = ("l", "r") if label_sides == "both" else (scheme_side,)
    situations = list(replay.situations(sides=sides))
    decisions = scheme_decisions(situations)
    examples = [example_of(replay, s, d.action, "scheme") for s, d in zip(situations, decisions, strict=True)]
    return {"index": index, "seed": seed, "left": result.left, "right": result.right, "score": list(result.score),
            "cycles": result.time, "scheme_side": scheme_side, "agent_errors": result.agent_errors,
            "rcg": rcg.name, "examples": examples, "rules": rule_counts(decisions), "game_s": game_s,
            "total_s": time.perf_counter() - t0, **({"lanes": lane_rows(situations)} if lanes else {})}


def lane_rows(situations) -> np.ndarray:
    """The `seedb+lanes` candidate columns of every situation (rows in order)."""
    from soccerdecide.soccer2d.team.lanes import LANE_ATTRIBUTE_NAMES, compute_lane_attributes

    return np.array([compute_lane_attributes(s.ego) for s in situations],
                    dtype=np.float64).reshape(len(situations), len(LANE_ATTRIBUTE_NAMES))


def scheme_decisions(situations) -> list:
    """The supervision scheme's decision (action and rule) for every situation (what `label_with_scheme` labels)."""
    from soccerdecide.soccer2d.team.scheme import decide

    return [decide(s.ego) for s in situations]


def rule_counts(decisions) -> dict[str, int]:
    """How often each scheme rule fired, by the rule ('M7 opponent very close, ...': 120)."""
    counts: dict[str, int] = {}
    for d in decisions:
        counts[d.rule] = counts.get(d.rule, 0) + 1
    return counts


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
             cats: dict[int, list[float]], feature_names: list[str], models: str, want_text: bool,
             cf: float = 0.25, stem: str = "c45") -> dict[str, Any]:
    """C4.5 on the drawn rows: Table 2's sizes and training errors, both trees as model files in `models`
    (`<stem>_<size>_d<draw>_<variant>.json`), and the pruned tree printed when `want_text`."""
    from soccerdecide.learn.c45.classifier import C45Classifier
    from soccerdecide.learn.kinds import save_model

    Xs, ys = X[rows], y[rows]
    # categories may name a code the rows lack (that gives C4.5's empty "(0.0)" branch) but must not
    # miss one they hold
    cats = {j: sorted(set(v) | set(np.unique(Xs[:, j][~np.isnan(Xs[:, j])]).tolist())) for j, v in cats.items()}
    t0 = time.perf_counter()
    model = C45Classifier(cf=cf, discrete_features=discrete, categories=cats, classes=list(range(N_ACTIONS))).fit(Xs, ys)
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
    for variant in VARIANTS:
        path = Path(models) / f"{stem}_{size}_d{draw}_{variant}.json"
        save_model("c45", model, path, feature_names=feature_names, label_names=list(LABELS), domain="soccer2d",
                   tree=variant)
        out["files"][variant] = f"models/{path.name}"
    if want_text:
        out["tree_text"] = model.export_text(tree="pruned", feature_names=feature_names, class_names=list(LABELS))
    return out


def predict_file(model_file: str, X: np.ndarray) -> np.ndarray:
    """Action numbers a C4.5 model file gives for the rows of X (Figure 6's held-out set)."""
    from soccerdecide.learn.c45.classifier import C45Classifier

    if len(X) == 0:
        return np.zeros(0, dtype=np.int64)
    return np.asarray(C45Classifier.load(model_file).predict(X), dtype=np.int64) + 1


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
    from soccerdecide.soccer2d.server.match import Match
    from soccerdecide.soccer2d.team.teams import make_team
    from soccerdecide.soccer2d.team.teams.base import BaseTeam

    selector = RecordingSelector(ModelSelector(model_file))
    tree = BaseTeam(TREE_TEAM, action_selector=selector)
    other = make_team(opponent, BASE_TEAM if opponent == "base" else SCHEME_TEAM)
    tree_side = "l" if index % 2 == 0 else "r"
    left, right = (tree, other) if tree_side == "l" else (other, tree)
    result = Match(left, right, seed=seed, rcg=rcg, rcl=rcl, kick_off_wait=kick_off_wait).run(cycles)
    return result, selector, tree_side


def play_test_game(size: int, draw: int, variant: str, index: int, seed: int, cycles: int, model_file: str,
                   logs: str, gz: bool, kick_off_wait: int | None, lanes: bool = False,
                   stem: str = "test") -> dict[str, Any]:
    """One test game of a tree vs the base team; its tree-side situations: scheme vs tree vs online (and
    with `lanes` their `seedb+lanes` candidate columns, for the held-out set)."""
    from soccerdecide.engine.soccer2d import ModelSelector
    from soccerdecide.soccer2d.labels.replay import Replay

    rcg, rcl = _log_paths(Path(logs), f"{stem}_{size}_d{draw}_{variant}_{index:02d}", gz)
    t0 = time.perf_counter()
    result, selector, tree_side = _tree_game(model_file, "base", index, seed, cycles, rcg, rcl, kick_off_wait)
    replay = Replay.open(rcg, find_rcl=False, lazy=True)  # no kicks needed (the .rcl stays unread); shows parsed where kickable
    situations = list(replay.situations(sides=(tree_side,)))
    decisions = scheme_decisions(situations)
    truth = [int(d.action) for d in decisions]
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
            "rules": rule_counts(decisions), "X": X, "rcg": rcg.name, "total_s": time.perf_counter() - t0,
            **({"X_lanes": lane_rows(situations)} if lanes else {})}


def fit_and_score_learner(kind: str, size: int, X: np.ndarray, y: np.ndarray, rows: np.ndarray,
                          X_test: np.ndarray, feature_names: list[str], seed: int, discrete: list[int],
                          cats: dict[int, list[float]]) -> dict[str, Any]:
    """A learner on the drawn rows, its predictions for the test situations (offline agreement)."""
    from soccerdecide.learn.kinds import model_size, quiet_convergence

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
        from soccerdecide.learn.kinds import make_learner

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


@dataclass
class TrainingData:
    """Step 1: the labelled examples, where they came from, and the training games that gave them."""

    dataset: Any  # data.Dataset: 35 attributes + action
    source: str | None  # "examples.csv", or the given examples file
    games: list[dict[str, Any]]  # one row per training game ([] for a given file)
    lanes: np.ndarray | None = None  # the `seedb+lanes` candidate columns per example (None: not computed)
    groups: np.ndarray | None = None  # training game index per example


@dataclass
class LanesTree:
    """The `seedb+lanes` extension: the choice made on training games and its tree (same rows as Table 4's)."""

    choice: dict[str, Any]
    extra: tuple[str, ...]  # the chosen columns after seed B's 35
    fit: dict[str, Any]  # fit_tree's row (sizes, errors, files)
    files: dict[str, str]  # variant -> model file


@dataclass
class TreeFits:
    """Steps 2-3: every training set drawn and its trees (each a model file)."""

    draws: dict[tuple[int, int], np.ndarray]  # (size, draw) -> rows of the training data
    fits: list[dict[str, Any]]  # one row per (size, draw): sizes, errors, files, tree text
    files: dict[tuple[int, int, str], str]  # (size, draw, variant) -> model file


@dataclass
class HeldOut:
    """Steps 4-6 and 8: the test games, Table 4's games, every tree and the other learners on the
    held-out situations (the test games' situations, pooled)."""

    tests: list[dict[str, Any]]  # one row per test game
    matches: list[dict[str, Any]]  # one row per Table 4 game
    learners: list[dict[str, Any]]  # FRBCS / MLP per size
    pool: dict[str, Any]  # "truth": the scheme's labels; "pred": (size, draw, variant) -> predictions
    lanes_tests: list[dict[str, Any]] | None = None  # the extension tree's test games (None: not run)
    lanes_pred: dict[str, np.ndarray] | None = None  # variant -> its predictions on the held-out set


def collect_training_data(cfg: Soccer2dExperimentConfig, given, seeds: dict[str, list[int]], out: Path,
                          logs: Path, bar) -> TrainingData:
    """Step 1: the given examples file, or `cfg.games` training games labelled by the scheme
    (written to out/examples.csv)."""
    from soccerdecide.data import make_provenance
    from soccerdecide.parallel import ordered_map
    from soccerdecide.soccer2d.labels.examples import to_dataset, write_examples

    if given is not None:
        return TrainingData(given, cfg.examples, [])
    task = bar.add_task("training games (scheme vs base)", total=cfg.games)
    calls = [(play_training_game, (i, seeds["train"][i], cfg.cycles, str(logs), cfg.gzip_logs,
                                   cfg.kick_off_wait, cfg.label_sides, cfg.lanes)) for i in range(cfg.games)]
    games: list[dict[str, Any]] = []
    examples = []
    lanes, groups = [], []
    for g in ordered_map(cfg.jobs, calls):
        mine = g.pop("examples")
        examples.extend(mine)
        groups.append(np.full(len(mine), g["index"], dtype=np.int64))
        if "lanes" in g:
            lanes.append(g.pop("lanes"))
        g["examples"] = None
        games.append(g)
        bar.advance(task)
    for g, n in zip(games, _examples_per_game(games, examples), strict=True):
        g["examples"] = n
    prov = make_provenance("soccerdecide soccer2d experiment", cfg.seed, games=cfg.games, cycles=cfg.cycles,
                           labeller="scheme", sides=cfg.label_sides)
    write_examples(examples, out / "examples.csv", prov)
    return TrainingData(to_dataset(examples, prov), "examples.csv", games,
                        np.vstack(lanes) if lanes else None, np.concatenate(groups) if groups else None)


def fit_lanes_tree(cfg: Soccer2dExperimentConfig, data: TrainingData, trees: TreeFits, out: Path, models: Path,
                   bar) -> LanesTree | None:
    """The `seedb+lanes` extension: columns and CF chosen on held-out training games, then its tree on the
    rows of Table 4's faithful tree (the largest size, draw 1)."""
    from soccerdecide.experiments import soccer2d_lanes as ext

    if data.lanes is None or data.groups is None:
        return None
    ds = data.dataset
    task = bar.add_task("seedb+lanes: choice, tree", total=1)
    discrete, cats = tree_categories(ds.schema)
    choice = ext.choose(ds.X, data.lanes, ds.y, data.groups, discrete, cats, cfg.jobs)
    extra = tuple(choice["chosen"]["attributes"])
    largest = cfg.sorted_sizes[-1]
    X = ext.extension_matrix(ds.X, data.lanes, extra)
    f = fit_tree(largest, 0, trees.draws[(largest, 0)], X, ds.y, discrete, cats,
                 ext.feature_names(list(ds.feature_names), extra), str(models), True, cf=choice["chosen"]["cf"],
                 stem="c45lanes")
    bar.advance(task)
    return LanesTree(choice, extra, f, {v: str(out / p) for v, p in f["files"].items()})


def fit_trees(cfg: Soccer2dExperimentConfig, ds, out: Path, models: Path, bar) -> TreeFits:
    """Steps 2-3: `cfg.draws` training sets of each size and a C4.5 tree (pruned and unpruned) on each."""
    from soccerdecide.parallel import ordered_map

    sizes = cfg.sorted_sizes
    largest = sizes[-1]
    X, y = ds.X, ds.y
    feature_names = list(ds.feature_names)
    discrete, cats = tree_categories(ds.schema)
    draws = {(s, d): draw_rows(ds.n_rows, s, d, cfg.seed) for s in sizes for d in range(cfg.draws)}
    task = bar.add_task("C4.5 trees (Tables 1, 2)", total=len(draws))
    calls = [(fit_tree, (s, d, rows, X, y, discrete, cats, feature_names, str(models), s == largest and d == 0))
             for (s, d), rows in draws.items()]
    fits = []
    for f in ordered_map(cfg.jobs, calls):
        fits.append(f)
        bar.advance(task)
    files = {(f["size"], f["draw"], v): str(out / p) for f in fits for v, p in f["files"].items()}
    return TreeFits(draws, fits, files)


def play_test_games(cfg: Soccer2dExperimentConfig, trees: TreeFits, seeds: dict[str, list[int]], logs: Path,
                    bar, lanes_tree: LanesTree | None = None) -> tuple[list[dict[str, Any]], list[dict[str, Any]] | None]:
    """Step 4: the first `cfg.test_draws` draws' trees, pruned and unpruned, against the base team; and the
    `seedb+lanes` tree (both variants) on the same test seeds (logs `testlanes_*`)."""
    from soccerdecide.parallel import ordered_map

    test_keys = [(s, d, v, k) for s in cfg.sorted_sizes for d in range(cfg.test_draws) for v in VARIANTS
                 for k in range(cfg.test_games)]
    want_lanes = lanes_tree is not None
    calls = [(play_test_game, (s, d, v, k, seeds["test"][k], cfg.test_cycles, trees.files[(s, d, v)], str(logs),
                               cfg.gzip_logs, cfg.kick_off_wait, want_lanes)) for s, d, v, k in test_keys]
    if lanes_tree is not None:
        largest = cfg.sorted_sizes[-1]
        calls += [(play_test_game, (largest, 0, v, k, seeds["test"][k], cfg.test_cycles, lanes_tree.files[v],
                                    str(logs), cfg.gzip_logs, cfg.kick_off_wait, False, "testlanes"))
                  for v in VARIANTS for k in range(cfg.test_games)]
    task = bar.add_task("test games (tree vs base)", total=len(calls))
    tests = []
    for g in ordered_map(cfg.jobs, calls):
        tests.append(g)
        bar.advance(task)
    return tests[:len(test_keys)], (tests[len(test_keys):] if want_lanes else None)


def table4_policies(cfg: Soccer2dExperimentConfig, out: Path, lanes: bool) -> dict[str, str]:
    """Table 4's teams and their policies: the largest size's pruned tree (draw 1), the scheme team, and
    with `lanes` the extension's pruned tree (model files by the names `fit_tree` gives them)."""
    largest = cfg.sorted_sizes[-1]
    models = (out / "models").resolve()
    policies = {TREE_TEAM: f"model:{models / f'c45_{largest}_d0_pruned.json'}", SCHEME_TEAM: SCHEME_TEAM}
    if lanes:
        from soccerdecide.experiments.soccer2d_matches import TREE_LANES

        policies[TREE_LANES] = f"model:{models / f'c45lanes_{largest}_d0_pruned.json'}"
    return policies


def table4_calls(cfg: Soccer2dExperimentConfig, seeds: dict[str, list[int]], out: Path, lanes: bool) -> tuple[list, list]:
    """(parallel, serial) calls of every Table 4 game (`soccer2d_matches.game_calls`)."""
    logs = out / "logs"
    return game_calls(cfg.opponents, seeds["match"], cfg.match_cycles, table4_policies(cfg, out, lanes),
                      cfg.kick_off_wait, str(logs) if cfg.match_logs else None, cfg.gzip_logs)


def start_independent_games(cfg: Soccer2dExperimentConfig, seeds: dict[str, list[int]], out: Path, pool) -> dict:
    """Table 4's games that need no tree (the scheme team's), queued at the start of the run as filler work:
    they run whenever the pipeline's stages leave a worker idle. The call's arguments -> its Future."""
    from soccerdecide.parallel import FILLER

    if pool is None:
        return {}
    calls, _ = table4_calls(cfg, seeds, out, cfg.lanes)
    return {args: pool.submit(fn, args, FILLER) for fn, args in calls if not args[-1].policy.startswith("model:")}


def score_held_out(cfg: Soccer2dExperimentConfig, ds, trees: TreeFits, tests: list[dict[str, Any]],
                   seeds: dict[str, list[int]], logs: Path, bar, lanes_tree: LanesTree | None = None,
                   lanes_tests: list[dict[str, Any]] | None = None, started: dict | None = None) -> HeldOut:
    """Steps 5-6 and 8: Table 4's pairings, every tree on the pooled held-out situations, FRBCS and MLP.

    One parallel batch (games, predictions, learners), told apart by position in the batch; the games in
    `started` (`start_independent_games`) were queued earlier and are only collected."""
    from soccerdecide.parallel import ordered_map

    sizes = cfg.sorted_sizes
    largest = sizes[-1]
    X, y = ds.X, ds.y
    feature_names = list(ds.feature_names)
    discrete, cats = tree_categories(ds.schema)
    policies = table4_policies(cfg, logs.parent, lanes_tree is not None)
    best = trees.files[(largest, 0, "pruned")]
    if policies[TREE_TEAM] != f"model:{Path(best).resolve()}" or (
            lanes_tree is not None and policies["tree_lanes"] != f"model:{Path(lanes_tree.files['pruned']).resolve()}"):
        raise AssertionError("Table 4's model files are not the trees fitted")  # pragma: no cover - naming drift
    match_calls, serial_calls = table4_calls(cfg, seeds, logs.parent, lanes_tree is not None)
    started = started or {}  # the same game (the same arguments) is collected, not played again
    to_play = [c for c in match_calls if c[1] not in started]
    X_pool = np.vstack([g["X"] for g in tests]) if tests else np.zeros((0, X.shape[1]))
    pool_keys = [(s, d, v) for s in sizes for d in range(cfg.draws) for v in VARIANTS]
    pool_calls = [(predict_file, (trees.files[key], X_pool)) for key in pool_keys]
    kinds = ("frbcs", "mlp") if cfg.compare else ()
    learner_calls = [(fit_and_score_learner, (kind, s, X, y, trees.draws[(s, 0)], X_pool, feature_names,
                                              derive_seed(cfg.seed, "learner", s), discrete, cats))
                     for kind in kinds for s in sizes]
    lanes_calls = []
    if lanes_tree is not None:
        from soccerdecide.experiments.soccer2d_lanes import extension_matrix

        X_lanes = extension_matrix(X_pool, np.vstack([g["X_lanes"] for g in tests]), lanes_tree.extra) if tests \
            else np.zeros((0, X.shape[1] + len(lanes_tree.extra)))
        lanes_calls = [(predict_file, (lanes_tree.files[v], X_lanes)) for v in VARIANTS]
    task = bar.add_task("Table 4 games, learners", total=len(match_calls) + len(serial_calls)
                        + len(pool_calls) + len(learner_calls) + len(lanes_calls))
    batch = []
    for r in ordered_map(cfg.jobs, to_play + pool_calls + learner_calls + lanes_calls):
        batch.append(r)
        bar.advance(task)
    played = iter(batch[:len(to_play)])
    matches = []
    for _, args in match_calls:
        matches.append(started[args].result() if args in started else next(played))
        if args in started:
            bar.advance(task)
    batch = matches + batch[len(to_play):]
    n_matches, n_pool, n_learners = len(match_calls), len(pool_calls), len(learner_calls)
    pool_preds = batch[n_matches:n_matches + n_pool]
    learners = batch[n_matches + n_pool:n_matches + n_pool + n_learners]
    lanes_pred = dict(zip(VARIANTS, batch[n_matches + n_pool + n_learners:], strict=True)) if lanes_calls else None
    # runners that must not run in parallel (a real server): one game at a time, each kept on disk as it
    # ends, and a re-run into the same folder skips the games already there (`soccer2d_played`)
    from soccerdecide.experiments.soccer2d_played import PLAYED_FILE, PlayedGames, play_resumable

    store = PlayedGames(logs.parent / PLAYED_FILE) if serial_calls else None
    skipped: list[dict[str, Any]] = []
    for r in play_resumable(serial_calls, store, skipped.append) if store is not None else ():
        matches.append(r)
        bar.advance(task)
    if skipped:
        bar.console.print(f"Table 4: {len(skipped)} of {len(serial_calls)} serial games already played "
                          f"({store.path}), not played again")
    pool = {"truth": np.array([r["scheme"] for g in tests for r in g["rows"]], dtype=np.int64),
            "pred": dict(zip(pool_keys, pool_preds, strict=True))}
    return HeldOut(tests, matches, learners, pool, lanes_tests, lanes_pred)


def write_outputs(cfg: Soccer2dExperimentConfig, out: Path, data: TrainingData, trees: TreeFits, held: HeldOut,
                  seeds: dict[str, list[int]], timings: dict[str, float], t_start: float,
                  lanes_tree: LanesTree | None = None) -> Soccer2dExperimentResult:
    """Steps 7 and 9: results, CSVs, tree.txt, the PNGs, report.md and results.json."""
    t = time.perf_counter()
    sizes = cfg.sorted_sizes
    largest = sizes[-1]
    results = _results(cfg, data.dataset, data.source, data.games, sizes, trees.draws, trees.fits, held.tests,
                       held.matches, held.learners, held.pool, seeds)
    if "seedb+lanes" in cfg.attributes:
        results["extensions"] = {"seedb+lanes": _lanes_results(cfg, data.dataset, trees, held, lanes_tree)}
        if lanes_tree is not None:
            with atomic_write(out / "tree_lanes.txt") as fh:
                fh.write("Decision Tree:\n\n" + lanes_tree.fit["tree_text"])
    _write_csvs(out, results, trees.fits, held.tests, held.matches)
    tree_text = next(f["tree_text"] for f in trees.fits if f["size"] == largest and f["draw"] == 0)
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


def run_experiment(cfg: Soccer2dExperimentConfig, out: str | Path, *, console=None,
                   show_progress: bool = True) -> Soccer2dExperimentResult:
    """Run seed B's evaluation into folder `out` (see the module docstring): the phases in order."""
    from rich.console import Console

    from soccerdecide.soccer2d.labels.examples import read_examples_dataset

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
    largest = cfg.sorted_sizes[-1]
    seeds = game_seeds(cfg)
    from soccerdecide.parallel import use_pool

    # one pool of workers for every stage; Table 4's games that need no tree are queued first, as filler
    with _progress(console, show_progress) as bar, use_pool(cfg.jobs) as pool:
        started = start_independent_games(cfg, seeds, out, pool)
        t = time.perf_counter()
        data = collect_training_data(cfg, given, seeds, out, logs, bar)
        timings["data"] = time.perf_counter() - t
        if data.dataset.n_rows < largest:
            raise _too_few(data.dataset.n_rows, largest, cfg, str(cfg.examples))
        t = time.perf_counter()
        trees = fit_trees(cfg, data.dataset, out, models, bar)
        timings["trees"] = time.perf_counter() - t
        lanes_tree = None
        if cfg.lanes:
            t = time.perf_counter()
            lanes_tree = fit_lanes_tree(cfg, data, trees, out, models, bar)
            timings["lanes_tree"] = time.perf_counter() - t
        t = time.perf_counter()
        tests, lanes_tests = play_test_games(cfg, trees, seeds, logs, bar, lanes_tree)
        timings["test_games"] = time.perf_counter() - t
        t = time.perf_counter()
        held = score_held_out(cfg, data.dataset, trees, tests, seeds, logs, bar, lanes_tree, lanes_tests, started)
        timings["table4_and_learners"] = time.perf_counter() - t
    timings["task_s"] = task_seconds(data, trees, held)
    return write_outputs(cfg, out, data, trees, held, seeds, timings, t_start, lanes_tree)


def task_seconds(data: TrainingData, trees: TreeFits, held: HeldOut) -> dict[str, Any]:
    """The profile of a run: summed wall seconds of each kind of task (in its worker), beside the stages'
    wall times (with --jobs N, up to N tasks run at once, so a stage's wall time is about its tasks' sum / N)."""
    def total(rows, key="total_s") -> float:
        return float(sum(r.get(key, 0.0) for r in rows))

    table4: dict[str, float] = {}
    table4_cpu: dict[str, float] = {}
    for m in held.matches:
        key = f"{m['team']} vs {m['opponent']}"
        table4[key] = table4.get(key, 0.0) + m["total_s"]
        table4_cpu[key] = table4_cpu.get(key, 0.0) + m.get("cpu_s", 0.0)
    return {"training_games": total(data.games), "training_games_play": total(data.games, "game_s"),
            "trees": total(trees.fits, "fit_s"), "test_games": total(held.tests),
            "lanes_test_games": total(held.lanes_tests or []), "table4_games": table4,
            "table4_games_cpu": table4_cpu,
            "learners": {k: total([r for r in held.learners if r["kind"] == k], "fit_s")
                         for k in sorted({r["kind"] for r in held.learners})}}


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


def _counts(actions: Sequence[int]) -> list[int]:
    """Situations per action 1..15 (index 0 = action 1)."""
    a = np.asarray(actions, dtype=np.int64)
    return np.bincount(a, minlength=N_ACTIONS + 1)[1:].astype(int).tolist() if a.size else [0] * N_ACTIONS


def _merge_rules(parts: Sequence[dict[str, int]]) -> dict[str, int]:
    total: dict[str, int] = {}
    for part in parts:
        for rule, n in part.items():
            total[rule] = total.get(rule, 0) + n
    return dict(sorted(total.items(), key=lambda kv: (-kv[1], kv[0])))


def scored(truth: Sequence[int], pred: Sequence[int], y_train: Sequence[int], seed: int) -> dict[str, Any]:
    """A classifier's scores on `truth` and the two chance baselines' (fitted on the action numbers `y_train`)."""
    out = scores(truth, pred, ACTION_NUMBERS)
    out["baselines"] = {name: {**headline(b), "per_class": b["per_class"]}
                        for name, b in baseline_scores(y_train, truth, ACTION_NUMBERS, seed).items()} if len(truth) else {}
    return out


def teacher_of(ds) -> str | None:
    """Our team that labelled the examples (the scheme team for scheme labels), or None."""
    labellers = sorted(set(ds.meta["labeller"].tolist())) if "labeller" in ds.meta else []
    return TEACHER_TEAMS.get(labellers[0]) if len(labellers) == 1 else None


def _table3(cfg, sizes, draws, y, tests) -> list[dict[str, Any]]:
    table3 = []
    for c, s in enumerate(sizes, start=1):
        row: dict[str, Any] = {"category": c, "size": s}
        y_train = np.concatenate([y[draws[(s, d)]] for d in range(cfg.test_draws)]) + 1
        for v in VARIANTS:
            gs = [g for g in tests if g["size"] == s and g["variant"] == v]
            rows = [r for g in gs for r in g["rows"]]
            cl = scored([r["scheme"] for r in rows], [r["tree"] for r in rows], y_train,
                        derive_seed(cfg.seed, "baseline", s))
            matched = [r for r in rows if r["online"]]
            cl["online_matched"] = len(matched)
            cl["online_agree"] = sum(r["online"] == r["tree"] for r in matched)
            cl["online_decisions"] = sum(g["online_decisions"] for g in gs)
            last = {(g["game"], g["draw"]): g["cycles"] for g in gs}
            cl["online_unmatched_last_cycle"] = sum(not r["online"] and r["cycle"] == last[(r["game"], r["draw"])]
                                                    for r in rows)
            cl["per_draw"] = []
            for d in range(cfg.test_draws):
                mine = [r for g in gs if g["draw"] == d for r in g["rows"]]
                cl["per_draw"].append(headline(scores([r["scheme"] for r in mine], [r["tree"] for r in mine],
                                                      ACTION_NUMBERS)))
            cl["games"] = [{"game": g["game"], "draw": g["draw"], "tree_side": g["tree_side"], "score": g["score"],
                            "situations": len(g["rows"]), "agent_errors": g["agent_errors"]} for g in gs]
            row[v] = cl
        table3.append(row)
    return table3


def _figure6(cfg, sizes, draws, y, fits, pool) -> dict[str, Any]:
    """Every draw's trees and the baselines on the held-out set: per size and variant, mean ± sd over draws."""
    truth = pool["truth"]
    curve = []
    for s in sizes:
        entry: dict[str, Any] = {"size": s}
        for v in VARIANTS:
            per = [headline(scores(truth, pool["pred"][(s, d, v)], ACTION_NUMBERS)) for d in range(cfg.draws)]
            entry[v] = {"per_draw": per, **{k: mean_sd([p[k] for p in per]) for k in per[0]}}
        base = [baseline_scores(y[draws[(s, d)]] + 1, truth, ACTION_NUMBERS, derive_seed(cfg.seed, "baseline", s, d))
                for d in range(cfg.draws)] if truth.size else []
        entry["baselines"] = {}
        for name in base[0] if base else {}:
            per_base = [headline(b[name]) for b in base]
            entry["baselines"][name] = {"per_draw": per_base, **{k: mean_sd([p[k] for p in per_base]) for k in per_base[0]}}
        curve.append(entry)
    largest = sizes[-1]
    detail = {v: scores(truth, pool["pred"][(largest, 0, v)], ACTION_NUMBERS) for v in VARIANTS}
    return {"situations": int(truth.size), "games": None, "curve": curve, "largest_draw1": detail}


def _comparison(cfg, sizes, draws, y, fits, learners, pool) -> dict[str, Any]:
    """FRBCS and MLP (draw 1 of each size) beside the pruned C4.5 tree of the same draw, on the held-out set."""
    truth = pool["truth"]
    comparison: dict[str, list[dict[str, Any]]] = {}
    if not cfg.compare:
        return comparison
    fit0 = {f["size"]: f for f in fits if f["draw"] == 0}
    comparison["c45"] = [{"size": s, "model_size": fit0[s]["pruned_size"], "train_acc": 1.0 - fit0[s]["pruned_error"],
                          **headline(scores(truth, pool["pred"][(s, 0, "pruned")], ACTION_NUMBERS))} for s in sizes]
    for kind in ("frbcs", "mlp"):
        ls = [r for r in learners if r["kind"] == kind]
        if ls:
            comparison[kind] = [{"size": r["size"], "model_size": r["model_size"], "train_acc": r["train_acc"],
                                 **headline(scores(truth, r["pred"], ACTION_NUMBERS))} for r in ls]
    return comparison


def _lanes_results(cfg, ds, trees: TreeFits, held: HeldOut, lanes_tree: LanesTree | None) -> dict[str, Any]:
    """The `seedb+lanes` extension's own rows: its choice, its tree, Table 3 and the held-out set beside the
    faithful tree of the same rows (Table 4's rows are in `table4`, team `tree_lanes`)."""
    from dataclasses import replace

    from soccerdecide.experiments.soccer2d_matches import TREE_LANES

    if lanes_tree is None:
        return {"ran": False, "why": "its columns are computed from the training games' replays, and a given "
                                     "examples file (--examples) has none"}
    sizes = cfg.sorted_sizes
    largest = sizes[-1]
    row = _table3(replace(cfg, test_draws=1), [largest], trees.draws, ds.y, held.lanes_tests or [])[0]
    row["category"] = len(sizes)
    truth = held.pool["truth"]
    heldout = {v: {"lanes": scores(truth, held.lanes_pred[v], ACTION_NUMBERS),
                   "seedb": headline(scores(truth, held.pool["pred"][(largest, 0, v)], ACTION_NUMBERS))}
               for v in VARIANTS} if held.lanes_pred is not None else {}
    f = lanes_tree.fit
    return {"ran": True, "team": TREE_LANES, "choice": lanes_tree.choice, "attributes": list(lanes_tree.extra),
            "tree": {"size": largest, "draw": 0, "cf": lanes_tree.choice["chosen"]["cf"],
                     **{k: f[k] for k in ("unpruned_size", "unpruned_errors", "unpruned_error", "pruned_size",
                                          "pruned_errors", "pruned_error")},
                     "files": f["files"], "text": "tree_lanes.txt"},
            "table3": row, "heldout": heldout}


def _results(cfg, ds, source, training_games, sizes, draws, fits, tests, matches, learners, pool, seeds):
    from soccerdecide import __version__
    from soccerdecide.experiments.soccer2d_matches import summarise
    from soccerdecide.soccer2d.team.actions import ACTION_NAMES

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
    teacher = teacher_of(ds)
    figure6 = _figure6(cfg, sizes, draws, y, fits, pool)
    figure6["games"] = len(tests)
    train_seeds = set(seeds["train"])
    largest = sizes[-1]
    return {
        "config": {**asdict(cfg), "sizes": list(cfg.sizes), "opponents": list(cfg.opponents)},
        "version": __version__,
        "action_names": list(ACTION_NAMES),
        "data": {"source": str(source), "examples": int(ds.n_rows), "class_counts": _distribution(y),
                 "labellers": sorted(set(ds.meta["labeller"].tolist())) if "labeller" in ds.meta else [],
                 "logs": int(np.unique(ds.meta["log"]).size) if "log" in ds.meta else 0},
        "labels": {"training": {"counts": _distribution(y),
                                "rules": _merge_rules([g["rules"] for g in training_games])},
                   "test": {"counts": _counts(pool["truth"]), "rules": _merge_rules([g["rules"] for g in tests])}},
        "seeds": {**seeds, "disjoint": not (train_seeds & (set(seeds["test"]) | set(seeds["match"])))},
        "training_games": [{k: v for k, v in g.items() if not k.endswith("_s")} for g in training_games],
        "sizes": sizes,
        "table1": table1,
        "table2": table2,
        "table3": _table3(cfg, sizes, draws, y, tests),
        "figure6": figure6,
        "table4": {"games": [{k: v for k, v in m.items() if not k.endswith("_s")} for m in matches],
                   "full_size": cfg.full_size_games, **summarise(cfg.opponents, matches, teacher)},
        "comparison": _comparison(cfg, sizes, draws, y, fits, learners, pool),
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
    t3 = [{"category": r["category"], "size": r["size"], "variant": v, "situations": r[v]["situations"],
           "accuracy": r[v]["accuracy"], "balanced_accuracy": r[v]["balanced_accuracy"], "macro_f1": r[v]["macro_f1"],
           **{f"{b}_{k}": r[v]["baselines"][b][k] for b in r[v]["baselines"]
              for k in ("accuracy", "balanced_accuracy", "macro_f1")}}
          for r in results["table3"] for v in VARIANTS]
    t3_head = ["category", "size", "variant", "situations", "accuracy", "balanced_accuracy", "macro_f1",
               *[f"{b}_{k}" for b in ("majority", "prior") for k in ("accuracy", "balanced_accuracy", "macro_f1")]]
    _write_csv(out / "table3_scores.csv", t3_head, t3)
    f6 = [{"size": e["size"], "variant": v, "draw": d, **p} for e in results["figure6"]["curve"] for v in VARIANTS
          for d, p in enumerate(e[v]["per_draw"])]
    _write_csv(out / "figure6_heldout.csv", ["size", "variant", "draw", "accuracy", "balanced_accuracy", "macro_f1"],
               f6)
    t4 = [{"opponent": m["opponent"], "team": m["team"], "game": m["game"], "seed": m["seed"], "side": m["side"],
           "runner": m["runner"], "goals_for": m["score"][0], "goals_against": m["score"][1],
           "goal_difference": m["score"][0] - m["score"][1], "cycles": m["cycles"]} for m in matches]
    _write_csv(out / "table4_games.csv", ["opponent", "team", "game", "seed", "side", "runner", "goals_for",
                                          "goals_against", "goal_difference", "cycles"], t4)
