"""Data collection at seed A's scale: a scripted operator drives the robot through seeded episodes.

One row per cycle while a skill is executed (not while the robot lies or gets up): the 8 features of
the world model, the skill as label, and the bookkeeping columns. Rows are appended and flushed one by
one by `soccerdecide.data.recorder.RowRecorder`, so an interrupted run keeps what it logged.

Episode `i` of a run with master seed `s` uses the seed `episode_seed(s, i)` for its placement, world
and operator, and depends on nothing else: with `jobs > 1`, episodes are computed by worker processes
in a window ahead of the writer and written in episode order, so the output is identical for any
number of jobs. Workers are started by forkserver (or spawn): forking a parent that runs threads
(a progress bar, pytest-xdist, pyarrow's pools) can deadlock or kill the children. Inside
`soccerdecide.cluster.use_cluster` (`--cluster`) the episodes go to the Dask workers the same way (a
window ahead of the writer, written in episode order); only this process writes, row by row.

Reruns lose nothing: an existing output or journal is refused unless `overwrite`; `resume`
continues the journal a killed run left. Because every episode depends only on its seed, a resumed
run regenerates the episode that was cut off, checks that its first rows are the ones in the
journal, and appends the rest: the final file is the one an uninterrupted run writes. A write that
fails (disk full) ends the run with one line naming the journal, which stays recoverable.
"""

from __future__ import annotations

import dataclasses
import datetime as _dt
import multiprocessing as mp
import os
import random
import signal
from collections import deque
from collections.abc import Callable
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from soccerdecide import __version__
from soccerdecide.data.schema import Provenance
from soccerdecide.errors import SoccerdecideError
from soccerdecide.humanoid.episode import DEFAULT_GOAL, DEFAULT_TIMEOUT_S, run_episode
from soccerdecide.humanoid.features import features_from_state, humanoid_schema
from soccerdecide.humanoid.operators import make_controller
from soccerdecide.humanoid.worlds import make_world

Row = tuple[tuple[float, ...], int, int, float]  # features, label code, cycle, time_s


@dataclass(frozen=True)
class CollectConfig:
    """What to collect. `profile` is a shipped profile name or a JSON path (kinematic world)."""

    rows: int
    operator: str = "expert"
    seed: int = 0
    world: str = "kinematic"
    profile: str = "t1"
    field: str = "simspark"
    timeout_s: float = DEFAULT_TIMEOUT_S
    jobs: int = 1

    def check(self) -> None:
        if self.rows < 1:
            raise SoccerdecideError(f"--rows must be at least 1 (got {self.rows})")
        if self.jobs < 1:
            raise SoccerdecideError(f"--jobs must be at least 1 (got {self.jobs})")
        if not self.timeout_s > 0:
            raise SoccerdecideError(f"--timeout must be positive (got {self.timeout_s})")


@dataclass
class EpisodeRows:
    index: int
    success: bool
    falls: int
    rows: list[Row]


@dataclass
class CollectSummary:
    rows: int
    episodes: int
    successes: int
    falls: int
    interrupted: bool
    output: Path


def episode_seed(master_seed: int, index: int) -> int:
    """The seed of episode `index` of a run with `master_seed` (stable across Python versions)."""
    return random.Random(f"episode:{int(master_seed)}:{int(index)}").getrandbits(62)


class _Runner:
    """World + operator for one process; produces the rows of one episode."""

    def __init__(self, cfg: CollectConfig) -> None:
        self.cfg = cfg
        self.world = make_world(cfg.world, cfg.profile, cfg.field)
        self.controller = make_controller(cfg.operator)

    def episode(self, index: int) -> EpisodeRows:
        rows: list[Row] = []
        fld = self.world.field
        append = rows.append

        def record(state, skill) -> None:
            if not state.fallen:
                append((features_from_state(state, fld), int(skill), state.cycle, state.time_s))

        res = run_episode(self.world, self.controller, episode_seed(self.cfg.seed, index),
                          goal=DEFAULT_GOAL, timeout_s=self.cfg.timeout_s, on_cycle=record)
        return EpisodeRows(index, res.success, res.falls, rows)


_WORKER: _Runner | None = None


def _init_worker(cfg: CollectConfig) -> None:
    global _WORKER
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C and stops the pool
    _WORKER = _Runner(cfg)


def _worker_context() -> mp.context.BaseContext:
    """Workers start from a clean process (forkserver, else spawn), never by forking a threaded parent."""
    if "forkserver" in mp.get_all_start_methods():
        ctx = mp.get_context("forkserver")
        ctx.set_forkserver_preload(["soccerdecide.humanoid.collect"])  # workers start with it imported
        return ctx
    return mp.get_context("spawn")


def _worker_episode(index: int) -> EpisodeRows:
    assert _WORKER is not None
    return _WORKER.episode(index)


_CLUSTER_RUNNERS: dict[CollectConfig, _Runner] = {}


def cluster_episode(cfg: CollectConfig, index: int) -> EpisodeRows:
    """Episode `index` on a cluster worker; the world and operator are built once per worker process."""
    runner = _CLUSTER_RUNNERS.get(cfg)
    if runner is None:
        runner = _CLUSTER_RUNNERS[cfg] = _Runner(cfg)
    return runner.episode(index)


def created_at() -> str:
    """Creation time for provenance; honours SOURCE_DATE_EPOCH for byte-reproducible files."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    when = (_dt.datetime.fromtimestamp(int(epoch), _dt.UTC) if epoch and epoch.isdigit()
            else _dt.datetime.now(_dt.UTC))
    return when.replace(microsecond=0).isoformat()


def collection_provenance(cfg: CollectConfig, world_info: dict[str, Any], operator_label: str) -> Provenance:
    extra = {
        **world_info,
        "operator": cfg.operator,
        "operator_label": operator_label,
        "simulated_operator": True,
        "rows_requested": cfg.rows,
        "timeout_s": cfg.timeout_s,
        "goal": asdict(DEFAULT_GOAL),
        "episode_seeds": "episode_seed(seed, i) = Random('episode:<seed>:<i>').getrandbits(62)",
    }
    return Provenance(source="soccerdecide humanoid collect", seed=cfg.seed,
                      tool_version=f"soccerdecide {__version__}", created_at=created_at(), extra=extra)


class Collection:
    """A collection run: `Collection(cfg, output)` validates everything and opens the recorder (so bad
    input fails before anything is shown or written); `run(progress)` logs the rows."""

    def __init__(self, cfg: CollectConfig, output: str | Path, *, overwrite: bool = False,
                 resume: bool = False) -> None:
        from soccerdecide.data.recorder import RowRecorder

        cfg.check()
        if overwrite and resume:
            raise SoccerdecideError("--overwrite and --resume exclude each other")
        self.cfg = cfg
        self.output = Path(output)
        self.runner = _Runner(cfg)  # validates world, profile, field and operator
        self.label = self.runner.controller.label
        self.provenance = collection_provenance(cfg, self.runner.world.info(), self.label)
        self.recorder = RowRecorder(self.output, humanoid_schema(), self.provenance, overwrite=overwrite,
                                    resume=resume)
        self.first_episode, self.skip_rows = 0, 0
        if resume:
            self._continue_from_journal()

    def _continue_from_journal(self) -> None:
        """Check the journal was collected with these settings; find where to go on."""
        rec = self.recorder
        kept = rec.provenance
        mine = self.provenance
        checks = [("seed", kept.seed, mine.seed)] + [
            (k, kept.extra.get(k), mine.extra.get(k)) for k in ("operator", "world", "profile", "field", "timeout_s")]
        for name, theirs, ours in checks:
            if theirs != ours:
                rec.abandon()
                raise SoccerdecideError(f"{rec.journal}: cannot resume: it was collected with {name} {theirs!r}, "
                                        f"this run has {ours!r} (give the same options, or --overwrite)")
        rec.provenance = dataclasses.replace(kept, extra=dict(kept.extra, rows_requested=self.cfg.rows))
        ds = rec.recovered
        if ds is not None and ds.n_rows > self.cfg.rows:
            rec.abandon()
            raise SoccerdecideError(f"{rec.journal}: cannot resume: it already holds {ds.n_rows} rows, more than "
                                    f"--rows {self.cfg.rows}")
        if ds is not None and ds.n_rows:
            episodes = ds.meta["episode"]
            last = int(episodes[-1])
            self.first_episode, self.skip_rows = last, int(np.sum(episodes == last))
            self._journal_tail = (ds.X[-self.skip_rows:], ds.y[-self.skip_rows:],
                                  ds.meta["cycle"][-self.skip_rows:])

    def _check_tail(self, ep: EpisodeRows) -> None:
        """The re-run episode must start with the rows the journal has of it (same code, same seed)."""
        X, y, cycles = self._journal_tail
        rows = ep.rows[: len(y)]
        same = len(rows) == len(y) and all(
            code == int(y[k]) and cycle == int(cycles[k]) and np.array_equal(np.asarray(feats), X[k])
            for k, (feats, code, cycle, _t) in enumerate(rows))
        if not same:
            raise SoccerdecideError(f"{self.recorder.journal}: cannot resume: episode {ep.index} does not start with "
                                    "the rows the journal holds of it (written by another version or setting?)")

    def run(self, progress: Callable[[int, int], None] | None = None) -> CollectSummary:
        """Log `cfg.rows` rows; `progress(rows, episodes)` after each episode.

        Ctrl-C (KeyboardInterrupt) stops the run; the rows logged so far are written to the output and
        the summary says `interrupted=True`.
        """
        cfg, runner, recorder = self.cfg, self.runner, self.recorder
        world_name = runner.world.name
        label = self.label
        written = recorder.rows  # rows already in a resumed journal
        episodes = successes = falls = 0
        first, skip = self.first_episode, self.skip_rows
        interrupted = False
        pool: ProcessPoolExecutor | None = None
        from soccerdecide import cluster

        remote = cluster.active()
        queued: deque = deque()
        try:
            if remote is not None:
                queued.extend(remote.submit(cluster_episode, cfg, i) for i in range(first, first + 4 * remote.threads))
                queued_next = first + len(queued)

                def next_episode() -> EpisodeRows:
                    nonlocal queued_next
                    try:
                        result = remote.result(queued.popleft())
                    except SoccerdecideError as exc:
                        raise SoccerdecideError(f"{exc}; the rows logged so far are kept") from None
                    queued.append(remote.submit(cluster_episode, cfg, queued_next))
                    queued_next += 1
                    return result
            elif cfg.jobs > 1:
                pool = ProcessPoolExecutor(max_workers=cfg.jobs, mp_context=_worker_context(),
                                           initializer=_init_worker, initargs=(cfg,))
                window = 4 * cfg.jobs
                pending: deque[Future[EpisodeRows]] = deque(pool.submit(_worker_episode, i)
                                                             for i in range(first, first + window))
                next_index = first + window

                def next_episode() -> EpisodeRows:
                    nonlocal next_index
                    try:
                        result = pending.popleft().result()
                    except BrokenProcessPool:
                        raise SoccerdecideError("a collection worker process died (out of memory or killed?); "
                                                "the rows logged so far are kept") from None
                    pending.append(pool.submit(_worker_episode, next_index))
                    next_index += 1
                    return result
            else:
                counter = iter(range(first, 1 << 62))

                def next_episode() -> EpisodeRows:
                    return runner.episode(next(counter))

            while written < cfg.rows:
                ep = next_episode()
                episodes += 1
                successes += ep.success
                falls += ep.falls
                meta = {"episode": ep.index, "cycle": 0, "time_s": 0.0, "operator": label, "world": world_name}
                start = 0
                if skip:  # the episode a killed run was cutting off: its first rows are in the journal
                    self._check_tail(ep)
                    start, skip = len(self._journal_tail[1]), 0
                for feats, code, cycle, time_s in ep.rows[start: start + cfg.rows - written]:
                    meta["cycle"] = cycle
                    meta["time_s"] = time_s
                    recorder.append(feats, code, meta)
                    written += 1
                if progress is not None:
                    progress(written, episodes)
        except KeyboardInterrupt:
            interrupted = True
        finally:
            if pool is not None:
                pool.shutdown(wait=True, cancel_futures=True)  # running episodes finish, queued ones are dropped
            if remote is not None and queued:
                remote.cancel(list(queued))
            if recorder.failed is not None:  # disk full: the journal stays for `data convert` / --resume
                recorder.abandon()
            else:
                written = recorder.close().n_rows  # what the file holds, even if Ctrl-C hit mid-row
        return CollectSummary(written, episodes, successes, falls, interrupted, self.output)


def collect(cfg: CollectConfig, output: str | Path, progress: Callable[[int, int], None] | None = None, *,
            overwrite: bool = False, resume: bool = False) -> CollectSummary:
    """Collect `cfg.rows` rows into `output` (see `Collection.run`).

    With `jobs > 1` the workers re-import the main module: call this from a script only under
    `if __name__ == "__main__":` (the usual multiprocessing rule; the CLI does).
    """
    return Collection(cfg, output, overwrite=overwrite, resume=resume).run(progress)
