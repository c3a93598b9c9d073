"""Bad input: one clear line naming file, row and column."""

import re

import numpy as np
import pytest

from soccerdecide.data.io import read_dataset, write_dataset
from soccerdecide.errors import DataError


def _write_then_edit(tmp_path, dataset, edit):
    path = tmp_path / "d.csv"
    write_dataset(dataset, path)
    lines = path.read_text().splitlines()
    path.write_text("\n".join(edit(lines)) + "\n")
    return path


def _error(path) -> str:
    with pytest.raises(DataError) as exc:
        read_dataset(path)
    message = str(exc.value)
    assert "\n" not in message
    return message


def test_missing_column(tmp_path, dataset):
    def drop_theta(lines):
        return [",".join(c for i, c in enumerate(line.split(",")) if i != 1) for line in lines]

    path = _write_then_edit(tmp_path, dataset, drop_theta)
    assert _error(path) == f"{path}, row 1, column 'theta_to_ball': missing column 'theta_to_ball'"


def test_extra_column(tmp_path, dataset):
    path = _write_then_edit(tmp_path, dataset, lambda ls: [ls[0] + ",speed"] + [x + ",1" for x in ls[1:]])
    assert _error(path) == f"{path}, row 1, column 'speed': extra column 'speed' not in the schema"


def test_non_numeric_value(tmp_path, dataset):
    def corrupt(lines):
        cells = lines[5].split(",")
        cells[1] = "abc"
        lines[5] = ",".join(cells)
        return lines

    path = _write_then_edit(tmp_path, dataset, corrupt)
    assert _error(path) == f"{path}, row 6, column 'theta_to_ball': 'abc' is not a number"


@pytest.mark.parametrize("token,reason", [("nan", "missing or NaN value not allowed"),
                                          ("", "missing or NaN value not allowed"),
                                          ("inf", "infinite value not allowed"),
                                          ("-inf", "infinite value not allowed")])
def test_nan_and_inf_where_not_allowed(tmp_path, dataset, token, reason):
    def corrupt(lines):
        cells = lines[3].split(",")
        cells[0] = token
        lines[3] = ",".join(cells)
        return lines

    path = _write_then_edit(tmp_path, dataset, corrupt)
    assert _error(path) == f"{path}, row 4, column 'distance_to_ball': {reason}"


def test_unknown_label(tmp_path, dataset):
    def corrupt(lines):
        cells = lines[7].split(",")
        cells[3] = "7"
        lines[7] = ",".join(cells)
        return lines

    path = _write_then_edit(tmp_path, dataset, corrupt)
    assert _error(path) == f"{path}, row 8, column 'current_skill': unknown label '7' (expected one of 0, 1, 2)"


def test_undeclared_discrete_value(tmp_path, dataset):
    def corrupt(lines):
        cells = lines[2].split(",")
        cells[2] = "middle"
        lines[2] = ",".join(cells)
        return lines

    path = _write_then_edit(tmp_path, dataset, corrupt)
    assert _error(path) == f"{path}, row 3, column 'side': unknown value 'middle' (expected one of left, right)"


def test_empty_file(tmp_path):
    path = tmp_path / "empty.csv"
    path.write_text("")
    assert _error(path) == f"{path}: empty file (no header row)"


def test_empty_c45_data_file(tmp_path, dataset):
    write_dataset(dataset, tmp_path / "e.names")
    (tmp_path / "e.data").write_text("")
    assert _error(tmp_path / "e.data") == f"{tmp_path / 'e.data'}: empty file"


def test_header_only_file_is_an_empty_dataset(tmp_path, dataset):
    path = _write_then_edit(tmp_path, dataset, lambda ls: ls[:1])
    assert read_dataset(path).n_rows == 0


def test_missing_file_and_unknown_extension(tmp_path):
    assert _error(tmp_path / "nope.csv") == f"{tmp_path / 'nope.csv'}: no such file"
    (tmp_path / "x.xlsx").write_text("a")
    assert re.fullmatch(r".*x\.xlsx: unknown file type '\.xlsx' \(known: .*\)", _error(tmp_path / "x.xlsx"))


def test_c45_data_row_with_wrong_number_of_values(tmp_path, dataset):
    write_dataset(dataset, tmp_path / "w.names")
    lines = (tmp_path / "w.data").read_text().splitlines()
    lines[4] = lines[4] + ",9"
    (tmp_path / "w.data").write_text("\n".join(lines) + "\n")
    assert _error(tmp_path / "w.data") == (f"{tmp_path / 'w.data'}: line 5: expected 7 values (6 attributes and the class), "
                                          "found 8")


def test_arff_unknown_label(tmp_path):
    from tests.data.conftest import make_dataset

    write_dataset(make_dataset(bookkeeping=False), tmp_path / "a.arff")
    text = (tmp_path / "a.arff").read_text().splitlines()
    i = text.index("@data") + 1
    text[i] = text[i].rsplit(",", 1)[0] + ",9"
    (tmp_path / "a.arff").write_text("\n".join(text) + "\n")
    assert _error(tmp_path / "a.arff") == (f"{tmp_path / 'a.arff'}, row {i + 1}, column 'current_skill': "
                                          "unknown label '9' (expected one of 0, 1, 2)")


def test_parquet_that_is_not_parquet(tmp_path):
    (tmp_path / "bad.parquet").write_bytes(b"not parquet at all")
    assert _error(tmp_path / "bad.parquet").startswith(f"{tmp_path / 'bad.parquet'}: not a readable Parquet file")


def test_plain_csv_without_sidecar_is_read_with_inferred_schema(tmp_path):
    path = tmp_path / "plain.csv"
    path.write_text("Distance to ball,Theta to ball,CurrentSkill\n0.68,74.3,0\n0.67,73.6,1\n0.66,74.6,1\n")
    ds = read_dataset(path)
    assert ds.feature_names == ["Distance to ball", "Theta to ball"]
    assert ds.schema.label == "CurrentSkill" and ds.classes == ["0", "1"]
    assert np.array_equal(ds.y, [0, 1, 1])
