"""Ctrl-C (or kill) on a real `soccerdecide humanoid collect` process keeps the rows logged so far."""

from __future__ import annotations

import re
import signal
import subprocess
import sys
import time

import pytest

from soccerdecide.data.io import read_dataset
from soccerdecide.data.recorder import journal_path


@pytest.mark.slow
@pytest.mark.parametrize("jobs,sig", [(1, signal.SIGINT), (2, signal.SIGINT), (1, signal.SIGTERM)])
def test_stop_signal_keeps_rows(tmp_path, jobs, sig):
    out = tmp_path / "d.parquet"
    proc = subprocess.Popen(
        [sys.executable, "-m", "soccerdecide", "humanoid", "collect", "--rows", "50000000", "--jobs", str(jobs),
         "-o", str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        # a shell that starts the test run in the background leaves SIGINT ignored, and the child
        # would inherit that: give it the default disposition a terminal's Ctrl-C meets
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    journal = journal_path(out)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        if journal.exists() and journal.stat().st_size > 200_000:
            break
        time.sleep(0.05)
    proc.send_signal(sig)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    m = re.fullmatch(rf"interrupted: kept (\d+) rows of (\d+) episodes in {re.escape(str(out))}\n", stdout)
    assert m, stdout
    ds = read_dataset(out)
    assert ds.n_rows == int(m.group(1)) > 1000
    assert ds.provenance.extra["operator"] == "expert"
    assert not journal.exists()
