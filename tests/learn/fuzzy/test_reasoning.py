"""Single winner and weighted vote: decisions, ties and rejects (frbcs.md §5), batch == one row."""

import numpy as np
import pytest

from soccerdecide.learn.fuzzy.partitions import MinMaxScaling
from soccerdecide.learn.fuzzy.reasoning import REJECT, CompiledRules
from soccerdecide.learn.fuzzy.rules import RuleBase

SCALING = MinMaxScaling(np.array([0.0]), np.array([1.0]))  # one attribute, already in [0, 1]


def rules(sets_classes_weights):
    ante = np.array([[s] for s, _, _ in sets_classes_weights], dtype=np.int8)
    cons = np.array([c for _, c, _ in sets_classes_weights])
    w = np.array([w for _, _, w in sets_classes_weights], dtype=float)
    one = np.ones(len(w))
    return RuleBase(ante, cons, w, one, one, one)


def decide(rb, x, reasoning):
    comp = CompiledRules.build(rb, SCALING, 2, reasoning)
    batch = comp.decide(np.array([[x]]))[0]
    single = comp.decide_one(np.array([x]))
    assert batch == single
    return int(batch)


BOTH = ["single_winner", "weighted_vote"]


@pytest.mark.parametrize("reasoning", BOTH)
def test_tie_between_classes_is_rejected(reasoning):
    rb = rules([(1, 0, 1.0), (2, 1, 1.0)])  # low(2) -> 0, high(2) -> 1: both 0.5 at x = 0.5
    assert decide(rb, 0.5, reasoning) == REJECT
    assert decide(rb, 0.25, reasoning) == 0
    assert decide(rb, 0.75, reasoning) == 1


@pytest.mark.parametrize("reasoning", BOTH)
def test_no_rule_fires_is_rejected(reasoning):
    rb = rules([(10, 0, 1.0), (14, 1, 1.0)])  # very low(5), very high(5): nothing fires at 0.5
    assert decide(rb, 0.5, reasoning) == REJECT
    assert decide(rb, 0.0, reasoning) == 0


@pytest.mark.parametrize("reasoning", BOTH)
def test_tie_within_one_class_is_harmless(reasoning):
    # at x = 0.25: low(2) = 0.75 (w 1), low(3) = 0.5 (w 1.5) -> both 0.75 for class 0; high(2) = 0.25 for 1
    rb = rules([(1, 0, 1.0), (3, 0, 1.5), (2, 1, 1.0)])
    assert decide(rb, 0.25, reasoning) == 0


def test_single_winner_and_weighted_vote_differ_when_many_weak_rules_agree():
    # at x = 0.5: class 1 has one rule at 0.5 * 1.0; class 0 has two at 1.0*0.375 (medium(3)) and 0.5*0.75
    rb = rules([(4, 0, 0.375), (2, 0, 0.75), (1, 1, 1.0)])
    assert decide(rb, 0.5, "single_winner") == 1  # best single rule: 0.5 > 0.375
    assert decide(rb, 0.5, "weighted_vote") == 0  # sums: 0.75 > 0.5


def test_weighted_vote_tie_of_sums_is_rejected():
    # x = 0.5: class 1: low(2) 0.5; class 0: medium(3) 1.0 * 0.25 + high(2) 0.5 * 0.5 = 0.5
    rb = rules([(4, 0, 0.25), (2, 0, 0.5), (1, 1, 1.0)])
    assert decide(rb, 0.5, "weighted_vote") == REJECT
    assert decide(rb, 0.5, "single_winner") == 1


def test_empty_rule_base_rejects_everything():
    empty = RuleBase(np.zeros((0, 1), np.int8), np.zeros(0, int), np.zeros(0), np.zeros(0), np.zeros(0),
                     np.zeros(0))
    comp = CompiledRules.build(empty, SCALING, 2, "single_winner")
    assert comp.decide(np.array([[0.3], [0.9]])).tolist() == [REJECT, REJECT]
    assert comp.decide_one(np.array([0.3])) == REJECT


@pytest.mark.parametrize("reasoning", BOTH)
def test_batch_and_single_row_paths_agree_on_random_rules(reasoning):
    rng = np.random.default_rng(3)
    n, R = 4, 12
    ante = np.zeros((R, n), dtype=np.int8)
    for r in range(R):
        for f in rng.choice(n, size=rng.integers(1, 3), replace=False):
            ante[r, f] = rng.integers(6, 15)  # narrow sets (K = 4, 5): some rows fire no rule
    cons = np.sort(rng.integers(0, 3, R))
    rb = RuleBase(ante, cons, rng.uniform(0.1, 1, R), np.ones(R), np.ones(R), np.ones(R))
    sc = MinMaxScaling(np.full(n, -1.0), np.full(n, 2.0))
    comp = CompiledRules.build(rb, sc, 3, reasoning)
    X = rng.uniform(-2, 3, size=(20000, n))  # above the size where the parallel kernel is used
    batch = comp.decide(X)
    assert batch.tolist() == comp.decide_values(X)[0].tolist()  # compiled kernel == numpy reference
    assert batch[:500].tolist() == [comp.decide_one(x.copy()) for x in X[:500]]
    comp.use_numba = False
    assert batch[:500].tolist() == [comp.decide_one(x.copy()) for x in X[:500]]
    assert (batch == REJECT).sum() > 0 and len(set(batch.tolist())) == 4  # rejects and all 3 classes occur
