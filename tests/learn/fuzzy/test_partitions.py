"""The 14 fuzzy sets + don't care against the spec's table (frbcs.md §2.2), and normalisation."""

import numpy as np
import pytest

from soccerdecide.learn.fuzzy.partitions import (
    DONT_CARE,
    N_SETS,
    MinMaxScaling,
    membership_1d,
    membership_tensor,
    set_label,
    set_triangle,
)

# idx: (a, b, c) copied from the spec's table
SPEC_TABLE = {
    1: (-1, 0, 1), 2: (0, 1, 2),
    3: (-0.5, 0, 0.5), 4: (0, 0.5, 1), 5: (0.5, 1, 1.5),
    6: (-1 / 3, 0, 1 / 3), 7: (0, 1 / 3, 2 / 3), 8: (1 / 3, 2 / 3, 1), 9: (2 / 3, 1, 4 / 3),
    10: (-0.25, 0, 0.25), 11: (0, 0.25, 0.5), 12: (0.25, 0.5, 0.75), 13: (0.5, 0.75, 1), 14: (0.75, 1, 1.25),
}


def test_fourteen_sets_match_the_spec_table():
    assert N_SETS == 14
    for idx, abc in SPEC_TABLE.items():
        assert set_triangle(idx) == pytest.approx(abc)


@pytest.mark.parametrize("idx, x, expected", [
    (1, 0.0, 1.0), (1, 0.25, 0.75), (1, 1.0, 0.0), (2, 0.25, 0.25),
    (3, 0.25, 0.5), (3, 0.5, 0.0), (4, 0.25, 0.5), (4, 0.5, 1.0), (4, 0.75, 0.5), (5, 0.9, 0.8),
    (6, 0.0, 1.0), (7, 0.5, 0.5), (8, 0.5, 0.5), (9, 1.0, 1.0), (9, 0.5, 0.0),
    (10, 0.125, 0.5), (10, 0.3, 0.0), (11, 0.25, 1.0), (12, 0.6, 0.6), (13, 0.875, 0.5), (14, 0.9, 0.6),
    (DONT_CARE, 0.37, 1.0),
])
def test_membership_at_chosen_points(idx, x, expected):
    assert membership_1d(np.array([x]), idx)[0] == pytest.approx(expected)
    if idx:
        assert membership_tensor(np.array([[x]]))[0, 0, idx - 1] == pytest.approx(expected)


def test_each_partition_sums_to_one_and_neighbours_cross_at_half():
    xs = np.linspace(0, 1, 101)
    U = membership_tensor(xs[:, None])[:, 0, :]
    for first, k in ((0, 2), (2, 3), (5, 4), (9, 5)):
        assert U[:, first:first + k].sum(axis=1) == pytest.approx(np.ones_like(xs))
    # sets 4 and 5 (K=3, medium and high) cross at 0.75 with membership 0.5
    assert membership_1d(np.array([0.75]), 4)[0] == membership_1d(np.array([0.75]), 5)[0] == 0.5


def test_linguistic_labels_name_the_partition_size():
    assert [set_label(i) for i in (0, 1, 2, 4, 7, 10, 14)] == [
        "don't care", "low (2)", "high (2)", "medium (3)", "medium low (4)", "very low (5)", "very high (5)"]


def test_normalisation_clips_values_outside_the_training_range():
    sc = MinMaxScaling.fit(np.array([[2.0, 5.0], [4.0, 5.0]]))
    Z = sc.transform(np.array([[3.0, 5.0], [10.0, 7.0], [-1.0, 0.0]]))
    assert Z.tolist() == [[0.5, 0.0], [1.0, 0.0], [0.0, 0.0]]  # constant attribute maps to 0
    assert sc.constant.tolist() == [False, True]


def test_set_index_out_of_range_is_an_error():
    with pytest.raises(ValueError, match="fuzzy set index must be in 1..14, got 15"):
        set_triangle(15)
