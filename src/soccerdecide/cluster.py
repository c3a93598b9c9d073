"""Dask distributed as a backend of the fan-out: `--cluster tcp://HOST:PORT` or `--cluster local:N`.

`with use_cluster("local:2"): ...` (or `tcp://host:8786`, a running `dask scheduler`) makes every
`parallel.ordered_map` inside the block send its calls to the cluster's workers instead of local
processes, and `humanoid.collect` its episodes; the results come back in the order of the calls, so
the output is the same bytes as `--jobs 1` (the tasks are pure functions with their own seeds, run
with single-threaded BLAS). `local:N` starts a `LocalCluster` of N single-threaded worker processes
bound to 127.0.0.1 (its HTTP endpoint too). Dask is the `cluster` extra; without it, `use_cluster` fails with
one line saying how to install it. Nothing here imports Dask until a cluster is asked for.

Why Dask distributed: the well-kept engine of the Python field for Python functions across
machines (scheduler, workers, futures that keep their order, data scattered once to the workers
that need it); joblib already speaks it. Ray was not measured for this work.

A remote cluster needs the same soccerdecide on every machine (checked on connect: version and a
fingerprint of the package's source) and the working directory on a filesystem every worker
mounts at the same path (checked on connect: the workers read a probe file the client writes
there, then switch to that directory), because tasks read and write the run's files (models,
logs) by path. docs/cluster.md says how to start a scheduler and workers.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import re
import uuid
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from soccerdecide.errors import SoccerdecideError

#: Seconds to wait for a scheduler to answer before `--cluster ADDRESS` fails.
CONNECT_TIMEOUT_S = 5.0
#: numpy arguments at least this big are sent to the workers once per run (scatter), not once per task.
SCATTER_BYTES = 1 << 16
#: Environment variables of the client that the tasks see on the workers too (e.g. the T1 policy path).
ENV_PREFIX = "SOCCERDECIDE_"
_ADDRESS = re.compile(r"^(tcp|tls)://(\[[0-9a-fA-F:.]+\]|[A-Za-z0-9_.-]+):(\d{1,5})$")
_LOCAL = re.compile(r"^local:(\d+)$")


@dataclass(frozen=True)
class ClusterSpec:
    """What `--cluster` names: a scheduler's address, or a local cluster of `local_workers` processes."""

    text: str
    address: str | None = None
    local_workers: int | None = None

    @property
    def is_local(self) -> bool:
        return self.local_workers is not None


def parse_cluster(text: str) -> ClusterSpec:
    """'local:2' or 'tcp://host:8786' -> ClusterSpec; one line for anything else."""
    text = text.strip()
    local = _LOCAL.match(text)
    if local:
        n = int(local.group(1))
        if n < 1:
            raise SoccerdecideError(f"--cluster {text}: a local cluster needs at least 1 worker")
        return ClusterSpec(text, local_workers=n)
    if _ADDRESS.match(text) and 0 < int(text.rpartition(":")[2]) < 65536:
        return ClusterSpec(text, address=text)
    raise SoccerdecideError(f"--cluster: '{text}' is not a scheduler address tcp://HOST:PORT or local:N "
                            "(N worker processes on this machine)")


def _import_distributed():
    try:
        import distributed
    except ModuleNotFoundError as exc:
        if (exc.name or "").split(".")[0] not in ("distributed", "dask"):
            raise
        raise SoccerdecideError("--cluster needs Dask distributed, which the 'cluster' extra installs: "
                                "pip install 'soccerdecide[cluster]'") from None
    return distributed


# ---- what runs on the workers -------------------------------------------------------------------------
def run_task(env: dict[str, str], fn: Callable, *args: Any) -> Any:
    """One task on a worker: the client's SOCCERDECIDE_* environment, single-threaded BLAS."""
    from threadpoolctl import threadpool_limits

    os.environ.update(env)
    with threadpool_limits(1):
        return fn(*args)


def source_fingerprint() -> str:
    """sha256 over the package's Python sources (path and bytes): equal on two machines = same code."""
    root = Path(__file__).resolve().parent
    h = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        h.update(str(path.relative_to(root)).encode())
        h.update(b"\0")
        h.update(path.read_bytes())
    return h.hexdigest()


def _worker_identity() -> tuple[str, str]:
    from soccerdecide import __version__

    return str(__version__), source_fingerprint()


def _enter_folder(folder: str, probe: str, token: str) -> str:
    """On a worker: check the client's folder is visible here (probe file), then work in it."""
    try:
        seen = Path(probe).read_text()
    except OSError as exc:
        return f"cannot read {probe} ({exc.strerror or exc})"
    if seen != token:
        return f"{probe} holds something else (not the same filesystem)"
    os.chdir(folder)
    return ""


# ---- the client side ----------------------------------------------------------------------------------
class Cluster:
    """A connected Dask client (and the LocalCluster it started, if any); `map` and `submit` run tasks."""

    def __init__(self, spec: ClusterSpec, client, local_cluster=None) -> None:
        self.spec = spec
        self.client = client
        self._local = local_cluster

    @property
    def threads(self) -> int:
        """Tasks the workers run at once (sum of their threads)."""
        return max(1, sum(self.client.nthreads().values()))

    def describe(self) -> str:
        info = self.client.scheduler_info()
        where = "local cluster on 127.0.0.1" if self.spec.is_local else f"scheduler {self.spec.address}"
        return f"{where}: {len(info.get('workers', {}))} workers, {self.threads} threads"

    def _env(self) -> dict[str, str]:
        return {k: v for k, v in os.environ.items() if k.startswith(ENV_PREFIX)}

    def submit(self, fn: Callable, *args: Any):
        """A Dask future of `fn(*args)` run as a task (see `run_task`)."""
        return self.client.submit(run_task, self._env(), fn, *args, pure=False)

    def map(self, calls: Sequence[tuple[Callable, tuple]]) -> Iterator[Any]:
        """Results of `calls` in order; big numpy arguments go to the workers once (scatter)."""
        import numpy as np

        env = self._env()
        scattered: dict[int, Any] = {}
        keep: list[Any] = []  # the scattered objects stay alive, so their ids are not reused

        def prepared(arg: Any) -> Any:
            if isinstance(arg, np.ndarray) and arg.nbytes >= SCATTER_BYTES:
                if id(arg) not in scattered:
                    scattered[id(arg)] = self.client.scatter(arg, hash=False)
                    keep.append(arg)
                return scattered[id(arg)]
            return arg

        futures = [self.client.submit(run_task, env, fn, *(prepared(a) for a in args), pure=False,
                                      key=f"{getattr(fn, '__name__', 'task')}-{uuid.uuid4().hex}")
                   for fn, args in calls]
        return self._results(futures, list(scattered.values()))

    def _results(self, futures: list, scattered: list) -> Iterator[Any]:
        try:
            for fut in futures:
                yield self.result(fut)
        finally:  # an abandoned run (an error, Ctrl-C) leaves no task queued
            with contextlib.suppress(Exception):
                self.client.cancel([f for f in futures if not f.done()] + scattered)

    def result(self, future) -> Any:
        """The value of a future; a worker lost for good or a lost scheduler is one line."""
        import asyncio
        import concurrent.futures

        distributed = _import_distributed()
        try:
            return future.result()
        except distributed.scheduler.KilledWorker as exc:
            raise SoccerdecideError(f"--cluster {self.spec.text}: a task killed its workers ({exc.args[0]}: "
                                    "out of memory or a crash?)") from None
        except (distributed.comm.CommClosedError, concurrent.futures.CancelledError, asyncio.CancelledError) as exc:
            raise SoccerdecideError(f"--cluster {self.spec.text}: lost the scheduler ({type(exc).__name__}: "
                                    f"{exc})") from None

    def cancel(self, futures: list) -> None:
        with contextlib.suppress(Exception):
            self.client.cancel(futures)

    def close(self) -> None:
        with contextlib.suppress(Exception):
            self.client.close()
        if self._local is not None:
            with contextlib.suppress(Exception):
                self._local.close()


def start_local_cluster(n_workers: int):
    """A LocalCluster of `n_workers` single-threaded processes on 127.0.0.1. The scheduler's HTTP endpoint
    (health, metrics; the dashboard only if bokeh is installed) is on loopback too, on a free port
    (`dashboard_address=None` would still take 127.0.0.1:8787, which another run may hold)."""
    import logging

    distributed = _import_distributed()
    return distributed.LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                                    scheduler_port=0, dashboard_address="127.0.0.1:0", worker_dashboard_address=None,
                                    silence_logs=logging.ERROR)


def connect(spec: ClusterSpec, *, timeout_s: float = CONNECT_TIMEOUT_S) -> Cluster:
    """Connect (or start a local cluster) and check the workers run our code in our folder."""
    distributed = _import_distributed()
    if spec.is_local:
        local = start_local_cluster(int(spec.local_workers or 1))
        try:
            client = distributed.Client(local, set_as_default=False)
        except BaseException:
            local.close()
            raise
        cluster = Cluster(spec, client, local)
        try:
            client.wait_for_workers(int(spec.local_workers or 1))
        except BaseException:
            cluster.close()
            raise
        return cluster
    try:
        client = distributed.Client(spec.address, timeout=timeout_s, set_as_default=False)
    except (OSError, TimeoutError) as exc:
        raise SoccerdecideError(f"--cluster {spec.address}: no Dask scheduler answered within {timeout_s:g} s "
                                f"({type(exc).__name__}; is `dask scheduler` running there?)") from None
    cluster = Cluster(spec, client)
    try:
        _check_workers(cluster, timeout_s)
    except BaseException:
        cluster.close()
        raise
    return cluster


def _check_workers(cluster: Cluster, timeout_s: float) -> None:
    client, where = cluster.client, f"--cluster {cluster.spec.address}"
    try:
        client.wait_for_workers(1, timeout=timeout_s)
    except (TimeoutError, OSError):
        raise SoccerdecideError(f"{where}: the scheduler has no worker (start `dask worker {cluster.spec.address}` "
                                "on each machine)") from None
    mine = _worker_identity()
    try:
        theirs = client.run(_worker_identity)
    except Exception as exc:  # a worker without soccerdecide cannot even load the function
        raise SoccerdecideError(f"{where}: a worker cannot run soccerdecide ({type(exc).__name__}: {exc}); "
                                "install the same soccerdecide on every machine") from None
    for worker, (version, fingerprint) in sorted(theirs.items()):
        if version != mine[0]:
            raise SoccerdecideError(f"{where}: worker {worker} runs soccerdecide {version}, this machine "
                                    f"{mine[0]}: install the same version everywhere")
        if fingerprint != mine[1]:
            raise SoccerdecideError(f"{where}: worker {worker} runs soccerdecide {version} with other source "
                                    "files than this machine: install the same code everywhere")
    folder = os.getcwd()
    token = uuid.uuid4().hex
    probe = Path(folder) / f".soccerdecide-cluster-probe-{token}"
    try:
        probe.write_text(token)
    except OSError as exc:
        raise SoccerdecideError(f"{where}: cannot write the probe file {probe} ({exc.strerror})") from None
    try:
        answers = client.run(_enter_folder, folder, str(probe), token)
    finally:
        probe.unlink(missing_ok=True)
    for worker, problem in sorted(answers.items()):
        if problem:
            raise SoccerdecideError(f"{where}: worker {worker} does not share this folder: {problem}; run from a "
                                    "folder every machine mounts at the same path (docs/cluster.md)")


# ---- the active cluster -------------------------------------------------------------------------------
_ACTIVE: list[Cluster] = []


def active() -> Cluster | None:
    """The cluster `use_cluster` made active in this process, or None (then work stays local)."""
    return _ACTIVE[-1] if _ACTIVE else None


@contextlib.contextmanager
def use_cluster(text: str | ClusterSpec) -> Iterator[Cluster]:
    """Connect to (or start) the cluster `text` names and send the fan-out inside the block to it."""
    spec = text if isinstance(text, ClusterSpec) else parse_cluster(text)
    cluster = connect(spec)
    try:
        with activated(cluster):
            yield cluster
    finally:
        cluster.close()


@contextlib.contextmanager
def activated(cluster: Cluster) -> Iterator[Cluster]:
    """Send the fan-out inside the block to an already connected `cluster` (it stays open after)."""
    _ACTIVE.append(cluster)
    try:
        yield cluster
    finally:
        _ACTIVE.remove(cluster)
