"""Why seed B's tree team is worse than its teacher (issue 19), on training and *validation* games only.

    python benchmarks/diagnose_seedb_teacher.py OUT [GAMES [CYCLES [VALIDATION_SEEDS]]]
    python benchmarks/diagnose_seedb_teacher.py /tmp/diag 2 6000 2

1. GAMES training games exactly as the experiment plays them (`play_training_game`, the training seeds of
   `--seed 0`, both teams labelled): the label mix of the scheme team's and of the base team's ball holders.
2. Two pruned C4.5 trees of the same size (the number of the scheme team's situations): one from the
   scheme team's situations only (`--label-sides scheme`), one drawn from both teams' (the default).
3. Each tree's team plays the scheme team and the base team on VALIDATION_SEEDS seeds of a phase of
   their own (`SeedSequence([0, 7, k])`: never a training, test or Table 4 seed); its online choices are
   scored against the scheme's labels of the same situations (accuracy, balanced accuracy, recall per
   action, the most frequent confusions).
4. With two or more games: a tree learned on one training game scored on the next one's scheme-team
   situations (whole games held out), per action and per scheme rule: what the tree cannot learn even
   without any shift in situations; and the same with 8 raw quantities behind the scheme's tests added
   to the 35 attributes (`extra_quantities`: the three nearest visible team-mates' distance to *their*
   nearest opponent and how far ahead of me they are, the opponents within 20 m and 20 deg of the
   direction to the goal, the opponents within 6 m): whether the missed rules become learnable.

Not a benchmark (not run by `make bench`); docs/experiment2d.md ("Why the tree team is worse than its
teacher") has its output. Writes OUT/diagnosis.json.
"""

from __future__ import annotations

import collections
import json
import sys
import time
from pathlib import Path

import numpy as np
from sklearn.metrics import balanced_accuracy_score

from soccerdecide.engine.soccer2d import ModelSelector  # noqa: F401 (registers the model team)
from soccerdecide.experiments import soccer2d_experiment as E
from soccerdecide.learn.c45.classifier import C45Classifier
from soccerdecide.soccer2d.labels.examples import to_dataset
from soccerdecide.soccer2d.labels.replay import Replay
from soccerdecide.soccer2d.team.actions import ACTION_NAMES

VALIDATION_PHASE = 7  # not one of soccer2d_experiment.PHASES
EXTRA_NAMES = ("Mate1Freedom", "Mate2Freedom", "Mate3Freedom", "Mate1Ahead", "Mate2Ahead", "Mate3Ahead",
               "OpponentsTowardGoal", "OpponentsWithin6m")


def extra_quantities(ego) -> list[float]:
    """8 raw quantities behind the scheme's tests (not seed B's attributes): see the module docstring."""
    from soccerdecide.soccer2d.team import tactics as T

    mates = ego.mates.pos[:3]
    free = [min(T.nearest_opponent_distance(ego, float(x), float(y)), 50.0) for x, y in mates]
    ahead = [float(x) - ego.x for x, _ in mates]
    pad = [float("nan")] * (3 - len(mates))
    opp = ego.opponents.pos
    if len(opp):
        rel = opp - (ego.x, ego.y)
        d = np.hypot(rel[:, 0], rel[:, 1])
        off = np.abs((np.degrees(np.arctan2(rel[:, 1], rel[:, 0])) - T.direction_to_goal(ego) + 180.0) % 360.0 - 180.0)
        toward, near = float(((d <= 20.0) & (off <= 20.0)).sum()), float((d <= 6.0).sum())
    else:
        toward = near = 0.0
    return free + pad + ahead + pad + [toward, near]


def validation_seeds(n: int, master: int = 0) -> list[int]:
    return [int(np.random.SeedSequence([master, VALIDATION_PHASE, k]).generate_state(1, dtype=np.uint32)[0] % 2 ** 31)
            for k in range(n)]


def share(actions) -> dict[str, float]:
    c = collections.Counter(ACTION_NAMES[int(a) - 1] for a in actions)
    n = sum(c.values()) or 1
    return {k: round(v / n, 3) for k, v in c.most_common()}


def fit(examples, path: Path) -> str:
    ds = to_dataset(examples, None)
    discrete, cats = E.tree_categories(ds.schema)
    f = E.fit_tree(len(examples), 0, np.arange(len(examples)), ds.X, ds.y, discrete, cats, list(ds.feature_names),
                   str(path.parent), False)
    produced = path.parent / Path(f["files"]["pruned"]).name
    produced.replace(path)
    return str(path.resolve())


def scored_games(model: str, opponent: str, seeds: list[int], cycles: int, logs: Path, name: str) -> dict:
    truth_all, chosen_all, goals = [], [], []
    for k, seed in enumerate(seeds):
        rcg, rcl = logs / f"val_{name}_{opponent}_{k}.rcg.gz", logs / f"val_{name}_{opponent}_{k}.rcl.gz"
        result, selector, side = E._tree_game(model, opponent, k, seed, cycles, rcg, rcl, None)
        situations = list(Replay.open(rcg, find_rcl=False, lazy=True).situations(sides=(side,)))
        truth = [int(d.action) for d in E.scheme_decisions(situations)]
        online = [selector.chosen.get((s.time, s.unum), 0) for s in situations]
        truth_all += [t for t, o in zip(truth, online, strict=True) if o]
        chosen_all += [o for o in online if o]
        goals.append(list(result.score if side == "l" else result.score[::-1]))
    t, c = np.array(truth_all), np.array(chosen_all)
    return {"goals": goals, "situations": int(t.size), "accuracy": float((t == c).mean()),
            "balanced_accuracy": float(balanced_accuracy_score(t, c)), "truth": share(t), "chosen": share(c),
            "recall": {ACTION_NAMES[a - 1]: [int(((t == a) & (c == a)).sum()), int((t == a).sum())] for a in sorted(set(t))},
            "confusions": [[ACTION_NAMES[a - 1], ACTION_NAMES[b - 1], n] for (a, b), n in
                           collections.Counter((int(a), int(b)) for a, b in zip(t, c, strict=True) if a != b).most_common(8)]}


def held_out_game(games, rules_of, extras_of, with_extras: bool) -> dict:
    out = {}
    for i in range(len(games)):
        train, test = games[i], games[(i + 1) % len(games)]
        keep = [e.side == test["scheme_side"] for e in test["examples"]]
        mine = [(e, r) for e, r, k in zip(test["examples"], rules_of[test["rcg"]], keep, strict=True) if k]
        ds, dt = to_dataset(train["examples"], None), to_dataset([e for e, _ in mine], None)
        discrete, cats = E.tree_categories(ds.schema)
        cats = {j: sorted(set(v) | set(np.unique(ds.X[:, j][~np.isnan(ds.X[:, j])]).tolist())) for j, v in cats.items()}
        X_train, X_test = ds.X, dt.X
        if with_extras:
            X_train = np.hstack([X_train, extras_of[train["rcg"]]])
            X_test = np.hstack([X_test, extras_of[test["rcg"]][np.array(keep)]])
        tree = C45Classifier(discrete_features=discrete, categories=cats, classes=list(range(15))).fit(X_train, ds.y)
        pred, truth = tree.predict(X_test, tree="pruned"), dt.y
        by_rule = collections.defaultdict(lambda: [0, 0])
        for (_, rule), p, t in zip(mine, pred, truth, strict=True):
            by_rule[rule][0] += int(p == t)
            by_rule[rule][1] += 1
        out[f"{train['rcg']} -> {test['rcg']}"] = {
            "train": len(train["examples"]), "test": len(mine), "accuracy": float((pred == truth).mean()),
            "majority_share": float(np.bincount(truth).max() / len(truth)),
            "rules": {r: v for r, v in sorted(by_rule.items(), key=lambda kv: -kv[1][1])}}
    return out


def main(argv: list[str]) -> int:
    out = Path(argv[0])
    n_games, cycles, n_val = (int(v) for v in (argv[1:] + ["2", "6000", "2"][len(argv) - 1:])[:3])
    logs, models = out / "logs", out / "models"
    for folder in (out, logs, models):
        folder.mkdir(parents=True, exist_ok=True)
    t0 = time.time()
    seeds = [E.derive_seed(0, "train", i) for i in range(n_games)]
    games = [E.play_training_game(i, seeds[i], cycles, str(logs), True, None, "both") for i in range(n_games)]
    rules_of, extras_of = {}, {}
    for g in games:  # the rule behind every label (the training task keeps only the counts), the extras
        situations = list(Replay.open(logs / g["rcg"], find_rcl=False, lazy=True).situations())
        rules_of[g["rcg"]] = [d.rule for d in E.scheme_decisions(situations)]
        extras_of[g["rcg"]] = np.array([extra_quantities(s.ego) for s in situations], dtype=np.float64)
    ours = [e for g in games for e in g["examples"] if e.side == g["scheme_side"]]
    theirs = [e for g in games for e in g["examples"] if e.side != g["scheme_side"]]
    res: dict = {"labels": {"scheme_team": {"n": len(ours), "share": share(e.action for e in ours)},
                            "base_team": {"n": len(theirs), "share": share(e.action for e in theirs)}}}
    both = [e for g in games for e in g["examples"]]
    drawn = np.sort(np.random.default_rng(12345).choice(len(both), len(ours), replace=False))
    trees = {"both": fit([both[i] for i in drawn], models / "both.json"),
             "scheme": fit(ours, models / "scheme.json")}
    vs = validation_seeds(n_val)
    res["validation"] = {f"{name} vs {opp}": scored_games(path, opp, vs, cycles, logs, name)
                         for name, path in trees.items() for opp in ("scheme", "base")}
    if n_games >= 2:
        res["held_out_game"] = held_out_game(games, rules_of, extras_of, False)
        res["held_out_game_with_extras"] = held_out_game(games, rules_of, extras_of, True)
    res["seconds"] = time.time() - t0
    (out / "diagnosis.json").write_text(json.dumps(res, indent=1) + "\n")
    print(json.dumps(res, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
