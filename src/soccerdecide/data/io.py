"""Read and write datasets by file extension: .csv (+ .schema.json), .parquet, .arff, .names/.data, .dat (KEEL)."""

from __future__ import annotations

from pathlib import Path

from soccerdecide.data.arff import read_arff, write_arff
from soccerdecide.data.c45files import read_c45, write_c45
from soccerdecide.data.csvio import read_csv, write_csv
from soccerdecide.data.dataset import Dataset
from soccerdecide.data.keel import read_keel, write_keel
from soccerdecide.data.parquetio import read_parquet, write_parquet
from soccerdecide.errors import DataError

FORMATS = {
    ".csv": (read_csv, write_csv),
    ".parquet": (read_parquet, write_parquet),
    ".arff": (read_arff, write_arff),
    ".names": (read_c45, write_c45),
    ".data": (read_c45, write_c45),
    ".dat": (read_keel, write_keel),
}


def _format_of(path: Path):
    fmt = FORMATS.get(path.suffix.lower())
    if fmt is None:
        known = ", ".join(FORMATS)
        raise DataError(f"unknown file type '{path.suffix or '(none)'}' (known: {known})", file=path)
    return fmt


def read_dataset(path: str | Path) -> Dataset:
    """Read any supported format; every problem is one `DataError` line naming file, row and column."""
    path = Path(path)
    reader = _format_of(path)[0]
    if path.suffix.lower() not in (".names", ".data") and not path.exists():
        raise DataError("no such file", file=path)
    return reader(path)


def write_dataset(ds: Dataset, path: str | Path) -> Path:
    """Write atomically in the format named by the extension (.names/.data write both files)."""
    path = Path(path)
    writer = _format_of(path)[1]
    if not path.parent.exists():
        raise DataError(f"folder '{path.parent}' does not exist", file=path)
    writer(ds, path)
    return path
