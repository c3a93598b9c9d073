"""The reduced 2D experiment end to end: the report's structure (Tables 1-4, Figure 4, Figure 6, the
FRBCS and MLP rows), its numbers against recounts from the files it wrote, and the same numbers for
--jobs 1 and --jobs 2."""

import csv
import json
import re

import numpy as np
import pytest

from soccerdecide.experiments.soccer2d_experiment import Soccer2dExperimentConfig, draw_rows, run_experiment
from soccerdecide.learn.c45.classifier import C45Classifier
from soccerdecide.soccer2d.attributes import ATTRIBUTE_NAMES
from soccerdecide.soccer2d.examples import read_examples_dataset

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
    r = json.loads(json.dumps(results))
    r.pop("timings_s")
    r["config"].pop("jobs")
    return r


def _report_body(text: str) -> str:
    return text.split("## Run")[0]


@pytest.mark.slow
def test_report_has_the_four_tables_the_figures_the_tree_and_the_other_learners(runs):
    res, _ = runs
    text = res.report.read_text()
    for heading in ("## Training data", "## Table 1: training sets", "## Table 2: error rates on the training set",
                    "## Table 3 and Figure 6: classification of the test games' situations",
                    "## Table 4: games of the tree team", "## Figure 4: the learned tree",
                    "## FRBCS and MLP on the same examples", "## Run"):
        assert heading in text
    for row in ("| Set size | 200 | 400 |", "| Cat. | Set size | Before pruning: tree size |",
                "| FRBCS (seed A's learner) |", "| MLP (2 layers) |", "| C4.5 (pruned) |",
                "| AllemaniACs : UvaTrilearn | 0 : 9 |", "| 1 | scheme | base |"):
        assert row in text
    assert "![Figure 6: learning curve](learning_curve.png)" in text
    assert "**Note:** the training examples were labelled by" not in text  # scheme labels, scheme truth
    for png in ("learning_curve.png", "class_distribution.png"):
        assert (res.out / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    for name in ("examples.csv", "examples.schema.json", "tree.txt", "table1_training_sets.csv", "table2_trees.csv",
                 "table3_test_situations.csv", "table4_games.csv", "results.json", "logs/train_000.rcg.gz",
                 "logs/train_000.rcl.gz", "logs/match_scheme_00.rcg.gz", "models/c45_400_d0_pruned.json"):
        assert (res.out / name).stat().st_size > 0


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
    model = C45Classifier.load(res.out / "models" / "c45_400_d0_pruned.json")
    assert tree == "Decision Tree:\n\n" + model.export_text(tree="pruned", class_names=LABELS)
    body = res.report.read_text().split("## Figure 4: the learned tree")[1]
    assert tree[len("Decision Tree:\n\n"):].rstrip("\n") in body
    leaf_items = sum(float(m.group(2)) for m in leaves)
    assert leaf_items == pytest.approx(400.0, abs=0.5)  # every training example reaches a leaf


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
    with open(res.out / "table2_trees.csv") as fh:
        csv_rows = list(csv.DictReader(fh))
    assert [int(c["pruned_size"]) for c in csv_rows] == [d["pruned_size"] for t in r["table2"] for d in t["draws"]]


@pytest.mark.slow
def test_table_3_ratios_recount_from_the_situations_file(runs):
    res, _ = runs
    r = res.results
    with open(res.out / "table3_test_situations.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert rows
    for t in r["table3"]:
        for variant in ("pruned", "unpruned"):
            mine = [x for x in rows if int(x["size"]) == t["size"] and x["variant"] == variant]
            cell = t[variant]
            assert cell["situations"] == len(mine) > 0
            assert 0.0 <= cell["ratio"] <= 1.0
            assert cell["ratio"] == pytest.approx(np.mean([x["scheme"] == x["tree"] for x in mine]))
            for a, d in cell["per_action"].items():
                of_a = [x for x in mine if x["scheme"] == a]
                assert d["situations"] == len(of_a)
                assert d["correct"] == sum(x["tree"] == a for x in of_a)
            shares = np.bincount([int(x["scheme"]) for x in mine], minlength=16) / len(mine)
            assert cell["majority_ratio"] == pytest.approx(shares.max())
            assert cell["majority_action"] == int(shares.argmax())
            assert cell["mean_per_action"] == pytest.approx(np.mean([d["ratio"] for d in cell["per_action"].values()]))
            matched = [x for x in mine if x["online"] != "0"]
            assert cell["online_matched"] == len(matched)
            assert cell["online_agree"] >= 0.95 * len(matched)  # what the team chose online, where logged
    # the comparison's C4.5 row is the same tree on the same situations as Table 3's largest pruned cell
    assert r["comparison"]["c45"][-1]["ratio"] == pytest.approx(r["table3"][-1]["pruned"]["ratio"])
    for kind in ("frbcs", "mlp"):
        assert [c["size"] for c in r["comparison"][kind]] == r["sizes"]
        assert all(0.0 <= c["ratio"] <= 1.0 for c in r["comparison"][kind])


@pytest.mark.slow
def test_table_4_totals_add_up(runs):
    res, _ = runs
    r = res.results
    assert [(g["opponent"], g["game"]) for g in r["table4"]] == [("base", 0), ("scheme", 0)]
    with open(res.out / "table4_games.csv") as fh:
        rows = list(csv.DictReader(fh))
    for opp, tot in r["table4_totals"].items():
        games = [x for x in rows if x["opponent"] == opp]
        assert tot["games"] == len(games)
        assert tot["goals_for"] == sum(int(x["tree_goals"]) for x in games)
        assert tot["goals_against"] == sum(int(x["opponent_goals"]) for x in games)
        assert tot["wins"] + tot["draws"] + tot["losses"] == len(games)
    assert all(g["agent_errors"] == 0 for g in r["table4"])


@pytest.mark.slow
def test_same_seed_same_numbers_for_any_jobs(runs):
    a, b = runs
    assert _without_times(a.results) == _without_times(b.results)
    for name in ("tree.txt", "table1_training_sets.csv", "table2_trees.csv", "table3_test_situations.csv",
                 "table4_games.csv", "examples.csv"):
        assert (a.out / name).read_bytes() == (b.out / name).read_bytes(), name
    assert _report_body(a.report.read_text()) == _report_body(b.report.read_text())
