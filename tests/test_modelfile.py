"""The versioned JSON envelope of every model file."""

import json

import pytest
from hypothesis import given
from hypothesis import strategies as st

from soccerdecide.errors import ModelFileError
from soccerdecide.modelfile import FORMAT_VERSION, read_model_file, write_model_file


def _write(tmp_path, **kw):
    args = dict(kind_version=1, feature_names=["a", "b"], label_names=["x", "y"], domain=None)
    args.update(kw)
    return write_model_file(tmp_path / "m.json", "frbcs", {"rules": [[1, 2, 0.5]]}, **args)


def test_roundtrip_and_same_bytes(tmp_path):
    p = _write(tmp_path)
    first = p.read_bytes()
    doc = read_model_file(p, expected_kind="frbcs", supported_kind_version=1)
    assert doc["model"] == {"rules": [[1, 2, 0.5]]} and doc["feature_names"] == ["a", "b"]
    assert _write(tmp_path).read_bytes() == first


def test_broken_file(tmp_path):
    p = tmp_path / "m.json"
    p.write_text('{"format": "soccerdecide-model", ')
    with pytest.raises(ModelFileError, match=r"m.json: not a valid model file \(JSON error at line 1"):
        read_model_file(p)


def test_newer_format_or_kind_version(tmp_path):
    p = _write(tmp_path)
    doc = json.loads(p.read_text())
    doc["format_version"] = FORMAT_VERSION + 1
    p.write_text(json.dumps(doc))
    with pytest.raises(ModelFileError, match="written by a newer soccerdecide"):
        read_model_file(p)
    p = _write(tmp_path, kind_version=3)
    with pytest.raises(ModelFileError, match="'frbcs' model version 3 is newer than this soccerdecide supports"):
        read_model_file(p, supported_kind_version=1)


def test_wrong_kind_and_not_a_model(tmp_path):
    p = _write(tmp_path)
    with pytest.raises(ModelFileError, match="holds a 'frbcs' model, expected 'c45'"):
        read_model_file(p, expected_kind="c45")
    (tmp_path / "o.json").write_text("[1, 2]")
    with pytest.raises(ModelFileError, match="not a soccerdecide model file"):
        read_model_file(tmp_path / "o.json")
    with pytest.raises(ModelFileError, match="no such model file"):
        read_model_file(tmp_path / "none.json")


def test_non_finite_numbers_are_refused(tmp_path):
    with pytest.raises(ModelFileError, match=r"non-finite number at model.w"):
        write_model_file(tmp_path / "n.json", "frbcs", {"w": float("nan")}, kind_version=1,
                         feature_names=[], label_names=[])


_json_values = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=False, allow_infinity=False) | st.text(),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=5), inner, max_size=4),
    max_leaves=30)


@given(st.dictionaries(st.text(max_size=5), _json_values, max_size=5))
def test_dumps_model_writes_what_json_dumps_writes(doc):
    from soccerdecide.modelfile import dumps_model

    assert dumps_model(doc) == json.dumps(doc, indent=1, allow_nan=False) + "\n"
