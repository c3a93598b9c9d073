"""`--cluster`: the fan-out of every command on Dask gives the bytes `--jobs 1` gives, and bad input is one line.

A LocalCluster of 2 single-threaded worker processes on loopback serves the module (reached by its
tcp:// address, so the checks a remote cluster gets run too: version, source fingerprint, shared
folder); `--cluster local:2` starts its own. Every run pair happens in two folders with the same
relative `--out`, so paths written into the outputs agree; results.json is compared byte for byte
after dropping the wall-clock fields (timings, fit, search and decision times), which differ between any two
runs, even two `--jobs 1` runs.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from soccerdecide.cli import main
from tests.shared_paths import SHARED

#: results.json keys that hold wall-clock measurements (different in any two runs)
CLOCK_KEYS = {"timings_s", "fit_s", "search_s", "median_us", "p99_us", "seconds"}
LOG = SHARED / "rcss2d" / "helios_vs_helios_ulg6_first500.rcg.gz"
LOG_SHORT = SHARED / "rcss2d" / "helios_vs_helios_ulg5_first100.rcg.gz"


@pytest.fixture(scope="module")
def scheduler() -> str:
    """The tcp:// address of a 2-worker LocalCluster on 127.0.0.1."""
    from soccerdecide.cluster import start_local_cluster

    cluster = start_local_cluster(2)
    try:
        yield cluster.scheduler_address
    finally:
        cluster.close()


def _without_clock(value):
    if isinstance(value, dict):
        return {k: _without_clock(v) for k, v in value.items() if k not in CLOCK_KEYS}
    if isinstance(value, list):
        return [_without_clock(v) for v in value]
    return value


def _results_bytes(folder: Path) -> bytes:
    doc = json.loads((folder / "results.json").read_text())
    return json.dumps(_without_clock(doc), indent=1).encode()


def _run_in(folder: Path, argv: list[str], monkeypatch) -> Path:
    folder.mkdir()
    monkeypatch.chdir(folder)
    assert main(argv) == 0
    return folder / "out"


def _same_files(a: Path, b: Path, names: list[str]) -> None:
    for name in names:
        assert (a / name).read_bytes() == (b / name).read_bytes(), name


HUMANOID = ["humanoid", "experiment", "--rows", "3000", "--trials", "2", "--folds", "3", "--validation-trials", "2",
            "--candidates", "1x1,3x10", "--extensions", "ego", "--no-search", "--timeout", "30", "--seed", "5",
            "--out", "out", "--no-progress"]
SOCCER2D = ["soccer2d", "experiment", "--games", "1", "--cycles", "1500", "--sizes", "120,240", "--draws", "2",
            "--test-games", "1", "--test-cycles", "400", "--match-games", "3", "--match-cycles", "200",
            "--kick-off-wait", "2", "--seed", "2", "--out", "out", "--no-progress"]


@pytest.mark.slow
def test_humanoid_experiment_on_a_local_cluster_is_the_serial_run(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    serial = _run_in(tmp_path / "serial", [*HUMANOID, "--jobs", "1"], monkeypatch)
    spread = _run_in(tmp_path / "cluster", [*HUMANOID, "--cluster", "local:2"], monkeypatch)
    assert "soccerdecide: local cluster on 127.0.0.1: 2 workers, 2 threads" in capsys.readouterr().err
    assert _results_bytes(serial) == _results_bytes(spread)
    _same_files(serial, spread, ["dataset.parquet", "trials.csv", "cv.csv", "cv_by_episode.csv", "validation.csv",
                                 "learning_curve.csv", *(f"models/{k}.json" for k in ("frbcs", "c45", "mlp", "frbcs_ego"))])


@pytest.mark.slow
def test_soccer2d_experiment_on_a_scheduler_is_the_serial_run(tmp_path, monkeypatch, scheduler):
    serial = _run_in(tmp_path / "serial", [*SOCCER2D, "--jobs", "1"], monkeypatch)
    spread = _run_in(tmp_path / "cluster", [*SOCCER2D, "--cluster", scheduler], monkeypatch)
    assert _results_bytes(serial) == _results_bytes(spread)
    _same_files(serial, spread, ["tree.txt", "examples.csv", "table1_training_sets.csv", "table2_trees.csv",
                                 "table3_test_situations.csv", "table4_games.csv"])


def test_collect_on_a_scheduler_writes_the_serial_file(tmp_path, monkeypatch, scheduler):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    argv = ["humanoid", "collect", "--rows", "1500", "--seed", "4", "-o", "out.csv"]
    serial = _run_in(tmp_path / "serial", [*argv, "--jobs", "1"], monkeypatch)
    spread = _run_in(tmp_path / "cluster", [*argv, "--cluster", scheduler], monkeypatch)
    for name in ("out.csv", "out.schema.json"):
        assert (serial.parent / name).read_bytes() == (spread.parent / name).read_bytes(), name


@pytest.mark.slow
def test_label_many_logs_on_a_scheduler_is_the_serial_file(tmp_path, monkeypatch, scheduler, capsys):
    argv = ["soccer2d", "label", str(LOG), str(LOG_SHORT), str(LOG), "-o", "ex.csv"]
    serial = _run_in(tmp_path / "serial", argv, monkeypatch)
    printed = capsys.readouterr().out
    spread = _run_in(tmp_path / "cluster", [*argv, "--cluster", scheduler], monkeypatch)
    assert capsys.readouterr().out == printed
    assert (serial.parent / "ex.csv").read_bytes() == (spread.parent / "ex.csv").read_bytes()
    observed = [str(LOG), "--by", "observed", "-o", "obs.csv"]
    _run_in(tmp_path / "obs_serial", ["soccer2d", "label", *observed], monkeypatch)
    printed = capsys.readouterr().out
    _run_in(tmp_path / "obs_cluster", ["soccer2d", "label", *observed, "--cluster", scheduler], monkeypatch)
    # the observed labeller's counts are merged from the workers (its own timing aside)
    strip = [line.split(" (")[0] if line.startswith("observed:") else line for line in printed.splitlines()]
    again = capsys.readouterr().out.splitlines()
    assert [line.split(" (")[0] if line.startswith("observed:") else line for line in again] == strip
    assert ((tmp_path / "obs_serial" / "obs.csv").read_bytes() == (tmp_path / "obs_cluster" / "obs.csv").read_bytes())


@pytest.mark.slow
def test_dagger_rounds_on_a_scheduler_are_the_serial_run(tmp_path, monkeypatch, scheduler):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    argv = ["humanoid", "dagger", "--learner", "c45", "--rounds", "1", "--episodes", "2", "--initial-episodes", "3",
            "--trials", "2", "--timeout", "20", "--seed", "3", "--out", "out"]
    serial = _run_in(tmp_path / "serial", argv, monkeypatch)
    spread = _run_in(tmp_path / "cluster", [*argv, "--cluster", scheduler], monkeypatch)
    _same_files(serial, spread, ["results.json", "trials.csv", "dataset.parquet", "models/round0.json",
                                 "models/round1.json"])


def test_an_unreachable_scheduler_is_one_line_naming_it_within_seconds(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    started = time.monotonic()
    code = main(["humanoid", "run", "--operator", "expert", "--placements", "1", "--cluster", "tcp://127.0.0.1:9"])
    waited = time.monotonic() - started
    err = capsys.readouterr().err
    assert code == 2
    assert err.startswith("soccerdecide: error: --cluster tcp://127.0.0.1:9: no Dask scheduler answered within 5 s")
    assert len(err.strip().splitlines()) == 1
    assert waited < 30  # a bound on the user's wait, not a speed measurement


@pytest.mark.parametrize(("value", "message"), [
    ("banana", "--cluster: 'banana' is not a scheduler address tcp://HOST:PORT or local:N"),
    ("tcp://host", "--cluster: 'tcp://host' is not a scheduler address tcp://HOST:PORT or local:N"),
    ("local:0", "--cluster local:0: a local cluster needs at least 1 worker"),
])
def test_a_malformed_address_is_one_line(value, message, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["humanoid", "collect", "--rows", "10", "-o", "x.csv", "--cluster", value]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"soccerdecide: error: {message}") and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "x.csv").exists()


def test_jobs_and_cluster_exclude_each_other(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["humanoid", "collect", "--rows", "10", "-o", "x.csv", "--jobs", "2", "--cluster", "local:1"]) == 2
    assert capsys.readouterr().err == ("soccerdecide: error: --cluster and --jobs 2 exclude each other: the cluster's "
                                       "workers do the work (leave out --jobs)\n")


def _cli_in_subprocess(code: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], cwd=cwd, capture_output=True, text=True)


def test_without_the_extra_cluster_says_how_to_install_it(tmp_path):
    hide = "import sys; sys.modules['dask'] = None; sys.modules['distributed'] = None; "  # as if not installed
    r = _cli_in_subprocess(hide + "from soccerdecide.cli import main; "
                           f"sys.exit(main(['soccer2d', 'label', {str(LOG_SHORT)!r}, '-o', 'ex.csv', "
                           "'--cluster', 'local:2']))", tmp_path)
    assert r.returncode == 2
    assert r.stderr == ("soccerdecide: error: --cluster needs Dask distributed, which the 'cluster' extra installs: "
                        "pip install 'soccerdecide[cluster]'\n")
    assert not (tmp_path / "ex.csv").exists()


def test_commands_without_cluster_never_import_dask(tmp_path):
    r = _cli_in_subprocess("import sys; from soccerdecide.cli import main; "
                           "main(['humanoid', 'run', '--operator', 'naive', '--placements', '1', '--timeout', '5']); "
                           "print(sorted({m.split('.')[0] for m in sys.modules} & {'dask', 'distributed'}))", tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().splitlines()[-1] == "[]"
    helped = subprocess.run([sys.executable, "-m", "soccerdecide", "soccer2d", "experiment", "--help"], cwd=tmp_path,
                            capture_output=True, text=True, check=True).stdout
    assert "--cluster ADDRESS" in helped


def test_a_task_that_kills_its_workers_is_one_line():
    import dask
    import distributed

    from soccerdecide.cluster import Cluster, ClusterSpec, start_local_cluster
    from soccerdecide.errors import SoccerdecideError

    with dask.config.set({"distributed.scheduler.allowed-failures": 0}):
        local = start_local_cluster(1)
    cluster = Cluster(ClusterSpec("local:1", local_workers=1), distributed.Client(local, set_as_default=False), local)
    try:
        with pytest.raises(SoccerdecideError, match=r"^--cluster local:1: a task killed its workers \(_exit-"):
            list(cluster.map([(os._exit, (3,))]))
    finally:
        cluster.close()


def test_a_worker_that_does_not_share_the_folder_is_refused(tmp_path):
    from soccerdecide.cluster import _enter_folder

    probe = tmp_path / "probe"
    assert _enter_folder(str(tmp_path), str(probe), "t").startswith(f"cannot read {probe}")
    probe.write_text("other")
    assert _enter_folder(str(tmp_path), str(probe), "t") == f"{probe} holds something else (not the same filesystem)"
    probe.write_text("t")
    here = os.getcwd()
    try:
        assert _enter_folder(str(tmp_path), str(probe), "t") == "" and os.getcwd() == str(tmp_path)
    finally:
        os.chdir(here)


@pytest.mark.slow
def test_the_local_cluster_listens_on_loopback_only():
    import psutil

    from soccerdecide.cluster import ClusterSpec, connect

    cluster = connect(ClusterSpec("local:2", local_workers=2))
    try:
        workers = list(cluster.client.scheduler_info()["workers"])
        assert len(workers) == 2 and cluster.threads == 2
        assert all(w.startswith("tcp://127.0.0.1:") for w in [cluster._local.scheduler_address, *workers])
        me = psutil.Process()
        listening = [c.laddr for proc in (me, *me.children(recursive=True))
                     for c in getattr(proc, "net_connections", proc.connections)(kind="inet")
                     if c.status == psutil.CONN_LISTEN]
        assert listening and {a.ip for a in listening} == {"127.0.0.1"}, listening
    finally:
        cluster.close()
