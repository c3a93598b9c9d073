"""Labelled examples of seed B: the 35 attributes of a ball holder, the action chosen, and where from.

Every way of labelling (the web supervisor, the scheme, what the player did next) writes the same
dataset: the 35 attribute columns (`attributes.FEATURES`), the label column `action` with the values
"1".."15" (readable names `Action` names), and provenance per row: `log` (file name), `cycle`,
`stoppage` (repeat index of a stopped-clock cycle), `side` ('l'/'r'), `unum`, `labeller` ('human',
'scheme', 'observed'). Any format of `data.io` works (.csv with its .schema.json sidecar, .parquet,
.arff, .names/.data); `read_examples` checks that a file really holds seed B examples.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from soccerdecide.data import Bookkeeping, Dataset, Provenance, Schema, make_provenance
from soccerdecide.data.io import read_dataset, write_dataset
from soccerdecide.errors import DataError
from soccerdecide.soccer2d.team.actions import ACTION_NAMES, Action
from soccerdecide.soccer2d.team.attributes import ATTRIBUTE_NAMES, FEATURES

LABEL = "action"
LABELLERS = ("human", "scheme", "observed")
BOOKKEEPING = (Bookkeeping("log", "str"), Bookkeeping("cycle", "int"), Bookkeeping("stoppage", "int"),
               Bookkeeping("side", "str"), Bookkeeping("unum", "int"), Bookkeeping("labeller", "str"))
SCHEMA = Schema(features=FEATURES, label=LABEL, classes=tuple(str(int(a)) for a in Action),
                class_names=ACTION_NAMES, bookkeeping=BOOKKEEPING, allow_nan=True, name="soccer2d-examples")


@dataclass(frozen=True, slots=True)
class Example:
    """One labelled situation."""

    attributes: np.ndarray  # the 35 values (discrete ones as codes)
    action: Action
    log: str
    cycle: int
    stoppage: int
    side: str
    unum: int
    labeller: str

    @property
    def key(self) -> tuple[str, int, int, str, int]:
        """Identifies the situation: the same one labelled twice has the same key."""
        return (self.log, self.cycle, self.stoppage, self.side, self.unum)


def to_dataset(examples: Sequence[Example], provenance: Provenance | None = None) -> Dataset:
    n = len(examples)
    X = np.array([e.attributes for e in examples], dtype=float).reshape(n, len(FEATURES))
    y = np.array([int(e.action) - 1 for e in examples], dtype=np.int64)
    meta = {
        "log": np.array([e.log for e in examples], dtype=object),
        "cycle": np.array([e.cycle for e in examples], dtype=np.int64),
        "stoppage": np.array([e.stoppage for e in examples], dtype=np.int64),
        "side": np.array([e.side for e in examples], dtype=object),
        "unum": np.array([e.unum for e in examples], dtype=np.int64),
        "labeller": np.array([e.labeller for e in examples], dtype=object),
    }
    return Dataset(X, y, SCHEMA, meta, provenance or make_provenance("soccerdecide soccer2d examples", None))


def from_dataset(ds: Dataset) -> list[Example]:
    m = ds.meta
    return [Example(ds.X[i].copy(), Action(int(ds.y[i]) + 1), str(m["log"][i]), int(m["cycle"][i]),
                    int(m["stoppage"][i]), str(m["side"][i]), int(m["unum"][i]), str(m["labeller"][i]))
            for i in range(len(ds.y))]


def write_examples(examples: Sequence[Example], path: str | Path, provenance: Provenance | None = None) -> Path:
    """Write atomically (the whole file is replaced: safe to call after every label or undo)."""
    return write_dataset(to_dataset(examples, provenance), path)


def check_examples_schema(ds: Dataset, source: str | Path) -> None:
    names = ds.schema.feature_names
    if names != list(ATTRIBUTE_NAMES):
        missing = [n for n in ATTRIBUTE_NAMES if n not in names]
        what = f"missing {missing[0]}" if missing else "attribute columns in another order"
        raise DataError(f"not a seed B examples file: {what} (expected the 35 attributes)", file=source)
    if list(ds.schema.classes) != list(SCHEMA.classes):
        raise DataError("not a seed B examples file: the action labels must be 1..15", file=source,
                        column=ds.schema.label)
    have = set(ds.schema.bookkeeping_names)
    for b in BOOKKEEPING:
        if b.name not in have:
            raise DataError(f"not a seed B examples file: no provenance column '{b.name}'", file=source)


def read_examples(path: str | Path) -> list[Example]:
    """Read an examples file written by any labeller; a file of another kind fails with one line."""
    return from_dataset(read_examples_dataset(path))


def read_examples_dataset(path: str | Path) -> Dataset:
    _check_csv_sidecar(path)
    ds = read_dataset(path)
    check_examples_schema(ds, path)
    return ds


def _check_csv_sidecar(path: str | Path) -> None:
    """An examples CSV copied without its `.schema.json` would fail on its first discrete value
    ('midfielder' is not a number): say what is really missing instead."""
    from soccerdecide.data.csvio import sidecar_path

    p = Path(path)
    if p.suffix == ".csv" and p.is_file() and not sidecar_path(p).exists():
        raise DataError(f"no schema sidecar {sidecar_path(p).name} beside it (an examples CSV is read with "
                        "its .schema.json: copy both files)", file=p)
