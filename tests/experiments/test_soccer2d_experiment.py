"""The reduced 2D experiment end to end: the report's structure (Tables 1-4, Figure 4, Figure 6, the
FRBCS and MLP rows), its numbers against recounts from the files it wrote (scikit-learn's metrics on
the situations file, the held-out set re-predicted from the model files, Table 4 from the games),
and the same numbers for --jobs 1 and --jobs 2."""

import csv
import json
import re

import numpy as np
import pytest

from soccerdecide.experiments.results_json import jsonable
from soccerdecide.experiments.soccer2d_experiment import Soccer2dExperimentConfig, draw_rows, run_experiment
from soccerdecide.learn.c45.classifier import C45Classifier
from soccerdecide.soccer2d.labels.examples import read_examples_dataset
from soccerdecide.soccer2d.team.attributes import ATTRIBUTE_NAMES

LABELS = [str(a) for a in range(1, 16)]
LEAF = re.compile(r": (\d+) \((\d+\.\d)(/(\d+\.\d))?\)$")


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    a = tmp_path_factory.mktemp("serial")
    b = tmp_path_factory.mktemp("parallel")
    ra = run_experiment(Soccer2dExperimentConfig.reduced(jobs=1), a, show_progress=False)
    rb = run_experiment(Soccer2dExperimentConfig.reduced(jobs=2), b, show_progress=False)
    return ra, rb


def _without_times(results: dict) -> dict:
    r = jsonable(results)  # NaN -> None, so two runs compare equal
    r.pop("timings_s")
    r["config"].pop("jobs")
    return r


def _report_body(text: str) -> str:
    return text.split("## Run")[0]


def _situations(res) -> list[dict]:
    """Every test situation the run wrote (table3_test_situations.csv)."""
    with open(res.out / "table3_test_situations.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert rows
    return rows


@pytest.mark.slow
def test_report_has_the_four_tables_the_figures_the_tree_and_the_other_learners(runs):
    res, _ = runs
    text = res.report.read_text()
    for heading in ("## Training data", "## The labels: what each labelled set holds", "## Table 1: training sets",
                    "## Table 2: error rates on the training set",
                    "## Table 3: classification of the test games' situations",
                    "## Figure 6: learning curve over the draws", "## Table 4: games that decide something",
                    "## Figure 4: the learned tree", "## FRBCS and MLP on the same examples", "## Run"):
        assert heading in text
    for row in ("| Set size | 150 | 300 |", "| Cat. | Set size | Before pruning: tree size |",
                "| FRBCS (seed A's learner) |", "| MLP (2 layers) |", "| C4.5 (pruned) |", "| Majority baseline |",
                "| Prior-random baseline |", "| AllemaniACs : UvaTrilearn | 0 : 9 |", "| 1 | scheme | base |",
                "| base | tree (C4.5) | 3 |", "| scheme | tree (C4.5) | 3 |",
                "| Action | Training examples | (%) | Test situations (scheme's labels) | (%) |"):
        assert row in text
    assert "| base | scheme (the teacher) |" not in text  # the teacher plays its tree head to head, not base
    # a reduced run says that its Table 4 decides nothing
    assert "**Reduced run:** 3 game(s) per pairing, fewer than the 20 of a full-size run" in text
    assert "The learned team's goal, not worse than the teacher that labelled it (scheme):" in text
    assert "(A reduced run: too few games for this to mean much.)" in text
    assert "macro avg" in text  # scikit-learn's classification report
    for image in ("learning_curve.png", "confusion_matrix.png", "class_distribution.png"):
        assert f"]({image})" in text
        assert (res.out / image).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "**Note:** the training examples were labelled by" not in text  # scheme labels, scheme truth
    for name in ("examples.csv", "examples.schema.json", "tree.txt", "table1_training_sets.csv", "table2_trees.csv",
                 "table3_test_situations.csv", "table3_scores.csv", "figure6_heldout.csv", "table4_games.csv",
                 "results.json", "logs/train_000.rcg.gz", "logs/train_000.rcl.gz", "models/c45_300_d0_pruned.json",
                 "models/c45_300_d1_unpruned.json"):
        assert (res.out / name).stat().st_size > 0
    assert not list((res.out / "logs").glob("match_*"))  # Table 4 logs only with --match-logs


@pytest.mark.slow
def test_the_printed_tree_is_the_largest_pruned_tree_in_the_c45_layout(runs):
    res, _ = runs
    tree = (res.out / "tree.txt").read_text()
    assert tree.startswith("Decision Tree:\n\n")
    lines = tree.splitlines()[2:]
    leaves = [m for line in lines if (m := LEAF.search(line))]
    assert len(leaves) >= 3 and any(m.group(3) for m in leaves)  # (N/E) leaves, some with errors
    assert all(1 <= int(m.group(1)) <= 15 for m in leaves)
    tested = {w for line in lines for w in re.findall(r"([A-Za-z]+) (?:<=|>|=)", line)}
    assert tested and tested <= set(ATTRIBUTE_NAMES)  # the Figure 4 names, not x0, x1, ...
    model = C45Classifier.load(res.out / "models" / "c45_300_d0_pruned.json")
    assert tree == "Decision Tree:\n\n" + model.export_text(tree="pruned", class_names=LABELS)
    body = res.report.read_text().split("## Figure 4: the learned tree")[1]
    assert tree[len("Decision Tree:\n\n"):].rstrip("\n") in body
    leaf_items = sum(float(m.group(2)) for m in leaves)
    assert leaf_items == pytest.approx(300.0, abs=0.5)  # every training example reaches a leaf


@pytest.mark.slow
def test_tables_1_and_2_equal_the_drawn_sets_and_the_real_trees(runs):
    res, _ = runs
    r = res.results
    ds = read_examples_dataset(res.out / "examples.csv")
    assert ds.n_rows == r["data"]["examples"] == sum(g["examples"] for g in r["training_games"])
    for t1, t2 in zip(r["table1"], r["table2"], strict=True):
        size = t1["size"]
        for d, counts in enumerate(t1["class_counts_per_draw"]):
            rows = draw_rows(ds.n_rows, size, d, 0)
            assert len(set(rows.tolist())) == size
            assert counts == np.bincount(ds.y[rows], minlength=15).tolist()
        first = t2["draws"][0]
        for variant in ("pruned", "unpruned"):
            model = C45Classifier.load(res.out / "models" / f"c45_{size}_d0_{variant}.json")
            assert first[f"{variant}_size"] == model.tree_.size()
            rows = draw_rows(ds.n_rows, size, 0, 0)
            errors = int(np.sum(model.predict(ds.X[rows]).astype(int) != ds.y[rows]))
            assert first[f"{variant}_errors"] == errors
            assert first[f"{variant}_error"] == pytest.approx(errors / size)
        sizes = [d["pruned_size"] for d in t2["draws"]]
        assert t2["pruned_size"]["mean"] == pytest.approx(np.mean(sizes))
        assert t2["pruned_size"]["sd"] == pytest.approx(np.std(sizes, ddof=1))
        assert all(d["pruned_size"] <= d["unpruned_size"] for d in t2["draws"])
    # the action distribution of the labelled training set, and which scheme rules gave it
    assert r["labels"]["training"]["counts"] == np.bincount(ds.y, minlength=15).tolist()
    assert sum(r["labels"]["training"]["rules"].values()) == ds.n_rows
    text = res.report.read_text().split("## The labels: what each labelled set holds")[1].split("## Table 1")[0]
    total = ds.n_rows
    for a, n in enumerate(r["labels"]["training"]["counts"]):
        if n:
            assert f"| {a + 1} {r['action_names'][a]} | {n} | {100.0 * n / total:.1f} |" in text
    assert f"| all | {total} | 100.0 | {r['figure6']['situations']} | 100.0 |" in text
    with open(res.out / "table2_trees.csv") as fh:
        csv_rows = list(csv.DictReader(fh))
    assert [int(c["pruned_size"]) for c in csv_rows] == [d["pruned_size"] for t in r["table2"] for d in t["draws"]]


@pytest.mark.slow
def test_table_3_scores_recount_from_the_situations_file_with_scikit_learn(runs):
    from sklearn.metrics import accuracy_score, balanced_accuracy_score, confusion_matrix, f1_score

    res, _ = runs
    r = res.results
    rows = _situations(res)
    ds = read_examples_dataset(res.out / "examples.csv")
    for t in r["table3"]:
        for variant in ("pruned", "unpruned"):
            mine = [x for x in rows if int(x["size"]) == t["size"] and x["variant"] == variant]
            cell = t[variant]
            truth = [int(x["scheme"]) for x in mine]
            pred = [int(x["tree"]) for x in mine]
            assert cell["situations"] == len(mine) > 0
            assert cell["accuracy"] == pytest.approx(accuracy_score(truth, pred))
            assert cell["balanced_accuracy"] == pytest.approx(balanced_accuracy_score(truth, pred))
            assert cell["macro_f1"] == pytest.approx(f1_score(truth, pred, average="macro", zero_division=0))
            assert cell["confusion"] == confusion_matrix(truth, pred, labels=list(range(1, 16))).tolist()
            for a, d in cell["per_class"].items():
                assert d["support"] == truth.count(int(a))
                assert d["correct"] == sum(p == int(a) == q for p, q in zip(pred, truth, strict=True))
            # the majority baseline answers the training set's most frequent action everywhere
            y_train = ds.y[draw_rows(ds.n_rows, t["size"], 0, 0)] + 1
            majority = int(np.bincount(y_train).argmax())
            assert cell["baselines"]["majority"]["accuracy"] == pytest.approx(truth.count(majority) / len(truth))
            assert cell["baselines"]["majority"]["balanced_accuracy"] == pytest.approx(1.0 / len(set(truth)))
            assert 0.0 <= cell["baselines"]["prior"]["accuracy"] <= 1.0
            matched = [x for x in mine if x["online"] != "0"]
            assert cell["online_matched"] == len(matched)
            assert cell["online_agree"] >= 0.95 * len(matched)  # what the team chose online, where logged
    with open(res.out / "table3_scores.csv") as fh:
        scores = list(csv.DictReader(fh))
    assert [float(x["balanced_accuracy"]) for x in scores] == [t[v]["balanced_accuracy"] for t in r["table3"]
                                                                  for v in ("pruned", "unpruned")]


@pytest.mark.slow
def test_figure_6_scores_every_draws_trees_on_the_pooled_test_situations(runs):
    from sklearn.metrics import balanced_accuracy_score

    res, _ = runs
    r = res.results
    rows = _situations(res)
    truth = [int(x["scheme"]) for x in rows]
    f6 = r["figure6"]
    assert f6["situations"] == len(rows) and f6["games"] == 4
    assert r["labels"]["test"]["counts"] == np.bincount(truth, minlength=16)[1:].tolist()
    # the pooled situations' attributes are the test games' logged ones: re-predicting them with each
    # model file gives the curve's per-draw scores
    X = []
    from soccerdecide.soccer2d.labels.replay import Replay

    games = {x["log"]: int(x["game"]) for x in rows}
    for log, game in games.items():  # the tree team plays left in even games
        replay = Replay.open(res.out / "logs" / log)
        X += [s.attributes for s in replay.situations(sides=("l" if game % 2 == 0 else "r",))]
    X = np.array(X)
    assert len(X) == len(rows)
    for entry in f6["curve"]:
        for variant in ("pruned", "unpruned"):
            per = entry[variant]["per_draw"]
            assert len(per) == 2
            for d, p in enumerate(per):
                model = C45Classifier.load(res.out / "models" / f"c45_{entry['size']}_d{d}_{variant}.json")
                pred = model.predict(X).astype(int) + 1
                assert p["balanced_accuracy"] == pytest.approx(balanced_accuracy_score(truth, pred))
            assert entry[variant]["balanced_accuracy"]["mean"] == pytest.approx(
                np.mean([p["balanced_accuracy"] for p in per]))
        assert set(entry["baselines"]) == {"majority", "prior"}
    # the comparison's C4.5 row is the draw-1 pruned tree on the same held-out set
    for c, e in zip(r["comparison"]["c45"], f6["curve"], strict=True):
        assert c["balanced_accuracy"] == pytest.approx(e["pruned"]["per_draw"][0]["balanced_accuracy"])
    for kind in ("frbcs", "mlp"):
        assert [c["size"] for c in r["comparison"][kind]] == r["sizes"]
        assert all(0.0 <= c["balanced_accuracy"] <= 1.0 for c in r["comparison"][kind])


@pytest.mark.slow
def test_table_4_plays_the_tree_against_base_and_its_teacher_on_the_same_seeds(runs):
    from scipy.stats import ttest_rel

    res, _ = runs
    r = res.results
    t4 = r["table4"]
    assert [(p["opponent"], list(p["teams"])) for p in t4["pairings"]] == [
        ("base", ["tree"]), ("scheme", ["tree", "tree_lanes"])]  # + the seedb+lanes extension, vs its teacher
    assert t4["full_size"] is False
    with open(res.out / "table4_games.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 9  # the teacher plays no game against base (issue 19's ten-minute cut)
    seeds = r["seeds"]["match"]
    for p in t4["pairings"]:
        for team, summary in p["teams"].items():
            games = [x for x in rows if x["opponent"] == p["opponent"] and x["team"] == team]
            assert [int(x["seed"]) for x in games] == seeds  # every team of every pairing: the same seeds
            assert [x["side"] for x in games] == ["l", "r", "l"]
            assert summary["games"] == 3
            assert summary["goals_for"] == sum(int(x["goals_for"]) for x in games)
            assert summary["goal_difference"]["mean"] == pytest.approx(
                np.mean([int(x["goal_difference"]) for x in games]))
            assert summary["wins"] + summary["draws"] + summary["losses"] == 3
    # the extension team and the tree meet the teacher on the same seeds: compared seed by seed
    tree = [int(x["goal_difference"]) for x in rows if x["opponent"] == "scheme" and x["team"] == "tree"]
    lanes = [int(x["goal_difference"]) for x in rows if x["opponent"] == "scheme" and x["team"] == "tree_lanes"]
    paired = t4["pairings"][1]["paired_extension"]["tree_lanes"]["tree"]
    assert paired["mean"] == pytest.approx(np.mean(lanes) - np.mean(tree))
    if np.std(np.subtract(lanes, tree)) > 0:
        assert paired["t_p"] == pytest.approx(ttest_rel(lanes, tree).pvalue)
    assert t4["pairings"][0]["paired"] == {}  # the tree alone against base
    # the teacher check: the head to head against the teacher
    assert t4["teacher"]["teacher"] == "scheme"
    assert [(c["kind"], c["what"]) for c in t4["teacher"]["checks"]] == [("head-to-head", "tree vs scheme")]
    assert all(g["agent_errors"] == 0 for g in t4["games"])
    # the seeds that score the trees are not the seeds the examples came from
    assert r["seeds"]["disjoint"] and not set(r["seeds"]["train"]) & set(seeds + r["seeds"]["test"])


@pytest.mark.slow
def test_the_seedb_lanes_extension_has_its_own_rows(runs):
    from soccerdecide.experiments.soccer2d_lanes import CANDIDATE_CF, CANDIDATE_GROUPS, pick
    from soccerdecide.soccer2d.team.lanes import extension_names

    res, _ = runs
    r = res.results
    e = r["extensions"]["seedb+lanes"]
    assert e["ran"] and e["team"] == "tree_lanes"
    ch = e["choice"]
    # chosen on the training game only (one game: its two halves), by the stated rule
    assert ch["folds"] == "the two halves of the training game" and ch["held_out"] == 2
    assert [(c["groups"], c["cf"]) for c in ch["candidates"]] == [(list(g), cf) for g in CANDIDATE_GROUPS
                                                                  for cf in CANDIDATE_CF]
    best = pick(ch["candidates"])
    assert ch["chosen"] == {"groups": best["groups"], "cf": best["cf"],
                            "attributes": list(extension_names(tuple(best["groups"])))}
    assert e["attributes"] == ch["chosen"]["attributes"]
    # its tree: on the rows of Table 4's faithful tree, the 35 attributes first, as a model file that plays
    doc = json.loads((res.out / e["tree"]["files"]["pruned"]).read_text())
    assert doc["feature_names"] == [*ATTRIBUTE_NAMES, *e["attributes"]]
    assert e["tree"]["size"] == 300 and e["tree"]["cf"] == ch["chosen"]["cf"]
    assert (res.out / "tree_lanes.txt").read_text().startswith("Decision Tree:")
    # Table 3: its own test games (logs testlanes_*), scored like the faithful rows
    for v in ("pruned", "unpruned"):
        cell = e["table3"][v]
        assert cell["situations"] > 0 and 0.0 <= cell["balanced_accuracy"] <= 1.0
        assert cell["online_agree"] >= 0.95 * cell["online_matched"]  # online = offline from the same ego view
        assert set(cell["baselines"]) == {"majority", "prior"}
    assert list((res.out / "logs").glob("testlanes_300_d0_pruned_00.rcg*"))
    assert set(e["heldout"]) == {"pruned", "unpruned"}
    assert e["heldout"]["pruned"]["seedb"] == r["figure6"]["curve"][-1]["pruned"]["per_draw"][0]
    # Table 4: the extension team on the tree's seeds and sides, and its own teacher check
    t4 = r["table4"]
    base, h2h = t4["pairings"]
    assert "tree_lanes" not in base["teams"] and "paired_extension" not in base  # only against its teacher
    assert h2h["teams"]["tree_lanes"]["games"] == 3 and set(h2h["paired_extension"]["tree_lanes"]) == {"tree"}
    assert [c["kind"] for c in t4["teacher_extension"]["tree_lanes"]["checks"]] == ["head-to-head"]
    text = res.report.read_text()
    for part in ("## Extension beyond seed B: `seedb+lanes`", "| pruned (seedb+lanes: extension) |",
                 "tree_lanes (C4.5, seedb+lanes: extension)", "The extension team's (tree_lanes) goal",
                 "tree_lanes - tree:"):
        assert part in text, part


@pytest.mark.slow
def test_same_seed_same_numbers_for_any_jobs(runs):
    a, b = runs
    assert _without_times(a.results) == _without_times(b.results)
    for name in ("tree.txt", "table1_training_sets.csv", "table2_trees.csv", "table3_test_situations.csv",
                 "table4_games.csv", "examples.csv"):
        assert (a.out / name).read_bytes() == (b.out / name).read_bytes(), name
    assert _report_body(a.report.read_text()) == _report_body(b.report.read_text())
