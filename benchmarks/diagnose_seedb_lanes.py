"""The `seedb+lanes` extension at full size, from a finished seedb run's folder (no training or test game replayed).

    python benchmarks/diagnose_seedb_lanes.py RUN OUT [H2H_GAMES]
    python benchmarks/diagnose_seedb_lanes.py /tmp/full2d /tmp/lanes 20

RUN is the output folder of a default `soccerdecide soccer2d experiment` (its `examples.csv`, `logs/train_*`,
`logs/test_*`, `models/`, `results.json`) of the same code's games. This script does what the experiment's
extension does, from those files:

1. replays the training logs (the same sides, the same order as `examples.csv`, checked) and computes every
   situation's `seedb+lanes` candidate columns from the replayed egocentric view;
2. chooses the columns and the CF on held-out training games (`soccer2d_lanes.choose`, whole games);
3. fits the extension tree on the rows of Table 4's faithful tree (the largest size, draw 1);
4. scores it and the faithful tree (RUN's model file) on Figure 6's held-out set (the tree-side situations
   of RUN's test games, replayed, labelled by the scheme): accuracy, balanced accuracy, macro-F1, recall
   per action;
5. with H2H_GAMES > 0: the extension team against the scheme team on the first H2H_GAMES of RUN's Table 4
   seeds and sides (one game at a time), paired seed by seed with RUN's faithful tree-vs-scheme games.

Not a benchmark (not run by `make bench`); docs/experiment2d.md ("Extension beyond seed B") has its
output. Writes OUT/lanes.json and the model files in OUT/models/.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np

from soccerdecide.engine.soccer2d import ModelSelector  # noqa: F401 (registers the model team)
from soccerdecide.experiments import gamestats
from soccerdecide.experiments import soccer2d_experiment as E
from soccerdecide.experiments import soccer2d_lanes as L
from soccerdecide.experiments.classmetrics import headline, scores
from soccerdecide.experiments.soccer2d_matches import GameSpec, embedded_game
from soccerdecide.soccer2d.labels.examples import read_examples_dataset
from soccerdecide.soccer2d.labels.replay import Replay


def training_lanes(run: Path, res: dict, ds) -> tuple[np.ndarray, np.ndarray]:
    lanes, groups, logs = [], [], []
    for g in res["training_games"]:
        replay = Replay.open(run / "logs" / g["rcg"], find_rcl=False, lazy=True)
        situations = list(replay.situations(sides=("l", "r")))
        lanes.append(E.lane_rows(situations))
        groups.append(np.full(len(situations), g["index"]))
        logs += [g["rcg"]] * len(situations)
    if "log" in ds.meta and list(ds.meta["log"]) != logs:
        raise SystemExit("the replayed situations do not line up with examples.csv")
    return np.vstack(lanes), np.concatenate(groups)


def held_out(run: Path, res: dict, files: dict[str, str]) -> dict:
    largest = res["sizes"][-1]
    truth, preds = [], {name: [] for name in files}
    for log in sorted((run / "logs").glob("test_*_d0_*_00.rcg*")):
        side = "l"  # test game 0: the tree team plays left (index 0)
        replay = Replay.open(log, find_rcl=False, lazy=True)
        situations = list(replay.situations(sides=(side,)))
        truth += [int(d.action) for d in E.scheme_decisions(situations)]
        for name, f in files.items():
            sel = ModelSelector(f)
            preds[name] += [sel(s.attributes, s.ego) for s in situations]
    t = np.array(truth)
    out = {"situations": int(t.size), "largest": largest}
    for name, p in preds.items():
        sc = scores(t, np.array(p), E.ACTION_NUMBERS)
        out[name] = {**headline(sc), "recall": {res["action_names"][int(a) - 1]: round(v["recall"], 3)
                                                for a, v in sc["per_class"].items() if v["support"]}}
    return out


def main(argv: list[str]) -> int:
    run, out = Path(argv[0]), Path(argv[1])
    h2h = int(argv[2]) if len(argv) > 2 else 0
    (out / "models").mkdir(parents=True, exist_ok=True)
    t0 = time.time()
    res = json.loads((run / "results.json").read_text())
    ds = read_examples_dataset(run / "examples.csv")
    lanes, groups = training_lanes(run, res, ds)
    discrete, cats = E.tree_categories(ds.schema)
    choice = L.choose(ds.X, lanes, ds.y, groups, discrete, cats, 1)
    # the faithful 35 scored the same way, for reference (not a candidate)
    reference = L.score_candidate((), 0.25, ds.X, np.zeros((len(ds.y), 12)), ds.y, L.folds_of(groups), discrete, cats)
    extra = tuple(choice["chosen"]["attributes"])
    largest = res["sizes"][-1]
    rows = E.draw_rows(ds.n_rows, largest, 0, res["config"]["seed"])
    f = E.fit_tree(largest, 0, rows, L.extension_matrix(ds.X, lanes, extra), ds.y, discrete, cats,
                   [*ds.feature_names, *extra], str(out / "models"), False, cf=choice["chosen"]["cf"], stem="c45lanes")
    lanes_files = {v: str(out / p) for v, p in f["files"].items()}
    files = {"seedb_pruned": str(run / f"models/c45_{largest}_d0_pruned.json"),
             "seedb_unpruned": str(run / f"models/c45_{largest}_d0_unpruned.json"),
             "lanes_pruned": lanes_files["pruned"], "lanes_unpruned": lanes_files["unpruned"]}
    report = {"choice": choice, "reference_seedb": {k: v for k, v in reference.items() if k != "fit_s"},
              "tree": {k: f[k] for k in ("unpruned_size", "pruned_size", "unpruned_error", "pruned_error")},
              "heldout": held_out(run, res, files), "seconds_offline": time.time() - t0}
    (out / "lanes.json").write_text(json.dumps(report, indent=1) + "\n")
    print(json.dumps(report, indent=1), flush=True)
    if h2h:
        faithful = sorted((g for g in res["table4"]["games"] if g["pairing"] == "scheme" and g["team"] == "tree"),
                          key=lambda g: g["game"])[:h2h]
        games = []
        for g in faithful:
            spec = GameSpec("tree_lanes", f"model:{Path(lanes_files['pruned']).resolve()}", "scheme", g["seed"],
                            res["config"]["match_cycles"], g["side"])
            r = embedded_game(spec)
            games.append({"game": g["game"], "seed": g["seed"], "side": g["side"], "lanes": r["score"],
                          "tree": g["score"], "agent_errors": r["agent_errors"]})
            report["head_to_head"] = {"games": games,
                                      "lanes_vs_scheme": gamestats.team_summary([x["lanes"] for x in games]),
                                      "tree_vs_scheme": gamestats.team_summary([x["tree"] for x in games]),
                                      "lanes_minus_tree": gamestats.paired_comparison([x["lanes"] for x in games],
                                                                                      [x["tree"] for x in games])}
            report["seconds"] = time.time() - t0
            (out / "lanes.json").write_text(json.dumps(report, indent=1, default=float) + "\n")  # per game: kept on a crash
            print(g["game"], g["seed"], g["side"], "lanes", r["score"], "tree", g["score"], flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
