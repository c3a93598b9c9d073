"""`parallel.TaskPool` / `use_pool`: one pool of workers for a run's stages, fed by priority, the same
results in the same order as `ordered_map` without it."""

from __future__ import annotations

import os
import time

import pytest

from soccerdecide import parallel


def square(x: int) -> int:
    return x * x


def stamped(tag: str, seconds: float) -> tuple[str, float, float, int]:
    """(tag, start, end, pid): when and where a task ran."""
    t0 = time.time()
    time.sleep(seconds)
    return tag, t0, time.time(), os.getpid()


def boom(x: int) -> int:
    raise ValueError(f"task {x} failed")


def test_ordered_map_inside_a_pool_gives_the_same_results_in_order():
    calls = [(square, (k,)) for k in range(9)]
    plain = list(parallel.ordered_map(2, calls))
    with parallel.use_pool(2) as pool:
        assert pool is not None
        pooled = list(parallel.ordered_map(2, calls))
        again = list(parallel.ordered_map(2, calls))  # a second stage, the same workers
    assert pooled == plain == again == [k * k for k in range(9)]


def test_one_job_means_no_pool():
    with parallel.use_pool(1) as pool:
        assert pool is None
        assert list(parallel.ordered_map(1, [(square, (3,))])) == [9]


def test_a_stage_goes_before_queued_filler_work_and_filler_fills_idle_workers():
    with parallel.use_pool(2) as pool:
        fillers = [pool.submit(stamped, (f"filler{k}", 0.4), parallel.FILLER) for k in range(4)]
        # both workers are busy with the first two fillers; the stage's tasks must take the next free
        # slots, before the two fillers still queued
        stage = list(parallel.ordered_map(2, [(stamped, (f"stage{k}", 0.05)) for k in range(2)]))
        done = [f.result() for f in fillers]
    first_two_fillers_end = min(d[2] for d in done[:2])
    last_fillers_start = min(d[1] for d in done[2:])
    assert all(s[1] >= first_two_fillers_end - 0.05 for s in stage)  # waited for a worker, not for all fillers
    assert max(s[1] for s in stage) <= last_fillers_start + 0.05  # and went before the queued fillers
    assert [d[0] for d in done] == ["filler0", "filler1", "filler2", "filler3"]


def test_a_failing_task_raises_from_the_map_and_the_pool_still_works():
    with parallel.use_pool(2):
        with pytest.raises(ValueError, match="task 2 failed"):
            list(parallel.ordered_map(2, [(square, (1,)), (boom, (2,))]))
        assert list(parallel.ordered_map(2, [(square, (4,))])) == [16]


def test_leaving_the_pool_cancels_what_is_still_queued():
    with parallel.use_pool(2) as pool:
        futures = [pool.submit(stamped, (f"t{k}", 0.3), parallel.FILLER) for k in range(6)]
    assert sum(f.cancelled() for f in futures) >= 3  # at most the two running (and a third racing) ran
    assert not parallel._ACTIVE_POOL
