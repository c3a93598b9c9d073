"""Nothing is lost: atomic writes survive SIGKILL, recorders keep every row logged."""

import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

from soccerdecide.data.io import read_dataset, write_dataset
from soccerdecide.data.recorder import RowRecorder, journal_path
from soccerdecide.errors import DataError
from tests.data.conftest import make_dataset, seed_a_schema

WRITER = textwrap.dedent("""
    import sys
    sys.path.insert(0, {root!r})
    from tests.data.conftest import make_dataset
    from soccerdecide.data.io import write_dataset
    ds = make_dataset(n=400_000, seed=1)
    print("ready", flush=True)
    write_dataset(ds, sys.argv[1])
""")


@pytest.mark.slow
@pytest.mark.parametrize("ext", [".csv", ".parquet"])
def test_sigkill_during_a_large_write_never_leaves_a_half_file(tmp_path, ext):
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    target = tmp_path / f"big{ext}"
    old = make_dataset(n=10)
    write_dataset(old, target)  # an older complete version is already there
    before = target.read_bytes()
    proc = subprocess.Popen([sys.executable, "-c", WRITER.format(root=root), str(target)],
                            stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "ready"
    deadline = time.time() + 60
    while time.time() < deadline:  # wait until the temporary file exists and has data in it
        tmps = [p for p in tmp_path.iterdir() if p.name.startswith(f".tmp-big{ext}") and p.stat().st_size > 0]
        if tmps:
            break
        time.sleep(0.005)
    assert tmps, "the writer never started writing"
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert proc.returncode == -signal.SIGKILL
    assert target.read_bytes() == before  # the final name still holds the old, complete file
    assert read_dataset(target).equals(old)


def test_recorder_appends_and_flushes_each_row(tmp_path):
    ds = make_dataset(n=12)
    out = tmp_path / "log.parquet"
    rec = RowRecorder(out, ds.schema, ds.provenance)
    for i in range(5):
        rec.append(ds.X[i], ds.y[i], {k: v[i] for k, v in ds.meta.items()})
    # before close, the journal is already a complete readable dataset of 5 rows
    partial = read_dataset(journal_path(out))
    assert partial.n_rows == 5 and np.array_equal(partial.X, ds.X[:5])
    for i in range(5, 12):
        rec.append(ds.X[i], ds.y[i], {k: v[i] for k, v in ds.meta.items()})
    final = rec.close()
    assert final.n_rows == 12
    back = read_dataset(out)
    assert back.equals(ds) and back.provenance == ds.provenance
    assert not journal_path(out).exists()


def test_recorder_keeps_rows_when_the_run_is_interrupted(tmp_path):
    ds = make_dataset(n=8)
    out = tmp_path / "run.csv"
    with pytest.raises(KeyboardInterrupt), RowRecorder(out, ds.schema, ds.provenance) as rec:
        for i in range(3):
            rec.append(ds.X[i], ds.y[i], {k: v[i] for k, v in ds.meta.items()})
        raise KeyboardInterrupt
    assert read_dataset(out).n_rows == 3


def test_recorder_journal_survives_a_killed_process_and_converts(tmp_path):
    ds = make_dataset(n=6)
    out = tmp_path / "k.parquet"
    rec = RowRecorder(out, ds.schema, ds.provenance)
    for i in range(4):
        rec.append(ds.X[i], ds.y[i], {k: v[i] for k, v in ds.meta.items()})
    # simulate a SIGKILL: the process never calls close(); the journal is what remains
    journal = journal_path(out)
    write_dataset(read_dataset(journal), out)
    assert read_dataset(out).n_rows == 4


def test_recorder_refuses_unwritable_output(tmp_path):
    with pytest.raises(DataError, match="folder .* does not exist"):
        RowRecorder(tmp_path / "no" / "such.parquet", seed_a_schema(), make_dataset().provenance)
    with pytest.raises(DataError, match="unknown file type '.txt'"):
        RowRecorder(tmp_path / "x.txt", seed_a_schema(), make_dataset().provenance)
