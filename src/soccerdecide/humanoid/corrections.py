"""Rows that teach by correcting: the dataset of DAgger rounds and of the Trainer's correction mode.

Both write seed A's nine columns plus the bookkeeping of `humanoid.features` and four columns more:

* `round`: 0 for the operator's own episodes; r >= 1 for the states visited while the engine trained
  on rounds 0..r-1 drove (DAgger), or while the Trainer's r-th loaded engine drove;
* `source`: `operator` (a simulated operator labelled the state, or drove it itself) or `correction`
  (a person at the Trainer took over and chose the skill);
* `engine_skill`: the skill the engine proposed on that cycle (-1: no engine, round 0);
* `driver`: who actually commanded the robot on that cycle: `operator` or `engine`.

The label (`current_skill`) is always the teacher's choice for the state. `read_training_rows` reads
any humanoid dataset (a plain collection, a DAgger dataset, a Trainer correction file) and returns
the rows with these columns, filled in for files that lack them, so that every source trains alike.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from soccerdecide.data import Bookkeeping, Dataset, Schema
from soccerdecide.errors import DataError
from soccerdecide.humanoid.features import FEATURE_NAMES, humanoid_schema
from soccerdecide.humanoid.skills import N_SKILLS

SOURCES: tuple[str, ...] = ("operator", "correction")
DRIVERS: tuple[str, ...] = ("operator", "engine")
EXTRA_COLUMNS: tuple[Bookkeeping, ...] = (
    Bookkeeping("round", "int"),
    Bookkeeping("source", "str"),
    Bookkeeping("engine_skill", "int"),
    Bookkeeping("driver", "str"),
)
NO_ENGINE = -1


def correction_schema() -> Schema:
    """Seed A's schema with the `round`, `source`, `engine_skill` and `driver` columns."""
    base = humanoid_schema()
    return replace(base, bookkeeping=(*base.bookkeeping, *EXTRA_COLUMNS), name="humanoid-corrections")


def _check_humanoid(ds: Dataset, path: Path) -> None:
    if list(ds.feature_names) != list(FEATURE_NAMES):
        raise DataError(f"not a humanoid dataset (features {', '.join(ds.feature_names[:3])}...)", file=path)
    if len(ds.schema.classes) != N_SKILLS:
        raise DataError(f"label has {len(ds.schema.classes)} classes, expected the {N_SKILLS} skills", file=path)


def read_training_rows(path: str | Path, *, default_round: int = 0, default_source: str = "operator") -> Dataset:
    """A humanoid dataset file as rows in `correction_schema()` (missing columns filled in).

    A file without `round` / `source` (a plain `humanoid collect` or Trainer data file) gets
    `default_round` / `default_source`, `engine_skill` -1 and `driver` operator. Bad values (an
    unknown source, an engine skill outside 0-5) fail with one line naming the file and row.
    """
    from soccerdecide.data.io import read_dataset

    path = Path(path)
    ds = read_dataset(path)
    _check_humanoid(ds, path)
    n = ds.n_rows
    meta = {k: np.asarray(v) for k, v in ds.meta.items()}
    defaults = {"episode": np.zeros(n, dtype=np.int64), "cycle": np.arange(n, dtype=np.int64),
                "time_s": np.zeros(n), "operator": np.full(n, "unknown", dtype=object),
                "world": np.full(n, "unknown", dtype=object), "round": np.full(n, default_round, dtype=np.int64),
                "source": np.full(n, default_source, dtype=object),
                "engine_skill": np.full(n, NO_ENGINE, dtype=np.int64),
                "driver": np.full(n, "operator", dtype=object)}
    for name, col in defaults.items():
        meta.setdefault(name, col)
    for name, allowed in (("source", SOURCES), ("driver", DRIVERS)):
        bad = [i for i, v in enumerate(meta[name].tolist()) if str(v) not in allowed]
        if bad:
            raise DataError(f"row {bad[0] + 1}: column '{name}' is {meta[name][bad[0]]!r} "
                            f"(expected one of: {', '.join(allowed)})", file=path)
    eng = meta["engine_skill"].astype(np.int64)
    bad_e = np.flatnonzero((eng < NO_ENGINE) | (eng >= N_SKILLS))
    if bad_e.size:
        raise DataError(f"row {int(bad_e[0]) + 1}: column 'engine_skill' is {int(eng[bad_e[0]])} (expected -1 or "
                        f"a skill 0-{N_SKILLS - 1})", file=path)
    rnd = meta["round"].astype(np.int64)
    if rnd.size and rnd.min() < 0:
        raise DataError(f"row {int(np.argmin(rnd)) + 1}: column 'round' is negative", file=path)
    schema = correction_schema()
    meta = {b.name: meta[b.name] for b in schema.bookkeeping}
    return Dataset(ds.X, ds.y, schema, meta, ds.provenance)
