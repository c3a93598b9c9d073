import numpy as np
import pytest

from soccerdecide.data.folds import fold_ids, stratified_folds
from soccerdecide.errors import DataError
from soccerdecide.learn.fuzzy.partitions import MinMaxScaling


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
    """Seed A's formula 1, the one min-max scaling of the package (the FRBCS's)."""
    X = np.array([[0.0, 5.0], [10.0, 5.0], [5.0, 5.0]])
    scaler = MinMaxScaling.fit(X)
    assert np.allclose(scaler.transform(X), [[0, 0], [1, 0], [0.5, 0]])
    assert np.allclose(scaler.transform([[-5.0, 7.0], [20.0, 1.0]]), [[0, 0], [1, 0]])


def test_grouped_folds_keep_every_episode_in_one_fold():
    import numpy as np

    from soccerdecide.data.folds import group_fold_ids

    rng = np.random.default_rng(3)
    episodes = np.repeat(np.arange(40), rng.integers(5, 60, 40))
    y = rng.integers(0, 4, episodes.size)
    ids = group_fold_ids(y, episodes, n_splits=10, seed=1)
    assert set(ids.tolist()) == set(range(10))
    for e in np.unique(episodes):
        assert np.unique(ids[episodes == e]).size == 1  # no episode in two folds
    assert (group_fold_ids(y, episodes, 10, 1) == ids).all()  # same seed, same folds
    assert not (group_fold_ids(y, episodes, 10, 2) == ids).all()


def test_grouped_folds_refuse_too_few_episodes_in_one_line():
    import numpy as np
    import pytest

    from soccerdecide.data.folds import group_fold_ids
    from soccerdecide.errors import DataError

    with pytest.raises(DataError, match=r"^3 episode\(s\) cannot make 10 episode-grouped folds; collect more"):
        group_fold_ids(np.array([0, 1, 0, 1, 0, 1]), np.array([0, 0, 1, 1, 2, 2]), 10, 0)
