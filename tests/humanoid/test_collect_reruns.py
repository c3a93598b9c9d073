"""`humanoid collect` reruns: a SIGKILLed run's journal is never deleted, a finished dataset never
overwritten unasked; `--resume` gives the bytes an uninterrupted run writes; a full disk (a real
256 KB tmpfs, and an injected ENOSPC) ends in one line and leaves a journal `--resume` continues."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from soccerdecide.cli import main
from soccerdecide.data import recorder as recorder_module
from soccerdecide.data.recorder import journal_path, read_journal
from soccerdecide.humanoid.collect import CollectConfig, collect
from tests.faults import FullDisk

ROWS = 3000
CLI = [sys.executable, "-m", "soccerdecide"]


def run_cli(args: list[str], cwd: Path, env: dict) -> subprocess.CompletedProcess:
    return subprocess.run([*CLI, *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=300)


@pytest.fixture
def env(monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    return dict(os.environ)


@pytest.mark.slow
def test_kill_then_rerun_keeps_the_journal_and_resume_gives_the_same_bytes(tmp_path, env, capsys):
    collect(CollectConfig(rows=ROWS, seed=4), tmp_path / "whole.csv")
    out = tmp_path / "run.csv"
    proc = subprocess.Popen([*CLI, "humanoid", "collect", "--rows", str(ROWS), "--seed", "4", "-o", str(out)],
                            cwd=tmp_path, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    journal = journal_path(out)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and (not journal.exists() or journal.stat().st_size < 100_000):
        time.sleep(0.01)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert proc.returncode == -signal.SIGKILL and journal.exists() and not out.exists()
    kept = journal.read_bytes()
    base = ["humanoid", "collect", "--rows", str(ROWS), "--seed", "4", "-o", str(out)]
    # the case: a plain rerun used to delete this journal; now it is refused, untouched
    assert main(base) == 2
    err = capsys.readouterr().err
    assert err == (f"soccerdecide: error: {out}: its journal run.csv.partial.csv is there: an earlier run was "
                   "interrupted; give --resume to continue it, or --overwrite to start again (its rows are then "
                   "lost)\n")
    assert journal.read_bytes() == kept
    # resuming with other settings is refused, naming the setting
    assert main([*base[:5], "5", *base[6:], "--resume"]) == 2
    assert "cannot resume: it was collected with seed 4, this run has 5" in capsys.readouterr().err
    n = read_journal(journal)[0].n_rows
    assert main([*base, "--resume"]) == 0
    assert capsys.readouterr().out.startswith(f"resuming {journal}: {n} rows kept")
    assert out.read_bytes() == (tmp_path / "whole.csv").read_bytes()
    assert (tmp_path / "run.schema.json").read_bytes() == (tmp_path / "whole.schema.json").read_bytes()
    assert not journal.exists()
    # and a finished dataset is not overwritten unasked
    assert main(["humanoid", "collect", "--rows", "100", "--seed", "4", "-o", str(out)]) == 2
    assert capsys.readouterr().err == (f"soccerdecide: error: {out}: already exists: give --overwrite to replace "
                                       "it, or another name\n")
    assert out.read_bytes() == (tmp_path / "whole.csv").read_bytes()
    assert main(["humanoid", "collect", "--rows", "100", "--seed", "4", "-o", str(out), "--overwrite"]) == 0
    assert "wrote 100 rows" in capsys.readouterr().out


def test_an_injected_full_disk_ends_in_one_line_and_resume_finishes(tmp_path, monkeypatch, capsys):
    """ENOSPC in the middle of a row: one line naming the journal; the journal (cut row dropped) resumes."""
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    whole = tmp_path / "whole.parquet"
    collect(CollectConfig(rows=2500, seed=2), whole)
    out = tmp_path / "d.parquet"
    disk = FullDisk(room=150_000)
    monkeypatch.setattr(recorder_module.os, "write", disk)
    assert main(["humanoid", "collect", "--rows", "2500", "--seed", "2", "-o", str(out)]) == 2
    monkeypatch.setattr(recorder_module.os, "write", disk.real)
    err = capsys.readouterr().err
    lines = [ln for ln in err.splitlines() if ln.startswith("soccerdecide")]
    assert len(lines) == 1 and "Traceback" not in err
    assert lines[0].startswith(f"soccerdecide: error: {journal_path(out)}: cannot write the journal (No space left on "
                               "device); the ")
    assert lines[0].endswith(f"rows logged so far are kept in it: recover them with `soccerdecide data convert "
                             f"{journal_path(out)} {out}`, or continue the run with --resume")
    ds, dropped = read_journal(journal_path(out))
    assert dropped == 1 and 0 < ds.n_rows < 2500
    assert main(["humanoid", "collect", "--rows", "2500", "--seed", "2", "-o", str(out), "--resume"]) == 0
    assert out.read_bytes() == whole.read_bytes()


def _can_mount_tmpfs() -> bool:
    if shutil.which("unshare") is None or os.geteuid() != 0:
        return False
    r = subprocess.run(["unshare", "--mount", "sh", "-c", "mount -t tmpfs -o size=64k tmpfs /mnt"],
                       capture_output=True)
    return r.returncode == 0


@pytest.mark.slow
@pytest.mark.skipif(not _can_mount_tmpfs(), reason="needs root and unshare to mount a small tmpfs")
def test_a_real_full_disk(tmp_path, env):
    """The issue's case on a real 256 KB tmpfs: was two tracebacks and a journal that failed to recover."""
    disk = tmp_path / "disk"
    saved = tmp_path / "saved"
    disk.mkdir()
    saved.mkdir()
    script = (f"mount -t tmpfs -o size=256k tmpfs {disk} && cd {disk} && "
              f"{sys.executable} -m soccerdecide humanoid collect --rows 3000 --seed 1 -o d.csv "
              f"> {saved}/stdout 2> {saved}/stderr; echo $? > {saved}/rc; cp d.csv.partial.csv "
              f"d.csv.partial.schema.json {saved}/; ls -a > {saved}/ls")
    subprocess.run(["unshare", "--mount", "sh", "-c", script], env=env, check=True, timeout=300)
    assert (saved / "rc").read_text().strip() == "2"
    stderr = (saved / "stderr").read_text()
    errors = [ln for ln in stderr.splitlines() if ln.startswith("soccerdecide")]
    assert "Traceback" not in stderr and len(errors) == 1
    assert "d.csv.partial.csv: cannot write the journal (No space left on device); the " in errors[0]
    assert ".tmp-" not in (saved / "ls").read_text()  # no stray temporary file either
    ds, dropped = read_journal(saved / "d.csv.partial.csv")
    assert ds.n_rows > 1000 and dropped in (0, 1)
    # the journal, moved to a disk with room, resumes to the file an uninterrupted run writes
    work = tmp_path / "work"
    work.mkdir()
    shutil.copy(saved / "d.csv.partial.csv", work)
    shutil.copy(saved / "d.csv.partial.schema.json", work)
    r = run_cli(["humanoid", "collect", "--rows", "3000", "--seed", "1", "-o", "d.csv", "--resume"], work, env)
    assert r.returncode == 0, r.stderr
    collect(CollectConfig(rows=3000, seed=1), tmp_path / "whole.csv")
    assert (work / "d.csv").read_bytes() == (tmp_path / "whole.csv").read_bytes()
