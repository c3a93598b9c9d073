"""Nothing is lost on reruns or full disks, and files get the mode the umask says.

The recorder refuses to replace an output or a journal unless told to, resumes a journal, survives a
write that fails half-way through a row (an injected ENOSPC, and a real full tmpfs in
tests/humanoid/test_collect_reruns.py), and a journal cut mid-row is recovered with the cut row
dropped and counted. A CSV cut inside its last line is reported, never read silently.
"""

from __future__ import annotations

import errno
import os
import stat
from pathlib import Path

import numpy as np
import pytest

from soccerdecide.atomicio import atomic_write, current_umask
from soccerdecide.cli import main
from soccerdecide.data import recorder as recorder_module
from soccerdecide.data.csvio import read_csv_counted
from soccerdecide.data.io import read_dataset, write_dataset
from soccerdecide.data.recorder import RowRecorder, journal_path, read_journal
from soccerdecide.errors import DataError, SoccerdecideError
from soccerdecide.modelfile import write_model_file
from soccerdecide.soccer2d.server.logs.rcg import LogFile
from tests.data.conftest import make_dataset
from tests.faults import FullDisk


def mode(path: Path) -> int:
    return stat.S_IMODE(os.stat(path).st_mode)


def append_rows(rec: RowRecorder, ds, rows: range) -> None:
    for i in rows:
        rec.append(ds.X[i], ds.y[i], {k: v[i] for k, v in ds.meta.items()})


def killed_run(out: Path, ds, rows: int) -> Path:
    """A run that logged `rows` rows of `ds` to `out` and was killed: its journal is all that is left."""
    rec = RowRecorder(out, ds.schema, ds.provenance)
    append_rows(rec, ds, range(rows))
    rec.abandon()
    return journal_path(out)


@pytest.fixture
def umask():
    """Set the process umask for one test (and put the old one back)."""
    old = os.umask(0o022)
    os.umask(old)

    def set_mask(mask: int) -> None:
        os.umask(mask)

    yield set_mask
    os.umask(old)


# ---------------------------------------------------------------- file modes

@pytest.mark.parametrize("mask", [0o022, 0o077, 0o002, 0o027])
def test_every_writer_honours_the_umask(tmp_path, umask, mask):
    umask(mask)
    assert current_umask() == mask
    expected = 0o666 & ~mask
    ds = make_dataset(n=5)
    written = []
    for name in ("d.csv", "d.parquet", "d.arff", "c.names"):
        write_dataset(ds, tmp_path / name)
    written += [tmp_path / n for n in ("d.csv", "d.schema.json", "d.parquet", "d.arff", "c.names", "c.data")]
    write_model_file(tmp_path / "m.json", "x", {}, kind_version=1, feature_names=[], label_names=[])
    written.append(tmp_path / "m.json")
    log = LogFile(tmp_path / "g.rcg")
    log.write_line("ULG6")
    log.close()
    written.append(tmp_path / "g.rcg")
    rec = RowRecorder(tmp_path / "r.parquet", ds.schema, ds.provenance)
    append_rows(rec, ds, range(2))
    written += [journal_path(tmp_path / "r.parquet"), tmp_path / "r.parquet.partial.schema.json"]
    assert {p.name: mode(p) for p in written} == {p.name: expected for p in written}
    rec.close()
    assert mode(tmp_path / "r.parquet") == expected


def test_replacing_a_file_keeps_its_mode(tmp_path, umask):
    umask(0o022)
    target = tmp_path / "m.json"
    target.write_text("old")
    os.chmod(target, 0o640)
    with atomic_write(target) as fh:
        fh.write("new")
    assert target.read_text() == "new" and mode(target) == 0o640



def test_the_one_atomic_writer_gzips_reproducibly_and_treats_logs_like_every_file(tmp_path, umask):
    """Game logs go through the same writer as everything else: gzip with mtime 0 (same content, same
    bytes), the umask's mode for a new file, the old mode kept when one is replaced, nothing on discard."""
    import gzip

    from soccerdecide.atomicio import AtomicFile

    umask(0o027)
    for name in ("a.rcg.gz", "b.rcg.gz"):
        log = LogFile(tmp_path / name)
        log.write_line("ULG6")
        log.write_line("(show 1)")
        log.close()
        assert log.closed
    a, b = (tmp_path / "a.rcg.gz").read_bytes(), (tmp_path / "b.rcg.gz").read_bytes()
    assert a == b and gzip.decompress(a) == b"ULG6\n(show 1)\n" and mode(tmp_path / "a.rcg.gz") == 0o640
    os.chmod(tmp_path / "a.rcg.gz", 0o600)
    out = AtomicFile(tmp_path / "a.rcg.gz", "wb", compress=True)
    out.file.write(b"other")
    assert (tmp_path / "a.rcg.gz").read_bytes() == a  # nothing visible before the commit
    out.commit()
    assert gzip.decompress((tmp_path / "a.rcg.gz").read_bytes()) == b"other" and mode(tmp_path / "a.rcg.gz") == 0o600
    log = LogFile(tmp_path / "b.rcg.gz")
    log.write_line("half a game")
    log.abort()
    assert (tmp_path / "b.rcg.gz").read_bytes() == b and not list(tmp_path.glob(".tmp-*"))
    with pytest.raises(ValueError, match="mode 'w' or 'wb'"):
        AtomicFile(tmp_path / "c.txt", "a")

def test_a_folder_as_the_target_is_one_line(tmp_path):
    (tmp_path / "out.csv").mkdir()
    with pytest.raises(SoccerdecideError) as err, atomic_write(tmp_path / "out.csv") as fh:
        fh.write("x")  # pragma: no cover
    assert str(err.value) == f"{tmp_path / 'out.csv'}: is a folder, not a file (give a file name)"
    with pytest.raises(DataError, match="is a folder: give a file name to write"):
        write_dataset(make_dataset(n=3), tmp_path / "out.csv")
    assert not (tmp_path / "out.schema.json").exists()  # nothing half written beside it


# ---------------------------------------------------------------- reruns

def test_the_recorder_never_replaces_an_output_or_journal_unasked(tmp_path):
    ds = make_dataset(n=10)
    out = tmp_path / "run.csv"
    rec = RowRecorder(out, ds.schema, ds.provenance)
    append_rows(rec, ds, range(4))  # ... and the process is killed: the journal stays
    rec.abandon()
    with pytest.raises(DataError) as err:
        RowRecorder(out, ds.schema, ds.provenance)
    assert str(err.value) == (f"{out}: its journal run.csv.partial.csv is there: an earlier run was interrupted; "
                              "give --resume to continue it, or --overwrite to start again (its rows are then lost)")
    assert read_dataset(journal_path(out)).n_rows == 4  # untouched
    resumed = RowRecorder(out, ds.schema, ds.provenance, resume=True)
    assert (resumed.resumed_rows, resumed.dropped_rows) == (4, 0)
    append_rows(resumed, ds, range(4, 10))
    assert resumed.close().equals(ds)
    with pytest.raises(DataError, match=r"run.csv: already exists: give --overwrite to replace it"):
        RowRecorder(out, ds.schema, ds.provenance)
    again = RowRecorder(out, ds.schema, ds.provenance, overwrite=True)
    append_rows(again, ds, range(2))
    assert again.close().n_rows == 2


def test_a_journal_cut_mid_row_is_recovered_with_the_cut_row_dropped_and_counted(tmp_path, capsys):
    ds = make_dataset(n=9)
    out = tmp_path / "cut.parquet"
    journal = killed_run(out, ds, 6)
    journal.write_bytes(journal.read_bytes()[:-7])  # the process died while writing row 6
    back, dropped = read_journal(journal)
    assert (back.n_rows, dropped) == (5, 1) and np.array_equal(back.X, ds.X[:5])
    assert main(["data", "convert", str(journal), str(out)]) == 0
    printed = capsys.readouterr().out
    assert "dropped 1 cut-off last row (the run stopped while writing it), kept the 5 complete rows" in printed
    assert read_dataset(out).n_rows == 5
    out.unlink()
    resumed = RowRecorder(out, ds.schema, ds.provenance, resume=True)
    assert (resumed.resumed_rows, resumed.dropped_rows) == (5, 1)
    append_rows(resumed, ds, range(5, 9))
    assert resumed.close().equals(ds)  # appended rows start on a line of their own


def test_data_info_on_a_missing_file_names_its_journal(tmp_path, capsys):
    ds = make_dataset(n=4)
    out = tmp_path / "x.csv"
    killed_run(out, ds, 3)
    assert main(["data", "info", str(out)]) == 2
    err = capsys.readouterr().err
    assert err == (f"soccerdecide: error: {out}: no such file, but its journal x.csv.partial.csv is there (a run "
                   f"that wrote it was interrupted): recover it with `soccerdecide data convert "
                   f"{journal_path(out)} {out}`, or continue the run with --resume\n")


# ---------------------------------------------------------------- full disk

def test_a_full_disk_is_one_line_and_the_journal_stays_recoverable(tmp_path, monkeypatch):
    ds = make_dataset(n=40)
    out = tmp_path / "full.parquet"
    rec = RowRecorder(out, ds.schema, ds.provenance)
    append_rows(rec, ds, range(3))
    monkeypatch.setattr(recorder_module.os, "write", FullDisk(room=100))  # about a row and a half
    with pytest.raises(DataError) as err:
        append_rows(rec, ds, range(3, 40))
    journal = journal_path(out)
    logged = rec.rows
    assert str(err.value) == (f"{journal}: cannot write the journal (No space left on device); the {logged} rows "
                              f"logged so far are kept in it: recover them with `soccerdecide data convert {journal} "
                              f"{out}`, or continue the run with --resume")
    with pytest.raises(DataError, match="no more rows are logged"):
        append_rows(rec, ds, range(39, 40))
    with pytest.raises(DataError, match="the journal could not be written"):
        rec.close()  # the journal is not converted, not removed
    monkeypatch.undo()
    back, dropped = read_journal(journal)
    assert (back.n_rows, dropped) == (logged, 1) and np.array_equal(back.X, ds.X[:logged])
    assert not out.exists()


def test_a_full_disk_when_writing_the_final_file_keeps_the_journal(tmp_path, monkeypatch):
    ds = make_dataset(n=8)
    out = tmp_path / "f.csv"
    rec = RowRecorder(out, ds.schema, ds.provenance)
    append_rows(rec, ds, range(8))

    def no_space(*args, **kwargs):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(recorder_module, "write_dataset", no_space)
    with pytest.raises(DataError) as err:
        rec.close()
    assert str(err.value).startswith(f"{out}: cannot write the dataset (No space left on device); the 8 rows are "
                                     "kept in the journal f.csv.partial.csv: recover them with")
    assert read_dataset(journal_path(out)).n_rows == 8


# ---------------------------------------------------------------- a CSV cut inside its last line

def test_a_csv_cut_inside_its_last_line_is_reported(tmp_path):
    ds = make_dataset(n=6)
    path = tmp_path / "d.csv"
    write_dataset(ds, path)
    whole = path.read_bytes()
    path.write_bytes(whole[:-5])  # "...,expert (simula" : still parses, with a wrong value
    with pytest.raises(DataError) as err:
        read_dataset(path)
    assert str(err.value) == (f"{path}, row 7: the last line is cut off (the file ends inside this row, without a "
                              "newline: truncated?)")
    path.write_bytes(whole[:-1])  # only the final newline missing: still cut (our files always end with one)
    with pytest.raises(DataError, match="row 7: the last line is cut off"):
        read_dataset(path)
    plain = tmp_path / "plain.csv"  # a hand-made CSV without a sidecar and without a final newline is fine ...
    plain.write_text("a,b,label\n1,2,x\n3,4,y")
    assert read_csv_counted(plain)[0].n_rows == 2
    plain.write_text("a,b,label\n1,2,x\n3,4")  # ... unless its last line is short
    with pytest.raises(DataError, match=r"plain.csv, row 3: the last line is cut off"):
        read_dataset(plain)
