"""Every format: write then read gives identical data and schema."""

import json

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from soccerdecide.data import Dataset
from soccerdecide.data.io import read_dataset, write_dataset
from tests.data.conftest import make_dataset, seed_a_schema


@pytest.mark.parametrize("ext", [".csv", ".parquet", ".names", ".data"])
def test_roundtrip_keeps_data_schema_and_provenance(tmp_path, dataset, ext):
    path = tmp_path / f"set{ext}"
    write_dataset(dataset, path)
    back = read_dataset(path)
    assert back.equals(dataset)
    assert back.schema == dataset.schema
    assert back.provenance == dataset.provenance


def test_arff_roundtrip_features_and_labels(tmp_path):
    ds = make_dataset(bookkeeping=False)
    write_dataset(ds, tmp_path / "set.arff")
    back = read_dataset(tmp_path / "set.arff")
    assert back.equals(ds) and back.schema == ds.schema


def test_arff_leaves_out_bookkeeping_but_keeps_features(tmp_path, dataset):
    write_dataset(dataset, tmp_path / "set.arff")
    back = read_dataset(tmp_path / "set.arff")
    assert back.schema.bookkeeping == ()
    assert np.array_equal(back.X, dataset.X) and np.array_equal(back.y, dataset.y)
    text = (tmp_path / "set.arff").read_text()
    assert "@attribute current_skill {0,1,2}" in text and "episode" not in text.split("@relation")[1]


def test_csv_layout_is_figure_3_like(tmp_path, dataset):
    write_dataset(dataset, tmp_path / "set.csv")
    lines = (tmp_path / "set.csv").read_text().splitlines()
    assert lines[0] == "distance_to_ball,theta_to_ball,side,current_skill,episode,time_s,operator"
    assert len(lines) == dataset.n_rows + 1
    side = json.loads((tmp_path / "set.schema.json").read_text())
    assert side["schema"]["features"][0]["unit"] == "m"
    assert side["provenance"]["seed"] == 0


def test_c45_files_are_what_quinlans_c45_reads(tmp_path, dataset):
    write_dataset(dataset, tmp_path / "set.names")
    names = (tmp_path / "set.names").read_text().splitlines()
    assert names[1] == "0, 1, 2."
    assert "distance_to_ball: continuous." in names
    assert "side: left, right." in names
    assert "episode: ignore." in names
    first = (tmp_path / "set.data").read_text().splitlines()[0].split(",")
    assert len(first) == 3 + 3 + 1 and first[-1] in {"0", "1", "2"}


def test_unknown_values_roundtrip_where_allowed(tmp_path):
    from dataclasses import replace

    ds = make_dataset()
    ds = Dataset(ds.X.copy(), ds.y, replace(ds.schema, allow_nan=True), ds.meta, ds.provenance)
    ds.X[3, 0] = np.nan
    ds.X[5, 2] = np.nan
    for ext in (".csv", ".parquet", ".names"):
        write_dataset(ds, tmp_path / f"u{ext}")
        assert read_dataset(tmp_path / f"u{ext}").equals(ds)
    assert "?" in (tmp_path / "u.data").read_text()


def test_convert_between_all_formats_keeps_rows(tmp_path, dataset):
    write_dataset(dataset, tmp_path / "a.parquet")
    a = read_dataset(tmp_path / "a.parquet")
    write_dataset(a, tmp_path / "b.csv")
    b = read_dataset(tmp_path / "b.csv")
    write_dataset(b, tmp_path / "c.names")
    assert read_dataset(tmp_path / "c.data").equals(dataset)


floats = st.floats(allow_nan=False, allow_infinity=False, width=64)


@st.composite
def datasets(draw):
    n = draw(st.integers(0, 30))
    X = np.array([[draw(floats), draw(floats), draw(st.integers(0, 1))] for _ in range(n)],
                 dtype=np.float64).reshape(n, 3)
    y = np.array([draw(st.integers(0, 2)) for _ in range(n)], dtype=np.int64)
    ops = [draw(st.text(alphabet=st.characters(blacklist_categories=("Cs", "Cc")), max_size=8)) for _ in range(n)]
    meta = {"episode": np.array([draw(st.integers(-5, 10**12)) for _ in range(n)], dtype=np.int64),
            "time_s": np.array([draw(floats) for _ in range(n)], dtype=np.float64),
            "operator": np.array(ops, dtype=object)}
    return Dataset(X, y, seed_a_schema(), meta)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(ds=datasets(), ext=st.sampled_from([".csv", ".parquet"]))
def test_property_csv_and_parquet_roundtrip(tmp_path, ds, ext):
    path = tmp_path / f"p{ext}"
    write_dataset(ds, path)
    back = read_dataset(path)
    assert np.array_equal(back.X, ds.X) and np.array_equal(back.y, ds.y)
    assert np.array_equal(back.meta["episode"], ds.meta["episode"])
    assert np.array_equal(back.meta["time_s"], ds.meta["time_s"])
    assert list(back.meta["operator"]) == list(ds.meta["operator"])


def test_parquet_label_is_a_category_of_class_names_and_columns_carry_units(tmp_path, dataset):
    import json

    import pandas as pd
    import pyarrow as pa
    import pyarrow.parquet as pq

    path = write_dataset(dataset, tmp_path / "d.parquet")
    frame = pd.read_parquet(path)  # as another tool reads it
    assert isinstance(frame["current_skill"].dtype, pd.CategoricalDtype)
    assert list(frame["current_skill"].cat.categories) == ["FORWARD_WALK", "TURN_LEFT", "TURN_RIGHT"]
    assert frame["current_skill"].tolist() == [dataset.schema.class_names[c] for c in dataset.y]
    schema = pq.read_schema(path)
    assert schema.field("distance_to_ball").metadata[b"unit"] == b"m"
    assert schema.field("time_s").metadata[b"unit"] == b"s"
    assert json.loads(schema.field("current_skill").metadata[b"classes"]) == ["0", "1", "2"]
    np.testing.assert_array_equal(read_dataset(path).y, dataset.y)
    # the layout before (the label as class-value strings) still reads
    table = pq.read_table(path)
    old = table.set_column(table.schema.get_field_index("current_skill"), "current_skill",
                           pa.array([dataset.schema.classes[c] for c in dataset.y], type=pa.string()))
    pq.write_table(old.replace_schema_metadata(table.schema.metadata), tmp_path / "old.parquet")
    np.testing.assert_array_equal(read_dataset(tmp_path / "old.parquet").y, dataset.y)
