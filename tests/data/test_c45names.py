"""Reading C4.5 .names/.data files: the format, and one clear line naming file and line for bad input."""

import numpy as np
import pytest

from soccerdecide.data.c45names import read_cases, read_names
from soccerdecide.errors import DataError


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


GOOD = """| a comment line
yes, no.   | the classes

size: small, big.
weight: continuous.
id: ignore.
colour: discrete 3.
"""


def test_names_file_types_comments_and_data(tmp_path):
    names = read_names(write(tmp_path, "t.names", GOOD))
    assert names.class_names == ["yes", "no"]
    assert [(a.name, a.kind) for a in names.attributes] == [
        ("size", "discrete"), ("weight", "continuous"), ("id", "ignore"), ("colour", "discrete")]
    cases = read_cases(write(tmp_path, "t.data", "small, 1.5, 7, red, yes\nbig,?,8,blue,no.\n\nsmall,2,9,?,no\n"),
                       names)
    assert cases.y.tolist() == [0, 1, 1]
    size, weight, colour = cases.columns
    assert size.tolist() == [1, 2, 1]
    assert np.isnan(weight[1]) and weight[0] == 1.5
    assert colour.tolist() == [1, 2, 0]  # "discrete 3": values collected in order of appearance
    assert names.attributes[3].values == ["red", "blue"]
    assert cases.lines.tolist() == [1, 2, 4]


def test_values_are_read_as_c_float(tmp_path):
    names = read_names(write(tmp_path, "t.names", "a, b.\nx: continuous.\n"))
    cases = read_cases(write(tmp_path, "t.data", "14.23,a\n"), names)
    assert cases.columns[0][0] == float(np.float32(14.23)) != 14.23


@pytest.mark.parametrize(("text", "message"), [
    ("yes, no.\nsize: real.\n",
     "line 2: attribute 'size': unknown type 'real' (expected continuous, discrete N, ignore, or a list of "
     "at least two values)"),
    ("size: continuous.\nweight: continuous.\n",
     "line 1: missing class line: 'size:' looks like an attribute, but the file must start with the class "
     "names, e.g. 'yes, no.'"),
    ("yes, no.\nsize continuous.\n", "line 2: colon expected after attribute name 'size continuous'"),
    ("yes, no.\ncolour: discrete 1.\n",
     "line 2: attribute 'colour': illegal number of discrete values in 'discrete 1' (expected 'discrete N' "
     "with N >= 2)"),
    ("yes, no.\nsize: small,", "line 2: unexpected end of file while reading attribute 'size'"),
    ("yes, no.\nsize: small, big.\nsize: continuous.\n", "line 3: attribute 'size' is declared twice"),
])
def test_names_file_errors_name_file_and_line(tmp_path, text, message):
    p = write(tmp_path, "bad.names", text)
    with pytest.raises(DataError) as info:
        read_names(p)
    assert str(info.value) == f"{p}: {message}"


def test_empty_names_file(tmp_path):
    p = write(tmp_path, "empty.names", "| only a comment\n")
    with pytest.raises(DataError, match="empty names file: the first entry must be the class list"):
        read_names(p)


@pytest.mark.parametrize(("data", "message"), [
    ("small,1,7,red,yes\nbig,2,yes\n", "line 2: expected 5 values (4 attributes and the class), found 3"),
    ("huge,1,7,red,yes\n", "line 1: value 'huge' of attribute 'size' is not declared in t.names "
                           "(declared: small, big)"),
    ("small,1,7,red,maybe\n", "line 1: unknown class label 'maybe' (classes in t.names: yes, no)"),
    ("small,1,7,red,?\n", "line 1: the class is unknown ('?'); every case needs a class"),
    ("small,heavy,7,red,yes\n", "line 1: value 'heavy' of continuous attribute 'weight' is not a number"),
    ("small,inf,7,red,yes\n", "line 1: value 'inf' of attribute 'weight' is not finite (write ? for unknown)"),
    ("small,1,7,red,yes\nbig,1,7,blue,no\nbig,1,7,green,no\nbig,1,7,grey,no\n",
     "line 4: too many values for attribute 'colour' (declared discrete 3); 'grey' is one more"),
])
def test_data_file_errors_name_file_and_line(tmp_path, data, message):
    names = read_names(write(tmp_path, "t.names", GOOD))
    p = write(tmp_path, "t.data", data)
    with pytest.raises(DataError) as info:
        read_cases(p, names)
    assert str(info.value) == f"{p}: {message}"


# ---- what R8 refuses is refused, what it accepts is accepted (the one reader) ----------------------
def test_crlf_files_are_refused_as_the_c_program_refuses_their_classes(tmp_path):
    # R8's Space() is ' ', '\t', '\n': in "yes.\r\n" the '.' is followed by '\r', so the class
    # read is "yes.\r" and the C program prints "case 1's class of 'yes.\r' is illegal".
    names = read_names(write(tmp_path, "t.names", GOOD))
    p = tmp_path / "t.data"
    p.write_bytes(b"small,1,7,red,yes.\r\nbig,2,8,blue,no.\r\n")
    with pytest.raises(DataError) as info:
        read_cases(p, names)
    assert str(info.value) == (f"{p}: line 1: CRLF line endings: C4.5 reads the carriage return as part of the "
                               "name or value before it (so the C program refuses such a file's classes and values "
                               "as illegal); save it with LF line endings")
    crlf_names = tmp_path / "c.names"
    crlf_names.write_bytes(GOOD.replace("\n", "\r\n").encode())
    with pytest.raises(DataError, match=r"c\.names: line 1: CRLF line endings"):
        read_names(crlf_names)


def test_value_list_wrapped_onto_the_next_line_is_read_by_both_paths(tmp_path):
    from soccerdecide.data.io import read_dataset

    (tmp_path / "w.names").write_text("yes, no.\ncolour: red,\n   green, blue.\nsize: continuous.\n")
    (tmp_path / "w.data").write_text("red,1.5,yes\nblue,\n  2,no\n")
    names = read_names(tmp_path / "w.names")
    assert names.attributes[0].values == ["red", "green", "blue"]
    cases = read_cases(tmp_path / "w.data", names)
    assert cases.lines.tolist() == [1, 2] and cases.columns[0].tolist() == [1, 3]
    ds = read_dataset(tmp_path / "w.names")  # the data layer reads through the same reader
    assert ds.schema.features[0].values == ("red", "green", "blue")
    assert ds.X[:, 1].tolist() == [1.5, 2.0]


def test_short_case_is_not_read_into_the_next_line(tmp_path):
    names = read_names(write(tmp_path, "t.names", GOOD))
    p = write(tmp_path, "t.data", "small,1,7,\nred,yes\nbig,1\n")
    with pytest.raises(DataError) as info:
        read_cases(p, names)
    assert str(info.value) == f"{p}: line 3: expected 5 values (4 attributes and the class), found 2"
    p = write(tmp_path, "u.data", "small,1,7,red,yes\nbig,1,\n")
    with pytest.raises(DataError, match=r"line 2: the file ends inside a case \(2 of 5 values\)"):
        read_cases(p, names)


@pytest.mark.parametrize(("value", "ok"), [("1.5", True), ("1_5", False), ("1.5x", False), ("1e3", True)])
def test_continuous_values_are_what_strtod_reads_whole(tmp_path, value, ok):
    names = read_names(write(tmp_path, "t.names", "a, b.\nx: continuous.\n"))
    p = write(tmp_path, "t.data", f"{value},a\n")
    if ok:
        assert read_cases(p, names).columns[0][0] == float(np.float32(float(value)))
    else:
        with pytest.raises(DataError, match="is not a number"):
            read_cases(p, names)


def test_escapes_comments_and_periods_as_readname(tmp_path):
    names = read_names(write(tmp_path, "t.names", "a\\,b, c.  | classes\nx: p\\.q, r.s, t.\n"))
    assert names.class_names == ["a,b", "c"]
    assert names.attributes[0].values == ["p.q", "r.s", "t"]
    cases = read_cases(write(tmp_path, "t.data", "r.s, a\\,b | a comment\np\\.q,c.\n"), names)
    assert cases.y.tolist() == [0, 1] and cases.columns[0].tolist() == [2, 1]


PLAIN_FILES = [
    ("size: small, big.\nweight: continuous.\nid: ignore.\ncolour: discrete 3.\n",
     "small,1.5,7,red,yes\nbig,?,8,blue,no\n?,2.25,9,red,no\nbig,3,x,green,yes\n"),
    ("w: continuous.\nv: continuous.\n", "".join(f"{i * 0.37:.6g},{-i / 7:.9g},{'yes' if i % 3 else 'no'}\n"
                                                  for i in range(300))),
]


@pytest.mark.parametrize(("names_text", "data"), PLAIN_FILES)
def test_plain_files_read_column_at_a_time_give_the_line_by_line_cases(tmp_path, monkeypatch, names_text, data):
    from soccerdecide.data import c45names

    names_path = write(tmp_path, "t.names", "yes, no.\n" + names_text)
    data_path = write(tmp_path, "t.data", data)
    fast_names = read_names(names_path)
    assert c45names._plain_cases(data_path, data, fast_names) is not None
    fast = read_cases(data_path, fast_names)
    monkeypatch.setattr(c45names, "_plain_cases", lambda *args: None)
    slow_names = read_names(names_path)
    slow = read_cases(data_path, slow_names)
    assert [a.values for a in fast_names.attributes] == [a.values for a in slow_names.attributes]
    assert len(fast.columns) == len(slow.columns)
    for f, s in zip(fast.columns, slow.columns, strict=True):
        assert f.dtype == s.dtype and np.array_equal(f, s, equal_nan=True)
    assert np.array_equal(fast.y, slow.y) and np.array_equal(fast.lines, slow.lines)


@pytest.mark.parametrize("data", ["1,yes\n\n2,no\n", "1,yes\n2,\nno\n", "1,yes.\n", "1_0,yes\n", "inf,yes\n",
                                  "1,maybe\n", "1,yes | c\n", "1 ,yes\n", "x,yes\n"])
def test_files_that_are_not_plain_go_line_by_line(tmp_path, data):
    from soccerdecide.data import c45names

    names = read_names(write(tmp_path, "t.names", "yes, no.\nw: continuous.\n"))
    assert c45names._plain_cases(tmp_path / "t.data", data, names) is None
