import numpy as np
import pytest

from soccerdecide.data.folds import fold_ids, stratified_folds
from soccerdecide.data.normalize import fit_minmax
from soccerdecide.errors import DataError


def test_same_seed_same_folds_other_seed_other_folds():
    y = np.repeat([0, 1, 2], [50, 30, 20])
    a = fold_ids(y, 10, seed=3)
    assert np.array_equal(a, fold_ids(y, 10, seed=3))
    assert not np.array_equal(a, fold_ids(y, 10, seed=4))


def test_folds_partition_rows_and_stratify():
    y = np.repeat([0, 1, 2], [50, 30, 20])
    folds = stratified_folds(y, 10, seed=0)
    tests = np.concatenate([t for _, t in folds])
    assert sorted(tests.tolist()) == list(range(100))
    for train, test in folds:
        assert np.intersect1d(train, test).size == 0
        assert np.bincount(y[test]).tolist() == [5, 3, 2]


def test_folds_bad_requests():
    with pytest.raises(DataError, match="5 rows cannot make 10 folds"):
        fold_ids(np.array([0, 1, 0, 1, 0]), 10)
    with pytest.raises(DataError, match="n_splits must be >= 2"):
        fold_ids(np.array([0, 1]), 1)


def test_minmax_clips_and_handles_constant_columns():
    X = np.array([[0.0, 5.0], [10.0, 5.0], [5.0, 5.0]])
    scaler = fit_minmax(X)
    assert np.allclose(scaler.transform(X), [[0, 0], [1, 0], [0.5, 0]])
    assert np.allclose(scaler.transform([[-5.0, 7.0], [20.0, 1.0]]), [[0, 0], [1, 0]])
