"""The c45 command's fast reader and tree writers give what the exact ones give.

`fastread.read_cases` (pyarrow) must return the same cases as `data.c45names.read_cases` on every
plain file, and on anything else (comments, blank lines, a final period, bad values) fall back so
that the user sees the exact reader's one-line error. `treejson` must write the same bytes as
`tree_to_json` through `json.dumps` and the model file's indented writer.
"""

from __future__ import annotations

import json
import random

import numpy as np
import pytest

from soccerdecide.data.c45names import read_cases as read_exact
from soccerdecide.data.c45names import read_names
from soccerdecide.errors import DataError
from soccerdecide.learn.c45 import fastread, treejson
from soccerdecide.learn.c45.export import tree_to_json
from soccerdecide.learn.c45.report import internal_matrix, tree_attributes
from soccerdecide.learn.c45.tree import GrowOptions, grow_tree
from soccerdecide.modelfile import dumps_model

NAMES = "yes, no, maybe.\n\na: continuous.\ncolour: red, green, blue.\nid: ignore.\nsize: discrete 4.\nb: continuous.\n"


def _write(tmp_path, rows: list[str], names: str = NAMES):
    (tmp_path / "s.names").write_text(names)
    (tmp_path / "s.data").write_text("".join(r + "\n" for r in rows))
    return tmp_path / "s"


def _plain_rows(n: int, seed: int = 0) -> list[str]:
    rng = random.Random(seed)
    rows = []
    for i in range(n):
        a = "?" if rng.random() < 0.05 else repr(rng.uniform(-1e3, 1e3))
        colour = rng.choice(["red", "green", "blue", "?"])
        size = rng.choice(["s", "m", "l"]) if i > 10 else "xl"
        b = rng.choice(["1e-7", "3", "-0.25", "12345678.9", ".5", "7.", "?"])
        rows.append(f"{a},{colour},row{i},{size},{b},{rng.choice(['yes', 'no', 'maybe'])}")
    return rows


def _same(a, b) -> None:
    assert len(a.columns) == len(b.columns)
    for x, y in zip(a.columns, b.columns, strict=True):
        assert x.dtype == y.dtype and np.array_equal(x, y, equal_nan=True)
    assert np.array_equal(a.y, b.y) and np.array_equal(a.lines, b.lines)


@pytest.fixture
def small_files_too(monkeypatch):
    monkeypatch.setattr(fastread, "MIN_BYTES", 0)


def test_plain_file_through_pyarrow_equals_the_exact_reader(tmp_path, small_files_too) -> None:
    stem = _write(tmp_path, _plain_rows(3000))
    names_fast, names_exact = read_names(f"{stem}.names"), read_names(f"{stem}.names")
    fast = fastread._arrow_cases(stem.with_suffix(".data"), names_fast)
    assert fast is not None, "a plain file must take the pyarrow path"
    _same(fast, read_exact(f"{stem}.data", names_exact))
    # `discrete 4` collects its values in order of first appearance, as the exact reader does
    assert [a.values for a in names_fast.attributes] == [a.values for a in names_exact.attributes]
    assert names_fast.attributes[3].values[0] == "xl" and len(names_fast.attributes[3].values) == 4


def test_big_file_takes_the_fast_path_by_default(tmp_path) -> None:
    stem = _write(tmp_path, _plain_rows(30000, seed=1))
    assert stem.with_suffix(".data").stat().st_size >= fastread.MIN_BYTES
    names = read_names(f"{stem}.names")
    assert fastread._arrow_cases(stem.with_suffix(".data"), names) is not None
    _same(fastread.read_cases(f"{stem}.data", read_names(f"{stem}.names")),
          read_exact(f"{stem}.data", read_names(f"{stem}.names")))


@pytest.mark.parametrize("bad_row", [
    "1.5,red,x,s,2,yes.",          # a final period: R8 reads the class 'yes'
    "1.5,red,x,s,2,yes | comment",  # a comment
    "1.5, red,x,s,2,yes",          # white space
    "",                             # a blank line
    "1.5,red,x,s,2,perhaps",       # an undeclared class
    "1.5,red,x,s,2,?",              # an unknown class
    "nan,red,x,s,2,yes",            # not finite
    "1e999,red,x,s,2,yes",          # not finite either
    "1_0,red,x,s,2,yes",            # C's strtod reads no underscores
    "abc,red,x,s,2,yes",            # not a number
    "1.5,purple,x,s,2,yes",         # an undeclared value
    "1.5,red,x,huge,2,yes",         # a fifth value for 'discrete 4'
    "1.5,red,x,s,2",                # a value short
    "1.5,red,x,s,2,yes,no",         # a value too many
    "1.5,red,x,s,\"2\",yes",        # a quote is part of the value in R8
    "1.5,red,x,s,2,",               # a case continued on the next line
])
def test_anything_not_plain_reads_as_the_exact_reader_reads_it(tmp_path, small_files_too, bad_row) -> None:
    rows = _plain_rows(200)
    rows.insert(57, bad_row)
    stem = _write(tmp_path, rows)
    try:
        expected = read_exact(f"{stem}.data", read_names(f"{stem}.names"))
    except DataError as exc:
        with pytest.raises(DataError) as got:
            fastread.read_cases(f"{stem}.data", read_names(f"{stem}.names"))
        assert str(got.value) == str(exc)
        assert "line 58" in str(exc) or "lines 58" in str(exc)
        return
    _same(fastread.read_cases(f"{stem}.data", read_names(f"{stem}.names")), expected)


def test_missing_file_gives_the_exact_error(tmp_path) -> None:
    (tmp_path / "s.names").write_text(NAMES)
    with pytest.raises(DataError, match="not found"):
        fastread.read_cases(tmp_path / "s.data", read_names(tmp_path / "s.names"))


def _tree(tmp_path, rows: int = 4000):
    stem = _write(tmp_path, _plain_rows(rows, seed=3))
    names = read_names(f"{stem}.names")
    cases = read_exact(f"{stem}.data", names)
    tree = grow_tree(internal_matrix(names, cases), cases.y, tree_attributes(names), list(names.class_names),
                     GrowOptions(subset=True))
    return tree.root


def test_node_lists_are_written_as_the_generic_writers_write_them(tmp_path) -> None:
    root = _tree(tmp_path)
    kinds = {n.kind for n in root.iter_nodes()}
    assert len(kinds) >= 3, "the tree should hold leaves, cuts and discrete/subset tests"
    root.soft = (float(root.cut) - 0.5, float(root.cut) + 0.25) if root.kind == 2 else None
    nodes = tree_to_json(root)
    assert treejson.compact(root) == json.dumps(nodes, separators=(",", ":"))
    texts = treejson.NodeTexts(root)
    assert treejson.compact(texts) == json.dumps(nodes, separators=(",", ":"))
    doc = {"a": 1, "model": {"x": [1.5], "tree": "PLACEHOLDER"}}
    made = treejson.splice(dumps_model(doc), "PLACEHOLDER", lambda depth: treejson.indented(texts, depth))
    assert made == dumps_model({"a": 1, "model": {"x": [1.5], "tree": nodes}})


def test_a_value_json_cannot_hold_goes_the_generic_way(tmp_path) -> None:
    root = _tree(tmp_path, 500)
    root.gain = float("inf")
    assert treejson.compact(root) is None
    assert treejson.indented(root, 2) is None


def test_fast_reader_imports_neither_pandas_nor_pyarrow_compute(tmp_path) -> None:
    """pyarrow's own array conversions go through pandas: the c45 command must not pay its import."""
    import subprocess
    import sys

    stem = _write(tmp_path, _plain_rows(30000, seed=2))
    probe = ("import sys; from pathlib import Path; from soccerdecide.data.c45names import read_names; "
             "from soccerdecide.learn.c45 import fastread; "
             f"assert fastread._arrow_cases(Path({str(stem) + '.data'!r}), read_names({str(stem) + '.names'!r})) "
             "is not None; print(sorted(m for m in ('pandas', 'pyarrow.compute', 'sklearn') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
