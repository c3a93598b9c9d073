"""KEEL .dat files: header ranges, @inputs/@outputs, classes, missing values; round trips; bad input."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from soccerdecide.data import Dataset, Feature, Schema, make_provenance
from soccerdecide.data.io import read_dataset, write_dataset
from soccerdecide.errors import DataError
from tests.data.conftest import make_dataset

# As the KEEL repository ships iris (header as in iris.dat), with a missing value and a comment.
KEEL_IRIS = """@relation iris
@attribute SepalLength real [4.3, 7.9]
@attribute SepalWidth real [2.0, 4.4]
@attribute Petals integer [1, 7]
@attribute Kind {long, short}
@attribute Class {Iris-setosa, Iris-versicolor, Iris-virginica}
@inputs SepalLength, SepalWidth, Petals, Kind
@outputs Class
@data
5.1, 3.5, 1, long, Iris-setosa
% a comment line
7.0, ?, 5, short, Iris-versicolor
6.3, 3.3, 6, <null>, Iris-virginica
"""


def test_reads_a_keel_file(tmp_path):
    p = tmp_path / "iris.dat"
    p.write_text(KEEL_IRIS)
    ds = read_dataset(p)
    assert ds.schema.feature_names == ["SepalLength", "SepalWidth", "Petals", "Kind"]
    assert ds.schema.label == "Class" and ds.schema.classes == ("Iris-setosa", "Iris-versicolor", "Iris-virginica")
    assert ds.schema.features[0].description == "KEEL range [4.3, 7.9]"
    assert ds.schema.features[3].values == ("long", "short")
    np.testing.assert_array_equal(ds.y, [0, 1, 2])
    assert np.isnan(ds.X[1, 1]) and np.isnan(ds.X[2, 3]) and ds.X[2, 2] == 6


def test_outputs_may_come_first_and_inputs_default_to_the_rest(tmp_path):
    p = tmp_path / "o.dat"
    p.write_text("@relation o\n@attribute c {a, b}\n@attribute x real [0, 1]\n@outputs c\n@data\na, 0.5\nb, 1\n")
    ds = read_dataset(p)
    assert ds.schema.feature_names == ["x"] and ds.X[:, 0].tolist() == [0.5, 1.0] and ds.y.tolist() == [0, 1]


def test_roundtrip_keeps_numbers_classes_and_schema(tmp_path):
    ds = make_dataset(bookkeeping=False)
    path = write_dataset(ds, tmp_path / "d.dat")
    text = path.read_text()
    assert "@attribute distance_to_ball real [" in text and "@attribute side {left, right}" in text
    assert "@inputs distance_to_ball, theta_to_ball, side" in text and "@outputs current_skill" in text
    back = read_dataset(path)
    np.testing.assert_array_equal(back.X, ds.X)
    np.testing.assert_array_equal(back.y, ds.y)
    assert back.schema == ds.schema and back.provenance == ds.provenance


def test_a_file_without_our_comment_reads_back_as_written(tmp_path):
    ds = make_dataset(bookkeeping=False)
    path = write_dataset(ds, tmp_path / "d.dat")
    path.write_text("\n".join(path.read_text().splitlines()[1:]) + "\n")  # as another tool would see it
    back = read_dataset(path)
    np.testing.assert_array_equal(back.X, ds.X)
    assert back.schema.classes == ds.schema.classes and back.schema.feature_names == ds.schema.feature_names
    assert back.schema.features[2].values == ("left", "right")


@settings(max_examples=25, deadline=None)
@given(st.lists(st.tuples(st.floats(-1e6, 1e6, allow_nan=False), st.integers(-50, 50), st.integers(0, 2)),
                min_size=1, max_size=30))
def test_property_roundtrip(tmp_path_factory, rows):
    schema = Schema((Feature("x"), Feature("n")), "label", ("a", "b", "c"), name="p")
    ds = Dataset(np.array([[r[0], r[1]] for r in rows], dtype=float), [r[2] for r in rows], schema,
                 provenance=make_provenance("prop"))
    path = write_dataset(ds, tmp_path_factory.mktemp("k") / "p.dat")
    back = read_dataset(path)
    np.testing.assert_array_equal(back.X, ds.X)
    np.testing.assert_array_equal(back.y, ds.y)


@pytest.mark.parametrize("body, message", [
    (KEEL_IRIS.replace("5.1, 3.5", "9.9, 3.5"), "row 10, column 'SepalLength': value 9.9 is outside the declared "
                                                "range [4.3, 7.9]"),
    (KEEL_IRIS.replace("7.0, ?, 5,", "7.0, ?, 5.5,"), "row 12, column 'Petals': value 5.5 is not an integer"),
    (KEEL_IRIS.replace("Iris-virginica\n", "Iris-nova\n", 1).replace("{Iris-setosa, Iris-versicolor, Iris-nova}",
                                                                       "{Iris-setosa, Iris-versicolor, Iris-virginica}"),
     "row 13, column 'Class'"),
    (KEEL_IRIS.replace("@outputs Class", "@outputs Colour"), "@outputs names 'Colour', which is not an @attribute"),
    (KEEL_IRIS.replace("real [4.3, 7.9]", "real [7.9, 4.3]"), "row 2, column 'SepalLength': range [7.9, 4.3] is empty"),
    (KEEL_IRIS.replace("real [4.3, 7.9]", "date"), "attribute type 'date' not supported"),
    (KEEL_IRIS.replace("5.1, 3.5, 1, long, Iris-setosa", "5.1, 3.5, 1, Iris-setosa"), "row 10: 4 values, expected 5"),
])
def test_bad_input_is_one_line_naming_file_row_and_column(tmp_path, body, message):
    p = tmp_path / "bad.dat"
    p.write_text(body)
    with pytest.raises(DataError) as info:
        read_dataset(p)
    assert message in str(info.value) and str(info.value).startswith(str(p)) and "\n" not in str(info.value)
