"""Rule generation on a 6-point, two-feature, three-class example worked out by hand.

Data (already in [0, 1], so normalisation changes nothing):

    p   x1    x2   class
    0   0     0    0
    1   0.25  0.5  0
    2   0.5   1    1
    3   0.5   0    2
    4   0.75  0.5  1
    5   1     1    2

Rule A "x1 is low (2)": mu = 1 - x1 = [1, .75, .5, .5, .25, 0]
    beta = (1.75, 0.75, 0.5), beta total 3 -> confidence (7/12, 3/12, 2/12), consequent class 0
    CF_I = 7/12; CF_II = 7/12 - (5/12)/2 = 3/8; CF_III = 7/12 - 3/12 = 1/3; CF_IV = 7/12 - 5/12 = 1/6
    support = 1.75/6 = 7/24; e(R) = (1.75 - 1.25)/6 = 1/12; product = 7/24 * 7/12 = 49/288
Rule B "x1 is low (2) AND x2 is low (2)": mu = (1 - x1)(1 - x2) = [1, .375, 0, .5, .125, 0]
    beta = (1.375, 0.125, 0.5), total 2 -> confidence (11/16, 1/16, 4/16), consequent 0
    CF_II = 11/16 - (5/16)/2 = 17/32; CF_III = 11/16 - 4/16 = 7/16; CF_IV = 11/16 - 5/16 = 3/8
    e(R) = (1.375 - 0.625)/6 = 1/8
Rule C "x1 is high (2)": mu = x1 -> beta = (0.25, 1.25, 1.5), confidence (1/12, 5/12, 6/12), consequent 2
    CF_IV = 2*0.5 - 1 = 0 -> not generated under CF_IV; CF_II = 1/2 - (1/2)/2 = 1/4 -> kept
Rule D "x2 is medium (3)": mu = 1 - 2|x2 - .5| = [0, 1, 0, 0, 1, 0] -> beta = (1, 1, 0): tie -> no rule
"""

import numpy as np
import pytest

from soccerdecide.learn.fuzzy.rules import (
    consequents_and_confidence,
    count_antecedents,
    criterion_values,
    generate_candidates,
    heuristic_weights,
    select_rules,
)

X = np.array([[0, 0], [0.25, 0.5], [0.5, 1], [0.5, 0], [0.75, 0.5], [1, 1]], dtype=float)
Y = np.array([0, 0, 1, 2, 1, 2])


@pytest.fixture(scope="module")
def cand():
    return generate_candidates(X, Y, 3, 2)


def row(cand, ante):
    hits = np.flatnonzero((cand.antecedents == np.array(ante, dtype=np.int8)).all(axis=1))
    assert hits.size == 1
    return int(hits[0])


def test_candidate_count_is_seed_formula_2(cand):
    assert cand.antecedents.shape == (2 * 14 + 14 * 14, 2) == (count_antecedents(2, 2), 2)
    # generation order: all length-1 rules first, attribute then set ascending
    assert cand.antecedents[0].tolist() == [1, 0] and cand.antecedents[14].tolist() == [0, 1]
    assert cand.antecedents[28].tolist() == [1, 1] and cand.antecedents[29].tolist() == [1, 2]


def test_beta_confidence_consequent_by_hand(cand):
    a, b, c, d = row(cand, [1, 0]), row(cand, [1, 1]), row(cand, [2, 0]), row(cand, [0, 4])
    assert cand.beta[a] == pytest.approx([1.75, 0.75, 0.5])
    assert cand.beta[b] == pytest.approx([1.375, 0.125, 0.5])
    assert cand.beta[c] == pytest.approx([0.25, 1.25, 1.5])
    assert cand.beta[d] == pytest.approx([1.0, 1.0, 0.0])
    cons, conf, valid = consequents_and_confidence(cand.beta)
    assert conf[a] == pytest.approx([7 / 12, 3 / 12, 2 / 12])
    assert conf[b] == pytest.approx([11 / 16, 1 / 16, 4 / 16])
    assert (cons[a], cons[b], cons[c]) == (0, 0, 2)
    assert valid[a] and valid[b] and valid[c] and not valid[d]  # D: tie between classes 0 and 1


@pytest.mark.parametrize("method, expected_a, expected_b", [
    ("CF_I", 7 / 12, 11 / 16), ("CF_II", 3 / 8, 17 / 32), ("CF_III", 1 / 3, 7 / 16),
    ("CF_IV", 1 / 6, 3 / 8), ("none", 1.0, 1.0),
])
def test_rule_weights_by_hand(cand, method, expected_a, expected_b):
    cons, conf, _ = consequents_and_confidence(cand.beta)
    w = heuristic_weights(conf, cons, method)
    assert w[row(cand, [1, 0])] == pytest.approx(expected_a)
    assert w[row(cand, [1, 1])] == pytest.approx(expected_b)


@pytest.mark.parametrize("criterion, expected_a, expected_b", [
    ("e", 1 / 12, 1 / 8), ("support", 7 / 24, 11 / 48), ("confidence", 7 / 12, 11 / 16),
    ("product", 49 / 288, 11 / 48 * 11 / 16),
])
def test_criteria_by_hand(cand, criterion, expected_a, expected_b):
    cons, _, _ = consequents_and_confidence(cand.beta)
    v = criterion_values(cand.beta, cons, 6, criterion)
    assert v[row(cand, [1, 0])] == pytest.approx(expected_a)
    assert v[row(cand, [1, 1])] == pytest.approx(expected_b)


def test_cf_iv_drops_rules_at_confidence_one_half_cf_ii_keeps_them(cand):
    kept_iv = select_rules(cand, rules_per_class=1000, rule_weight="CF_IV", criterion="e")
    kept_ii = select_rules(cand, rules_per_class=1000, rule_weight="CF_II", criterion="e")
    as_lists = lambda rb: [r.tolist() for r in rb.antecedents]  # noqa: E731
    assert [2, 0] not in as_lists(kept_iv)
    assert [2, 0] in as_lists(kept_ii)
    assert [0, 4] not in as_lists(kept_ii)  # the tie never becomes a rule
    assert (kept_iv.weights > 0).all()


def test_selection_keeps_best_q_per_class_in_rank_order(cand):
    rb = select_rules(cand, rules_per_class=2, rule_weight="CF_II", criterion="e")
    assert len(rb) == 6 and rb.consequents.tolist() == [0, 0, 1, 1, 2, 2]
    for h in range(3):
        crit = rb.criterion[rb.consequents == h]
        assert crit[0] >= crit[1]
    cons, _, valid = consequents_and_confidence(cand.beta)
    crit_all = criterion_values(cand.beta, cons, 6, "e")
    best0 = crit_all[valid & (cons == 0)].max()
    assert rb.criterion[0] == pytest.approx(best0)


def test_selection_ties_break_by_generation_order():
    # two identical attributes: every rule on x2 has the same criterion as its twin on x1
    Xd = np.column_stack([X[:, 0], X[:, 0]])
    c = generate_candidates(Xd, Y, 3, 1)
    rb = select_rules(c, rules_per_class=1, rule_weight="CF_II", criterion="e")
    assert all(r[0] > 0 and r[1] == 0 for r in rb.antecedents)  # the x1 twin (generated first) wins


def test_length_three_rules_by_hand():
    X3 = np.column_stack([X, 1 - X[:, 0]])
    c = generate_candidates(X3, Y, 3, 3)
    assert c.antecedents.shape[0] == count_antecedents(3, 3) == 3 * 14 + 3 * 196 + 2744
    # "x1 low(2) AND x2 low(2) AND x3 high(2)": x3 = 1 - x1, so mu = (1-x1)^2 (1-x2)
    r = row(c, [1, 1, 2])
    mu = (1 - X[:, 0]) ** 2 * (1 - X[:, 1])
    assert c.beta[r] == pytest.approx([mu[np.equal(Y, h)].sum() for h in range(3)])
