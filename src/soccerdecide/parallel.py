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
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from typing import Any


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
    if jobs == 1:
        return (_call_single_threaded(f, a) for f, a in calls)
    from joblib import Parallel, delayed

    gen = Parallel(n_jobs=jobs, return_as="generator")(delayed(_call_single_threaded)(f, a) for f, a in calls)
    return iter(gen)
