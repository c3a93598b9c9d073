"""Critical-pattern weight learning (frbcs.md §6.2): a hand-checked example and a property test.

Hand example, single winner, two rules, four patterns (compatibilities chosen exact in binary):

    pattern           p0    p1     p2    p3
    class             0     1      0     1
    rule 0 (class 0)  1     0.75   0.5   0.25
    rule 1 (class 1)  0     0.375  0.5   0.75

Start w = (1, 1): p0 -> 0 ok, p1 -> 0 wrong, p2 tie -> reject, p3 -> 1 ok: 2 of 4.
Visit rule 0 (competitor = rule 1 with w 1):
    p0: no competitor -> rejected at w=0, right at w=inf: critical, own class, score 0/1 = 0
    p1: right at 0 (class 1 wins), wrong at inf: critical, other class, score 0.375/0.75 = 0.5
    p2: wrong at 0, right at inf: critical, own class, score 0.5/0.5 = 1
    p3: right at 0, wrong at inf: critical, other class, score 0.75/0.25 = 3
    candidates 0, 0.25, 0.75, 2, 3+eps; correct critical patterns 2, 3, 2, 3, 2 -> w0 = 0.25 (smallest best)
    -> p0 ok, p1 ok, p2 wrong (0.125 < 0.5), p3 ok: 3 of 4.
Visit rule 1 (competitor = rule 0 with w 0.25: strengths 0.25, 0.1875, 0.125, 0.0625):
    p0: rule 1 does not fire -> not considered
    p1: wrong at 0, right at inf: own class, score 0.1875/0.375 = 0.5
    p2: right at 0, wrong at inf: other class, score 0.125/0.5 = 0.25
    p3: wrong at 0, right at inf: own class, score 0.0625/0.75 = 1/12
    candidates 0, 1/6, 0.375, 0.5+eps; correct 1, 2, 1, 2 -> w1 = 1/6: 3 of 4 (p1 now wrong, p3 right).
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from soccerdecide.learn.fuzzy.partitions import MinMaxScaling
from soccerdecide.learn.fuzzy.reasoning import CompiledRules, decide_from_values
from soccerdecide.learn.fuzzy.rules import generate_candidates, select_rules
from soccerdecide.learn.fuzzy.weights import WeightLearner, best_threshold

ACT = np.array([[1.0, 0.75, 0.5, 0.25], [0.0, 0.375, 0.5, 0.75]], dtype=np.float32)
Y = np.array([0, 1, 0, 1])
CLASSES = np.array([0, 1])


def learner(reasoning="single_winner", w=(1.0, 1.0)):
    return WeightLearner.from_dense(ACT, CLASSES, Y, 2, np.array(w), reasoning)


def test_hand_example_critical_patterns_scores_and_weights():
    wl = learner()
    assert wl.correct().tolist() == [True, False, False, True]
    P, scores, own, _ = wl.critical(0)
    assert P.tolist() == [0, 1, 2, 3]
    assert scores.tolist() == [0.0, 0.5, 1.0, 3.0]
    assert own.tolist() == [True, False, True, False]
    assert best_threshold(scores[own], scores[~own]) == (0.25, 3)
    assert wl.visit(0) and wl.weights[0] == 0.25
    assert wl.correct().tolist() == [True, True, False, True]

    P, scores, own, _ = wl.critical(1)
    assert P.tolist() == [1, 2, 3]
    assert scores == pytest.approx([0.5, 0.25, 1 / 12])
    assert own.tolist() == [True, False, True]
    assert wl.visit(1) and wl.weights[1] == pytest.approx(1 / 6)
    assert wl.correct().tolist() == [True, False, True, True]


def test_rule_without_critical_patterns_gets_weight_zero():
    # rule 1 fires only where rule 0 (same class) is far stronger: it never changes a decision
    act = np.array([[1.0, 1.0], [0.1, 0.0], [0.0, 1.0]], dtype=np.float32)
    wl = WeightLearner.from_dense(act[[0, 1, 2]], np.array([0, 0, 1]), np.array([0, 1]), 2,
                                  np.array([1.0, 1.0, 2.0]))
    assert wl.critical(1)[0].size == 0
    wl.visit(1)
    assert wl.weights[1] == 0.0


def test_max_plus_eps_candidate_and_ties_prefer_the_smallest():
    assert best_threshold(np.array([2.0]), np.array([])) == (pytest.approx(2.0 * (1 + 1e-6)), 1)
    assert best_threshold(np.array([]), np.array([1.0])) == (0.0, 1)  # deleting is as good as any
    assert best_threshold(np.array([0.0]), np.array([])) == (1.0, 1)  # all scores 0: any positive weight
    assert best_threshold(np.array([]), np.array([])) == (0.0, 0)


def test_weighted_vote_scores_use_class_sums():
    wl = learner("weighted_vote")
    # at w0 = 0 the sums are (0, w1*mu1): p0 rejected, p1 class 1, p2 class 1, p3 class 1
    P, scores, own, _ = wl.critical(0)
    assert P.tolist() == [0, 1, 2, 3]
    assert scores.tolist() == [0.0, 0.5, 1.0, 3.0]  # (other - own) / mu0, same as SW with one rule each
    assert own.tolist() == [True, False, True, False]


def test_passes_stop_when_nothing_changes_and_history_is_kept():
    # rules that never compete: each alone decides its pattern, weight 1 is already optimal
    act = np.array([[1.0, 0.0], [0.0, 1.0]], dtype=np.float32)
    wl = WeightLearner.from_dense(act, CLASSES, np.array([0, 1]), 2, np.array([1.0, 1.0]))
    wl.run(5)
    assert [h.changed for h in wl.history] == [0]
    # the hand example keeps rescaling its weights (same decisions): exactly `passes` passes are run
    wl = learner()
    wl.run(3)
    assert len(wl.history) == 3
    assert [h.train_correct for h in wl.history] == [3, 3, 3]


def _random_problem(data, reasoning):
    m = data.draw(st.integers(6, 30), label="m")
    n = data.draw(st.integers(1, 3), label="n")
    M = data.draw(st.integers(2, 3), label="M")
    # coarse grid values: duplicates and exact ties are likely, which is the hard case
    X = np.array(data.draw(st.lists(st.lists(st.sampled_from([0.0, 0.25, 0.5, 0.75, 1.0, 0.3]), min_size=n,
                                             max_size=n), min_size=m, max_size=m)))
    y = np.array(data.draw(st.lists(st.integers(0, M - 1), min_size=m, max_size=m)))
    if len(np.unique(y)) < 2:
        y[0], y[1] = 0, 1
    sc = MinMaxScaling.fit(X)
    cand = generate_candidates(sc.transform(X), y, M, 2, usable=~sc.constant)
    rb = select_rules(cand, rules_per_class=data.draw(st.integers(1, 6)), rule_weight="CF_II", criterion="e")
    comp = CompiledRules.build(rb, sc, M, reasoning)
    act = comp.activations(X)
    return X, y, M, comp, act, rb.subset(comp.order)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data(), reasoning=st.sampled_from(["single_winner", "weighted_vote"]))
def test_one_rule_update_never_lowers_training_accuracy(data, reasoning):
    X, y, M, comp, act, rb = _random_problem(data, reasoning)
    if len(rb) == 0:
        return
    wl = WeightLearner(comp.memberships(X), comp.cond, comp.classes, y, M, rb.weights, reasoning)
    ref = WeightLearner.from_dense(act, comp.classes, y, M, rb.weights, reasoning, use_numba=False)
    before = int(wl.correct().sum())
    for _ in range(2):
        for i in range(len(rb)):
            wl.visit(i)
            ref.visit(i)
            # the numba kernels (single winner) and the numpy reference take identical steps
            assert wl.weights.tolist() == ref.weights.tolist()
            now = int(wl.correct().sum())
            assert now >= before
            before = now
            # the learner's incremental state equals a from-scratch evaluation with the same weights
            comp.weights = wl.weights.copy()
            assert (comp.decide(X) == decide_from_values(wl.values())).all()
            assert (wl.correct() == (decide_from_values(wl.values()) == y)).all()


def test_firing_list_kernels_give_the_dense_kernels_state():
    """`sw_top2_lists` (the rules that fire at each pattern, from `firing_lists`) equals `sw_top2`
    (every rule-pattern pair), and the rule-major lists are `rule_fire`'s."""
    from soccerdecide.learn.fuzzy import _kernels as K

    rng = np.random.default_rng(7)
    m, M = 400, 3
    mu = rng.random((6, m)).astype(np.float32)
    mu[mu < 0.55] = 0.0  # sparse sets
    mu[5] = 1.0  # don't care
    cond = np.array([[0, 1], [2, 5], [1, 3], [4, 0], [3, 2], [0, 5], [1, 4]], dtype=np.int64)
    classes = np.array([0, 0, 1, 1, 2, 2, 2])
    w = np.array([0.7, 1.0, 0.0, 0.3, 1.0, 0.5, 0.5])  # a zero weight; a tie between rules 5 and 6
    start, idx = K.nonzero_lists(mu)
    lead = np.argmin(np.diff(start)[cond], axis=1).astype(np.int64)
    fire_start, fire_idx, fire_u, pat_start, pat_rule, pat_u = K.firing_lists(mu, cond, lead, start, idx, classes,
                                                                              M)
    one_idx, one_u = np.empty(m, np.int64), np.empty(m, np.float32)
    for i in range(len(cond)):
        n = K.rule_fire(mu, cond, i, lead[i], start, idx, one_idx, one_u)
        lo, hi = fire_start[i], fire_start[i + 1]
        assert np.array_equal(fire_idx[lo:hi], one_idx[:n]) and np.array_equal(fire_u[lo:hi], one_u[:n])
    some = np.sort(rng.choice(m, 150, replace=False)).astype(np.int64)

    def state():
        return (np.zeros((M, m)), np.full((M, m), -1, np.int64), np.zeros((M, m)), np.zeros(m),
                np.zeros(m, np.int64), np.ones(m, np.bool_))

    for cols in (some, np.arange(m, dtype=np.int64)):
        for h in range(M):
            active = np.flatnonzero((classes == h) & (w != 0)).astype(np.int64)
            dense, lists = state(), state()
            K.sw_top2(mu, cond, active, w, cols, *dense, h)
            K.sw_top2_lists(pat_start, pat_rule, pat_u, w, int(active[0]), cols, *lists, h)
            for a, b in zip(dense, lists, strict=True):
                assert np.array_equal(a, b)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.sampled_from([0.0, 0.25, 0.5, 1.0, 3.0]) | st.floats(0, 1e6), st.booleans()),
                max_size=30))
def test_compiled_threshold_sweep_equals_best_threshold(critical):
    from soccerdecide.learn.fuzzy._kernels import best_threshold_counts

    scores = np.array([s for s, _ in critical], dtype=np.float64)
    own = np.array([o for _, o in critical], dtype=np.bool_)
    expected = best_threshold(scores[own], scores[~own])
    got = best_threshold_counts(scores, own, 1e-6)
    assert (float(got[0]), int(got[1])) == (float(expected[0]), int(expected[1]))
