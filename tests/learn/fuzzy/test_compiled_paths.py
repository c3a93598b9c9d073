"""The compiled fit path (issue 22) equals the numpy reference bit for bit: the per-pass kernel of
weight learning, the training memberships, a whole fit, and `decide_one` on rows the fast call
cannot take as they are (another dtype, a strided view)."""

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from soccerdecide.learn.fuzzy import FuzzyRuleClassifier
from soccerdecide.learn.fuzzy.partitions import MinMaxScaling
from soccerdecide.learn.fuzzy.reasoning import CompiledRules
from soccerdecide.learn.fuzzy.rules import generate_candidates, select_rules
from soccerdecide.learn.fuzzy.weights import WeightLearner


def _problem(data):
    """Random rows (grid values make ties and rejects likely), labels and a selected rule base."""
    m = data.draw(st.integers(6, 80), label="m")
    n = data.draw(st.integers(1, 4), label="n")
    M = data.draw(st.integers(2, 4), label="M")
    grid = st.sampled_from([0.0, 0.25, 0.5, 0.75, 1.0, 0.3]) | st.floats(-1.0, 2.0)
    X = np.array(data.draw(st.lists(st.lists(grid, min_size=n, max_size=n), min_size=m, max_size=m)))
    y = np.array(data.draw(st.lists(st.integers(0, M - 1), min_size=m, max_size=m)))
    if len(np.unique(y)) < 2:
        y[0], y[1] = 0, 1
    sc = MinMaxScaling.fit(X)
    cand = generate_candidates(sc.transform(X), y, M, 2, usable=~sc.constant)
    rb = select_rules(cand, rules_per_class=data.draw(st.integers(1, 12)), rule_weight="CF_II", criterion="e")
    return X, y, M, sc, rb


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_compiled_passes_take_the_reference_steps(data):
    """`run` through `sw_pass` (one compiled call per pass) gives the weights, pass reports and final
    state of the numpy reference (`use_numba=False`, one Python visit per rule)."""
    X, y, M, sc, rb = _problem(data)
    if len(rb) == 0:
        return
    comp = CompiledRules.build(rb, sc, M, "single_winner")
    rb = rb.subset(comp.order)
    fast = WeightLearner(comp.memberships(X), comp.cond, comp.classes, y, M, rb.weights)
    ref = WeightLearner(comp.memberships(X), comp.cond, comp.classes, y, M, rb.weights, use_numba=False)
    assert fast._fast and not ref._fast
    passes = data.draw(st.integers(1, 4), label="passes")
    assert fast.run(passes).tolist() == ref.run(passes).tolist()
    assert fast.history == ref.history
    assert np.array_equal(fast.values(), ref.values())
    assert np.array_equal(fast.correct(), ref.correct())


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 300), st.integers(1, 6))
def test_compiled_memberships_equal_numpy_memberships(seed, m, n):
    rng = np.random.default_rng(seed)
    ante = np.zeros((8, n), dtype=np.int8)
    for r in range(8):
        ante[r, rng.integers(n)] = rng.integers(1, 15)
    from soccerdecide.learn.fuzzy.rules import RuleBase

    one = np.ones(8)
    rb = RuleBase(ante, np.sort(rng.integers(0, 2, 8)), one, one, one, one)
    sc = MinMaxScaling(rng.uniform(-1, 0, n), rng.uniform(0.5, 2, n))
    comp = CompiledRules.build(rb, sc, 2, "single_winner")
    X = rng.uniform(-2, 3, size=(m, n))
    X[rng.random((m, n)) < 0.2] = 0.5  # exact peaks and feet
    got = comp.memberships_into(X, np.full((comp.feat.shape[0] + 1, m), np.nan, np.float32))
    assert np.array_equal(got, comp.memberships(X))
    comp.use_numba = False  # the chunked numpy path of the same method
    assert np.array_equal(comp.memberships_into(X, np.empty_like(got)), got)


def test_a_compiled_fit_equals_the_numpy_fit(monkeypatch):
    """A whole fit with the compiled kernels and one with `SOCCERDECIDE_NUMBA=0` (numpy reference
    everywhere) learn the same rules and weights and make the same decisions."""
    from sklearn.datasets import make_classification

    X, y = make_classification(n_samples=3000, n_features=5, n_informative=4, n_redundant=1, n_classes=4,
                               random_state=3)
    fast = FuzzyRuleClassifier(rules_per_class=30).fit(X, y)
    monkeypatch.setenv("SOCCERDECIDE_NUMBA", "0")
    ref = FuzzyRuleClassifier(rules_per_class=30).fit(X, y)
    assert ref.compiled_.use_numba is False and fast.compiled_.use_numba is True
    for field in ("antecedents", "consequents", "weights", "confidence", "support", "criterion"):
        assert np.array_equal(getattr(fast.rules_, field), getattr(ref.rules_, field)), field
    assert fast.weight_history_ == ref.weight_history_
    assert np.array_equal(fast.predict(X), ref.predict(X))


def test_decide_one_takes_any_float_row_layout():
    """The fast single-row call skips the argument checks only for a contiguous float64 row; a strided
    view or a float32 row goes through the checked call with the same answer."""
    from sklearn.datasets import make_classification

    X, y = make_classification(n_samples=600, n_features=4, n_informative=3, n_redundant=1, random_state=0)
    clf = FuzzyRuleClassifier(rules_per_class=10).fit(X, y)
    want = clf.predict(X[:50])
    wide = np.repeat(X[:50], 2, axis=1)  # every value twice: wide[k, ::2] is row k as a strided view
    assert [clf.decide_one(np.ascontiguousarray(x)) for x in X[:50]] == want.tolist()
    assert [clf.decide_one(row[::2]) for row in wide] == want.tolist()
    assert [clf.decide_one(x) for x in np.asfortranarray(X[:50])] == want.tolist()
    X32 = X[:50].astype(np.float32)
    assert [clf.decide_one(x) for x in X32] == clf.predict(X32).tolist()


@settings(max_examples=60, deadline=None)
@given(st.lists(st.lists(st.sampled_from([0.0, 0.5, 1.0, 1 / 3, 0.25]) | st.floats(0, 1), min_size=1, max_size=5)
                .map(tuple), min_size=1, max_size=40).filter(lambda rows: len({len(r) for r in rows}) == 1))
def test_compiled_generation_memberships_equal_membership_tensor(rows):
    """Candidate generation's class matrices (`rules._membership_matrix`, compiled) are
    `membership_tensor`'s values bit for bit (they fix beta, so the rules' confidences)."""
    from soccerdecide.learn.fuzzy.partitions import membership_tensor
    from soccerdecide.learn.fuzzy.rules import _membership_matrix

    Z = np.array(rows, dtype=np.float64)
    assert np.array_equal(_membership_matrix(Z), membership_tensor(Z).reshape(Z.shape[0], -1))

