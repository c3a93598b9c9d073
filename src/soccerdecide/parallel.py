"""Ordered parallel map over worker processes (joblib), the same results for any number of jobs.

`ordered_map(jobs, calls)` yields the results of `calls` (function, args) in the order given, as they
complete, so callers can drive progress bars. `jobs == 1` runs in-process. Every task body should be
a pure function of its arguments (own seeds, no shared state), which is what makes the output
independent of `jobs`; tasks also run with single-threaded BLAS (threadpoolctl) so floating-point
sums are computed the same way in the parent and in workers.

On a cluster, joblib's other backends take the same calls unchanged, e.g. with Dask
(`pip install dask distributed`):

    from dask.distributed import Client
    import joblib
    client = Client("tcp://scheduler:8786")
    with joblib.parallel_config(backend="dask"):
        run_experiment(cfg, out)          # jobs = number of tasks in flight

or Ray (`pip install ray`; `from ray.util.joblib import register_ray; register_ray()`, then
`backend="ray"`). `ordered_map` honours an active `parallel_config` when `jobs > 1`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from typing import Any


def _call_single_threaded(fn: Callable, args: tuple) -> Any:
    from threadpoolctl import threadpool_limits

    with threadpool_limits(1):
        return fn(*args)


def ordered_map(jobs: int, calls: Sequence[tuple[Callable, tuple]]) -> Iterator[Any]:
    """Results of `calls` in order, computed by `jobs` joblib workers (in-process when jobs == 1)."""
    if jobs == 1:
        return (_call_single_threaded(f, a) for f, a in calls)
    from joblib import Parallel, delayed

    gen = Parallel(n_jobs=jobs, return_as="generator")(delayed(_call_single_threaded)(f, a) for f, a in calls)
    return iter(gen)
