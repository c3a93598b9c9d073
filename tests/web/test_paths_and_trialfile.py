"""Data-folder confinement of browser-given names, and the trial file format's bad inputs."""

from __future__ import annotations

import json

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from soccerdecide.errors import DataError
from soccerdecide.web.paths import PathError, resolve_in_folder, slug
from soccerdecide.web.trialfile import COLUMNS, read_trial


@pytest.mark.parametrize(("name", "error"), [
    ("", "file name is empty"),
    ("   ", "file name is empty"),
    ("..", "file name '..' leaves the data folder ('..' is not allowed)"),
    ("sub\\..\\..\\x.csv", "file name 'sub\\..\\..\\x.csv' leaves the data folder ('..' is not allowed)"),
    ("\\\\server\\share\\x.csv", "file name '\\\\server\\share\\x.csv' is an absolute path (give a name inside the data folder)"),
    ("D:x.csv", "file name 'D:x.csv' is an absolute path (give a name inside the data folder)"),
    ("a\x00b.csv", "file name 'a\\x00b.csv' contains control characters"),
    ("x" * 201, "file name is longer than 200 characters"),
    (".", "file name '.' names no file"),
    ("sub", "file name 'sub' is a folder, not a file"),
    ("link.csv", "file name 'link.csv' leaves the data folder (through a symbolic link)"),
])
def test_names_that_are_refused(tmp_path, name, error):
    root = tmp_path / "data"
    (root / "sub").mkdir(parents=True)
    (root / "link.csv").symlink_to(tmp_path / "elsewhere.csv")
    with pytest.raises(PathError) as exc:
        resolve_in_folder(root, name)
    assert str(exc.value) == error


def test_names_that_stay_inside(tmp_path):
    root = tmp_path / "data"
    (root / "sub").mkdir(parents=True)
    (root / "inner").symlink_to(root / "sub", target_is_directory=True)
    assert resolve_in_folder(root, "a.csv") == (root / "a.csv").resolve()
    assert resolve_in_folder(root, "./sub/./b.csv") == (root / "sub" / "b.csv").resolve()
    assert resolve_in_folder(root, "inner/c.csv") == (root / "sub" / "c.csv").resolve()  # link inside: fine
    assert resolve_in_folder(root, "new/d.csv") == (root / "new" / "d.csv").resolve()


def test_slug():
    assert slug("Ann Lee / team 2") == "Ann-Lee-team-2"
    assert slug("../..") == "operator"


def _write(tmp_path, meta: dict, rows: list[str]):
    (tmp_path / "t.json").write_text(json.dumps(meta))
    (tmp_path / "t.csv").write_text("\n".join([",".join(COLUMNS), *rows]) + "\n")
    return tmp_path / "t.json"


GOOD_META = {"format": "soccerdecide-trainer-trial", "format_version": 1, "trajectory": "t.csv"}
ROW = "0,0.0,1.0,2.0,0.5,3.0,4.0,0,0,,1.0,2.0,0.5,3.0,4.0,1,0,{skill}"


def test_read_trial_bad_files(tmp_path):
    with pytest.raises(DataError, match=r"t.json: cannot read \(No such file or directory\)$"):
        read_trial(tmp_path / "t.json")
    (tmp_path / "t.json").write_text("{oops")
    with pytest.raises(DataError, match=r"t.json: not JSON \(Expecting property name enclosed in double quotes at line 1\)$"):
        read_trial(tmp_path / "t.json")
    p = _write(tmp_path, {"format": "model"}, [])
    with pytest.raises(DataError, match=r't.json: not a Trainer trial file \(expected "format": "soccerdecide-trainer-trial"\)$'):
        read_trial(p)
    p = _write(tmp_path, {**GOOD_META, "format_version": 2}, [])
    with pytest.raises(DataError, match=r"t.json: trial format version 2 is not supported \(this version reads 1\)$"):
        read_trial(p)
    p = _write(tmp_path, GOOD_META, [ROW.format(skill="0")])
    with pytest.raises(DataError, match=r"t.csv: trajectory has no final row \(empty 'skill'\)$"):
        read_trial(p)
    p = _write(tmp_path, GOOD_META, [ROW.format(skill=""), ROW.format(skill="")])
    with pytest.raises(DataError, match=r"t.csv: only the final row may have an empty 'skill'$"):
        read_trial(p)
    p = _write(tmp_path, GOOD_META, [ROW.format(skill="9"), ROW.format(skill="")])
    with pytest.raises(DataError, match=r"t.csv, row 2: bad trajectory row \(9 is not a valid Skill\)$"):
        read_trial(p)
    (tmp_path / "t.csv").write_text("cycle,time_s\n0,0.0\n")
    with pytest.raises(DataError, match=r"t.csv, row 1: trajectory header is not cycle,time_s,x,"):
        read_trial(p)


def test_read_trial_good_file(tmp_path):
    p = _write(tmp_path, {**GOOD_META, "success": False}, [ROW.format(skill="0"), ROW.format(skill="")])
    rec = read_trial(p)
    assert rec.result.cycles == 0 and len(rec.result.trace) == 1 and rec.result.start.ball == (3.0, 4.0)

_NAME_PARTS = st.sampled_from(["..", ".", "a", "b.csv", "out", "in", "", "C:", "~", "x y", "\\", "/"])


@settings(max_examples=300, deadline=None)
@given(parts=st.lists(_NAME_PARTS, min_size=1, max_size=6), sep=st.sampled_from(["/", "\\"]),
       lead=st.sampled_from(["", "/", "\\", "C:\\", "\\\\"]))
def test_every_accepted_name_lies_inside_the_folder(tmp_path_factory, parts, sep, lead):
    base = tmp_path_factory.getbasetemp() / "prop"
    root = base / "data"
    if not root.exists():
        (root / "in").mkdir(parents=True)
        (base / "outside").mkdir()
        (root / "out").symlink_to(base / "outside", target_is_directory=True)
    name = lead + sep.join(parts)
    try:
        target = resolve_in_folder(root, name)
    except PathError:
        return
    real = root.resolve()
    assert real in target.parents
    assert not target.is_dir()
    assert ".." not in name.replace("\\", "/").split("/")
