"""`soccerdecide export`: generated C99 and C++ compiled with the system compiler decide what predict decides.

Each model is exported, compiled with gcc/g++ (-std=c99 / -std=c++11, -O2), and asked for the
class of 10,000 rows (read from a binary file of doubles); the answers are compared with the
model's predict() one by one. The tree sees unknown values (NaN) and a discrete column; the rule
bases are a single-winner and a weighted-vote FRBCS.
"""

import shutil
import subprocess

import numpy as np
import pytest
from sklearn.datasets import make_classification

from soccerdecide.cli import main
from soccerdecide.learn.baselines import MLPBaseline
from soccerdecide.learn.c45 import C45Classifier
from soccerdecide.learn.fuzzy import FuzzyRuleClassifier
from soccerdecide.learn.kinds import save_model

pytestmark = pytest.mark.skipif(shutil.which("gcc") is None or shutil.which("g++") is None,
                                reason="needs the system C and C++ compilers")

HARNESS_C = r"""
#include <stdio.h>
#include <stdlib.h>
extern const int soccerdecide_n_features;
extern const int soccerdecide_n_classes;
extern const char *const soccerdecide_classes[];
extern int soccerdecide_decide(const double *x);
int main(int argc, char **argv) {
    FILE *f = fopen(argv[1], "rb");
    int n = atoi(argv[2]), i, d = soccerdecide_n_features;
    double *x = malloc(sizeof(double) * d);
    (void) argc;
    for (i = 0; i < n; i++) {
        if (fread(x, sizeof(double), d, f) != (size_t) d) return 1;
        printf("%d\n", soccerdecide_decide(x));
    }
    fprintf(stderr, "%d %s\n", soccerdecide_n_classes, soccerdecide_classes[0]);
    return 0;
}
"""

HARNESS_CPP = r"""
#include <cstdio>
#include <cstdlib>
#include <vector>
#include "model.hpp"
int main(int argc, char** argv) {
    (void) argc;
    std::FILE* f = std::fopen(argv[1], "rb");
    int n = std::atoi(argv[2]);
    std::vector<double> x(soccerdecide::model::n_features);
    for (int i = 0; i < n; i++) {
        if (std::fread(x.data(), sizeof(double), x.size(), f) != x.size()) return 1;
        std::printf("%d\n", soccerdecide::model::decide(x.data()));
    }
    std::fprintf(stderr, "%d %s\n", soccerdecide::model::n_classes, soccerdecide::model::class_name(0));
    return 0;
}
"""


def _rows(n_features: int, n: int = 10_000, seed: int = 5) -> np.ndarray:
    X, _ = make_classification(n_samples=n, n_features=n_features, n_informative=min(n_features, 4), n_redundant=0,
                               random_state=seed)
    return X * 1.3  # partly outside the training range (the rule bases clip)


def _run(tmp_path, model_file, X, lang):
    d = tmp_path / lang
    d.mkdir()
    data = d / "rows.bin"
    np.ascontiguousarray(X, dtype="<f8").tofile(data)
    if lang == "c":
        assert main(["export", str(model_file), "--lang", "c", "-o", str(d / "model.c")]) == 0
        (d / "main.c").write_text(HARNESS_C)
        cmd = ["gcc", "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic", str(d / "model.c"),
               str(d / "main.c"), "-o", str(d / "run")]
    else:
        assert main(["export", str(model_file), "--lang", "cpp", "-o", str(d / "model.hpp")]) == 0
        (d / "main.cpp").write_text(HARNESS_CPP)
        cmd = ["g++", "-std=c++11", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic", "-I", str(d),
               str(d / "main.cpp"), "-o", str(d / "run")]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    out = subprocess.run([str(d / "run"), str(data), str(len(X))], check=True, capture_output=True, text=True)
    return np.array(out.stdout.split(), dtype=np.int64)


def _codes(model, X) -> np.ndarray:
    return np.searchsorted(model.classes_, model.predict(X))


@pytest.mark.slow
@pytest.mark.parametrize("lang", ["c", "cpp"])
def test_c45_tree_with_unknowns_and_a_discrete_column(tmp_path, lang):
    X, y = make_classification(n_samples=3000, n_features=6, n_informative=4, n_classes=3, flip_y=0.05,
                               random_state=3)
    X[:, 5] = np.round(np.abs(X[:, 5]) * 2)  # a discrete column: values 0, 1, 2, ...
    rng = np.random.default_rng(0)
    X[rng.random(X.shape) < 0.05] = np.nan
    model = C45Classifier(discrete_features=[5]).fit(X, y)
    path = save_model("c45", model, tmp_path / "tree.json", feature_names=[f"f{i}" for i in range(6)],
                      label_names=["a", "b", "c"], domain="test")
    rows = _rows(6)
    rows[:, 5] = np.round(np.abs(rows[:, 5]) * 2)  # incl. values never seen at fit (unknown)
    rows[rng.random(rows.shape) < 0.1] = np.nan
    got = _run(tmp_path, path, rows, lang)
    np.testing.assert_array_equal(got, _codes(model, rows))
    assert len(np.unique(got)) == 3


@pytest.mark.slow
@pytest.mark.parametrize("lang", ["c", "cpp"])
@pytest.mark.parametrize("reasoning", ["single_winner", "weighted_vote"])
def test_frbcs_rule_base(tmp_path, lang, reasoning):
    X, y = make_classification(n_samples=1500, n_features=5, n_informative=4, n_redundant=0, n_classes=3,
                               random_state=7)
    model = FuzzyRuleClassifier(reasoning=reasoning, rules_per_class=30).fit(X, y)
    path = save_model("frbcs", model, tmp_path / "rules.json", feature_names=[f"f{i}" for i in range(5)],
                      label_names=["a", "b", "c"], domain="test")
    rows = _rows(5)
    got = _run(tmp_path, path, rows, lang)
    np.testing.assert_array_equal(got, _codes(model, rows))
    if reasoning == "single_winner":
        assert (model.predict_with_reject(rows) == -1).any()  # rejected rows (the fallback) are covered too


@pytest.mark.slow
def test_mlp_agrees_except_on_near_ties(tmp_path):
    X, y = make_classification(n_samples=2000, n_features=6, n_informative=4, n_classes=3, random_state=1)
    model = MLPBaseline(hidden_layer_sizes=(16, 8), max_iter=300).fit(X, y)
    path = save_model("mlp", model, tmp_path / "mlp.json", feature_names=[f"f{i}" for i in range(6)],
                      label_names=["a", "b", "c"], domain="test")
    rows = _rows(6)
    got = _run(tmp_path, path, rows, "c")
    want = _codes(model, rows)
    differ = np.flatnonzero(got != want)
    proba = np.sort(model.predict_proba(rows), axis=1)
    assert np.all(proba[differ, -1] - proba[differ, -2] < 1e-12)  # only rounding-level ties may differ
    assert differ.size <= 2


def test_export_refuses_bad_inputs_in_one_line(tmp_path, capsys):
    (tmp_path / "m.json").write_text("{}")
    assert main(["export", str(tmp_path / "m.json"), "-o", str(tmp_path / "m.c")]) == 2
    assert capsys.readouterr().err.count("\n") == 1
    assert main(["export", str(tmp_path / "missing.json"), "-o", str(tmp_path / "m.c")]) == 2
    assert "missing.json" in capsys.readouterr().err
