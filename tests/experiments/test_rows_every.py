"""The rows-every extension: the training-row selection (critical rows always kept, every N-th row of the
rest, deterministic), the choice of N on training episodes only, and its names."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from soccerdecide.data.critical import critical_mask, critical_plus_every
from soccerdecide.errors import DataError, SoccerdecideError
from soccerdecide.experiments import rows_every
from soccerdecide.experiments.humanoid_experiment import (
    ExperimentConfig,
    engine_label,
    engine_name,
    feature_set_of_learner,
    learner_names,
)
from soccerdecide.experiments.humanoid_report import _title


@given(st.lists(st.booleans(), min_size=0, max_size=300), st.integers(1, 20))
def test_critical_rows_are_always_kept_and_every_nth_row_of_the_rest(critical, every):
    crit = np.array(critical, dtype=bool)
    sel = critical_plus_every(crit, every)
    assert sel.shape == crit.shape and sel.dtype == bool
    assert np.all(sel[crit])  # every critical row
    rest = np.flatnonzero(~crit)
    assert np.array_equal(sel[rest], rest % every == 0)  # of the rest: exactly the rows at multiples of N
    assert np.array_equal(sel, critical_plus_every(crit.copy(), every))  # deterministic


def test_every_one_keeps_every_row_and_bad_n_is_refused():
    crit = np.zeros(7, dtype=bool)
    assert critical_plus_every(crit, 1).all()
    assert critical_plus_every(crit, 4).tolist() == [True, False, False, False, True, False, False]
    for bad in (0, -3, 2.5, True):
        with pytest.raises(DataError, match=r"^every must be a whole number >= 1, got "):
            critical_plus_every(crit, bad)


def _toy(seed=0, episodes=12, length=200):
    """Episodes whose label switches at a threshold of feature 0 (with label noise near it)."""
    rng = np.random.default_rng(seed)
    X = rng.uniform(0, 1, size=(episodes * length, 3))
    y = (X[:, 0] > 0.5).astype(np.int64) + (X[:, 1] > 0.8)
    ep = np.repeat(np.arange(episodes), length)
    return X, y, ep


def test_choose_every_uses_whole_episodes_and_the_one_standard_error_rule():
    X, y, ep = _toy()
    crit = critical_mask(y, ep, 2)
    folds = ep % 6
    out = rows_every.choose_every(X, y, crit, folds, (2, 4, 8), seed=0, n_classes=3)
    assert out["inner_folds"] == 3 and set(out["scores"]) == {"2", "4", "8"}
    s = {int(k): v for k, v in out["scores"].items()}
    best = max(s, key=lambda n: s[n]["all_rows_acc"])
    assert out["best"] == best
    within = [n for n in s if s[n]["all_rows_acc"] >= s[best]["all_rows_acc"] - s[best]["all_rows_se"]]
    assert out["chosen"] == max(within)
    assert s[2]["train_rows"] > s[4]["train_rows"] > s[8]["train_rows"] >= int(crit.sum())
    assert rows_every.choose_every(X, y, crit, folds, (2, 4, 8), seed=0, n_classes=3) == out  # deterministic
    assert rows_every.choose_every(X, y, crit, folds, (4,), seed=0, n_classes=3)["chosen"] == 4


def test_cross_validation_rows_never_share_an_episode_and_test_on_critical_rows():
    X, y, ep = _toy(1)
    crit = critical_mask(y, ep, 2)
    folds = ep % 3
    scores = rows_every.cross_validate_every(X, y, crit, folds, 4, seed=0, n_classes=3)
    crit_rows = np.flatnonzero(crit)
    assert len(scores) == 3
    for s in scores:
        test_rows = crit_rows[s.test_index]  # positions among the critical rows
        assert np.all(folds[test_rows] == s.split) and np.all(folds[s.all_index] == s.split)
        assert s.n_train == int((critical_plus_every(crit, 4) & (folds != s.split)).sum())
    assert sorted(np.concatenate([s.test_index for s in scores]).tolist()) == list(range(crit_rows.size))


def test_names_and_describe():
    assert learner_names(("rows-every",)) == ["frbcs", "mlp", "c45", "frbcs_rows"]
    assert feature_set_of_learner("frbcs_rows") == "seed"
    assert engine_name("frbcs_rows") == "frbcs_engine_rows"
    assert engine_label("frbcs_rows", "FRBCS engine", 4) == "FRBCS engine, critical + every 4th row (extension)"
    assert _title("frbcs_rows", 2) == "FRBCS (proposed), critical + every 2nd row (extension)"
    assert [rows_every.describe(n) for n in (1, 3, 11, 21)] == [
        "every row", "critical + every 3rd row", "critical + every 11th row", "critical + every 21st row"]
    ExperimentConfig(extensions=("rows-every",)).check()
    with pytest.raises(SoccerdecideError, match=r"^--rows-every: N must be a whole number >= 1 \(got 0\)$"):
        ExperimentConfig(rows_every=(4, 0)).check()
    assert ExperimentConfig().candidates_of("frbcs_rows") == rows_every.DEFAULT_CANDIDATES
    assert ExperimentConfig().candidates_of("frbcs") == ExperimentConfig().consistency_candidates


def test_rows_every_ego_names():
    """The same rows on the ego inputs: its own learner, engine and titles; the default runs both rows extensions."""
    assert learner_names(("rows-every", "rows-every-ego")) == ["frbcs", "mlp", "c45", "frbcs_rows", "frbcs_rows_ego"]
    assert feature_set_of_learner("frbcs_rows_ego") == "ego"
    assert engine_name("frbcs_rows_ego") == "frbcs_engine_rows_ego"
    assert engine_label("frbcs_rows_ego", "FRBCS engine", {"frbcs_rows_ego": 8, "frbcs_rows": 4}) == (
        "FRBCS engine + ego inputs, critical + every 8th row (extension)")
    assert engine_label("frbcs_rows", "FRBCS engine", {"frbcs_rows_ego": 8, "frbcs_rows": 4}) == (
        "FRBCS engine, critical + every 4th row (extension)")
    assert _title("frbcs_rows_ego", {"frbcs_rows_ego": 2}) == (
        "FRBCS (proposed) + ego inputs, critical + every 2nd row (extension)")
    assert ExperimentConfig().extensions == ("rows-every", "rows-every-ego")
    assert ExperimentConfig().candidates_of("frbcs_rows_ego") == rows_every.DEFAULT_CANDIDATES
    assert rows_every.every_of("frbcs", {"frbcs_rows": 4}) is None and rows_every.every_of("frbcs_rows_ego", 8) == 8
