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
    for part in _files_of(path):
        if part.is_dir():
            raise DataError("is a folder, not a dataset file", file=part)
    if path.suffix.lower() not in (".names", ".data") and not path.exists():
        journal = path.with_name(path.name + ".partial.csv")
        if journal.is_file():
            raise DataError(f"no such file, but its journal {journal.name} is there (a run that wrote it was "
                            f"interrupted): recover it with `soccerdecide data convert {journal} {path}`, or "
                            "continue the run with --resume", file=path)
        raise DataError("no such file", file=path)
    try:
        return reader(path)
    except DataError as exc:
        if exc.file is None:  # e.g. a schema the file declares is inconsistent: say which file
            raise DataError(exc.reason, file=path, row=exc.row, column=exc.column) from None
        raise


def _files_of(path: Path) -> list[Path]:
    """The file(s) a dataset path stands for (.names/.data: both)."""
    if path.suffix.lower() in (".names", ".data"):
        stem = path.with_suffix("")
        return [stem.with_name(stem.name + ".names"), stem.with_name(stem.name + ".data")]
    return [path]


def write_dataset(ds: Dataset, path: str | Path) -> Path:
    """Write atomically in the format named by the extension (.names/.data write both files)."""
    path = Path(path)
    writer = _format_of(path)[1]
    if not path.parent.exists():
        raise DataError(f"folder '{path.parent}' does not exist", file=path)
    for part in _files_of(path):
        if part.is_dir():
            raise DataError("is a folder: give a file name to write", file=part)
    writer(ds, path)
    return path
