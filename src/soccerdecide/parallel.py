"""Ordered parallel map over worker processes (joblib) or a Dask cluster, the same results for any of them.

`ordered_map(jobs, calls)` yields the results of `calls` (function, args) in the order given, as they
complete, so callers can drive progress bars. `jobs == 1` runs in-process. Every task body should be
a pure function of its arguments (own seeds, no shared state), which is what makes the output
independent of `jobs`; tasks also run with single-threaded BLAS (threadpoolctl) so floating-point
sums are computed the same way in the parent and in workers.

Inside `soccerdecide.cluster.use_cluster(...)` (the CLI's `--cluster ADDRESS` / `--cluster local:N`)
the calls go to the cluster's workers instead, whatever `jobs` is, except those a caller marks
`local=True` (work that must stay on this machine, such as games on the real server). Outside it,
`ordered_map` honours an active `joblib.parallel_config` when `jobs > 1`.

Inside `use_pool(jobs)` (a whole run of several stages, e.g. seed B's experiment) every `ordered_map` with
`jobs > 1` goes to one `TaskPool` instead: the same worker processes for every stage, fed by priority, so
work that depends on nothing (`TaskPool.submit(..., priority=FILLER)`) runs whenever a stage leaves a
worker idle (its last tasks, the parent's own serial work) instead of after it. A pool keeps at most
`jobs` tasks in its workers and hands out the rest one at a time, highest priority first, then in order.
"""

from __future__ import annotations

import contextlib
import heapq
import itertools
import threading
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Future
from typing import Any

NORMAL, FILLER = 0, -1  # TaskPool priorities: a stage's own tasks, and work that can wait for an idle worker


def _call_single_threaded(fn: Callable, args: tuple) -> Any:
    from threadpoolctl import threadpool_limits

    with threadpool_limits(1):
        return fn(*args)


def ordered_map(jobs: int, calls: Sequence[tuple[Callable, tuple]], *, local: bool = False) -> Iterator[Any]:
    """Results of `calls` in order: on the active cluster (unless `local`), else by `jobs` joblib workers
    (in-process when jobs == 1)."""
    from soccerdecide import cluster

    remote = None if local else cluster.active()
    if remote is not None:
        return remote.map(list(calls))
    if jobs > 1 and _ACTIVE_POOL:
        return _ACTIVE_POOL[-1].map(calls)
    if jobs == 1:
        return (_call_single_threaded(f, a) for f, a in calls)
    from joblib import Parallel, delayed

    gen = Parallel(n_jobs=jobs, return_as="generator")(delayed(_call_single_threaded)(f, a) for f, a in calls)
    return iter(gen)


class TaskPool:
    """`jobs` worker processes of its own (loky, as joblib uses, not joblib's shared executor, which a joblib
    call with other settings would replace under it) fed from a priority queue."""

    def __init__(self, jobs: int) -> None:
        from joblib.externals.loky import ProcessPoolExecutor

        self.jobs = jobs
        self._executor = ProcessPoolExecutor(max_workers=jobs)
        self._lock = threading.Lock()
        self._queue: list[tuple[int, int, Callable, tuple, Future]] = []
        self._order = itertools.count()
        self._running = 0

    def submit(self, fn: Callable, args: tuple, priority: int = NORMAL) -> Future:
        """Queue fn(*args); its Future resolves when a worker has run it (higher priority first)."""
        done: Future = Future()
        with self._lock:
            heapq.heappush(self._queue, (-priority, next(self._order), fn, args, done))
        self._fill()
        return done

    def map(self, calls: Sequence[tuple[Callable, tuple]], priority: int = NORMAL) -> Iterator[Any]:
        """The results of `calls` in order (all queued at once, at `priority`)."""
        futures = [self.submit(f, a, priority) for f, a in calls]
        return (f.result() for f in futures)

    def close(self) -> None:
        """Cancel what is still queued and stop the workers (after a run every task has ended; after an
        error, filler work still running is not worth waiting for)."""
        with self._lock:
            queued, self._queue = self._queue, []
        for *_, done in queued:
            done.cancel()
        self._executor.shutdown(wait=False, kill_workers=True)

    def _fill(self) -> None:
        while True:
            with self._lock:
                if self._running >= self.jobs or not self._queue:
                    return
                _, _, fn, args, done = heapq.heappop(self._queue)
                self._running += 1
            inner = self._executor.submit(_call_single_threaded, fn, args)
            inner.add_done_callback(lambda f, done=done: self._finished(f, done))

    def _finished(self, inner: Future, done: Future) -> None:
        with self._lock:
            self._running -= 1
        if inner.cancelled():
            done.cancel()
        elif inner.exception() is not None:
            done.set_exception(inner.exception())
        else:
            done.set_result(inner.result())
        self._fill()


_ACTIVE_POOL: list[TaskPool] = []


@contextlib.contextmanager
def use_pool(jobs: int) -> Iterator[TaskPool | None]:
    """One TaskPool for every `ordered_map(jobs > 1, ...)` inside the block (None, and no pool, when
    jobs == 1 or a cluster is active: those paths stay as they are)."""
    from soccerdecide import cluster

    if jobs <= 1 or cluster.active() is not None:
        yield None
        return
    pool = TaskPool(jobs)
    _ACTIVE_POOL.append(pool)
    try:
        yield pool
    finally:
        _ACTIVE_POOL.remove(pool)
        pool.close()
