"""The pessimistic error estimate (R8 AddErrs with the interpolated z) and the pruning pass."""

import numpy as np
import pytest

from soccerdecide.learn.c45 import C45Classifier
from soccerdecide.learn.c45.prune import add_errs, coefficient, predicted_errors, prune_tree
from soccerdecide.learn.c45.tree import Attribute, GrowOptions, grow_tree


@pytest.mark.parametrize(("n", "e", "expected", "printed"), [
    (53, 2, 3.8008, "3.8"), (53, 1, 2.5861, "2.6"), (53, 0, 1.3683, "1.4"), (14, 0, 1.3199, "1.3"),
    (6, 0, 1.2378, "1.2"), (4, 0, 1.1716, "1.2"), (2, 0, 1.0000, "1.0"), (1, 0, 0.7500, "0.8"),
    (3, 1, 2.0569, "2.1"), (10, 3, 4.5913, "4.6"), (100, 10, 12.8147, "12.8"),
    (5, 4.5, 4.8350, "4.8"),  # the E + 0.5 >= N branch: 0.67·(N − E)
])
def test_predicted_errors_table(n, e, expected, printed):
    value = predicted_errors(n, e, 0.25)
    assert value == pytest.approx(expected, abs=2e-4)
    assert f"{value:.1f}" == printed


def test_errors_below_one_interpolate_between_zero_and_one():
    v0, v1 = add_errs(20, 0.0, 0.25), add_errs(20, 1.0, 0.25)
    assert add_errs(20, 0.5, 0.25) == pytest.approx(v0 + 0.5 * (v1 - v0), rel=1e-6)
    assert add_errs(20, 0.25, 0.25) == pytest.approx(v0 + 0.25 * (v1 - v0), rel=1e-6)


@pytest.mark.parametrize(("cf", "z"), [(0.25, 0.6925), (0.10, 1.28), (0.40, 0.25), (0.01, 2.33), (0.03, 1.99)])
def test_coefficient_is_interpolated_from_the_table(cf, z):
    assert coefficient(cf) == pytest.approx(z * z, rel=1e-6)


def test_leaf_with_53_cases_and_2_errors_prints_3_8():
    # 51 of class a, 2 of class b that no test can separate: one leaf (53.0/3.8) after pruning
    X = np.zeros((53, 1))
    y = np.array(["a"] * 51 + ["b"] * 2)
    model = C45Classifier().fit(X, y)
    assert model.export_text("unpruned") == " a (53.0/2.0)\n"
    assert model.export_text("pruned") == " a (53.0/3.8)\n"


# Built so that the best tree after pruning is the root's largest branch: values of `a` 0..5,
# class "no" for a = 0 and mostly mixed above. The grown root `a <= 0` separates 5 pure cases;
# its largest branch (`a <= 3` / `a > 3`) with all 21 cases predicts fewer errors than the tree.
RAISE_CASES = ([0] * 5 + [1] * 4 + [2] * 4 + [3] * 2 + [4] * 4 + [5] * 2,
               ["no"] * 5 + ["no", "yes", "no", "yes"] + ["no", "yes", "no", "no"] + ["yes", "no"]
               + ["yes", "no", "yes", "yes"] + ["yes", "yes"])


def test_subtree_raising_replaces_a_node_by_its_largest_branch():
    a, y = RAISE_CASES
    X = np.asarray(a, dtype=float)[:, None]
    codes = np.array([0 if v == "no" else 1 for v in y])
    tree = grow_tree(X, codes, [Attribute("a", "continuous")], ["no", "yes"], GrowOptions())
    stats: dict = {}
    pruned, changed = prune_tree(tree, X, codes, 0.25, stats=stats)
    assert changed and stats == {"replaced": 0, "raised": 1}
    from soccerdecide.learn.c45.export import tree_text

    assert tree_text(tree) == ("a <= 0 : no (5.0)\n"
                               "a > 0 :\n"
                               "|   a <= 3 : no (10.0/4.0)\n"
                               "|   a > 3 : yes (6.0/1.0)\n")
    # the raised branch was re-estimated with all 21 cases: 15 reach `a <= 3`
    assert tree_text(pruned) == ("a <= 3 : no (15.0/5.8)\n"
                                 "a > 3 : yes (6.0/2.3)\n")
    assert pruned.root.items == 21.0


def test_higher_confidence_prunes_less():
    from sklearn.datasets import make_classification

    X, y = make_classification(n_samples=1000, n_features=5, n_informative=3, n_redundant=0, n_classes=3,
                               random_state=0)
    models = [C45Classifier(cf=cf).fit(X, y) for cf in (0.01, 0.25, 0.9)]
    assert len({m.tree_unpruned_.size() for m in models}) == 1  # one grown tree
    sizes = [m.tree_pruned_.size() for m in models]
    assert sizes[0] < sizes[1] < sizes[2] <= models[0].tree_unpruned_.size()
