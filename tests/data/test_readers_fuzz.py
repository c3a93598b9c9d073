"""Fuzz every dataset reader (.csv + sidecar, plain .csv, .parquet, .arff, .names/.data): any bytes,
and mutations of valid files, give a Dataset or one DataError line naming the file, nothing else."""

from __future__ import annotations

from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from soccerdecide.data.io import read_dataset, write_dataset
from soccerdecide.errors import SoccerdecideError
from tests.data.conftest import make_dataset

FUZZ = settings(max_examples=int(__import__("os").environ.get("FUZZ_EXAMPLES", "120")), deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


def _valid_files(root: Path) -> dict[str, dict[str, bytes]]:
    ds = make_dataset(n=12)
    out: dict[str, dict[str, bytes]] = {}
    for ext, parts in ((".csv", (".csv", ".schema.json")), (".parquet", (".parquet",)), (".arff", (".arff",)),
                       (".names", (".names", ".data"))):
        write_dataset(ds, root / f"v{ext}")
        out[ext] = {p: (root / f"v{p}").read_bytes() for p in parts}
    return out


_TEMPLATE_DIR: dict[str, dict[str, bytes]] = {}


def valid(tmp_root: Path) -> dict[str, dict[str, bytes]]:
    if not _TEMPLATE_DIR:
        _TEMPLATE_DIR.update(_valid_files(tmp_root))
    return _TEMPLATE_DIR


def mutate(data: bytes, edits: list[tuple[float, int, int]]) -> bytes:
    """Edits at relative positions: replace a byte, delete a run, or insert a byte."""
    b = bytearray(data)
    for where, op, val in edits:
        if not b:
            break
        i = min(int(where * len(b)), len(b) - 1)
        if op == 0:
            b[i] = val
        elif op == 1:
            del b[i:i + 1 + val % 16]
        else:
            b.insert(i, val)
    return bytes(b)


_edits = st.lists(st.tuples(st.floats(0, 1), st.integers(0, 2), st.integers(0, 255)), min_size=1, max_size=6)


def _read_or_one_line(path: Path) -> None:
    try:
        ds = read_dataset(path)
    except SoccerdecideError as exc:
        text = str(exc)
        assert "\n" not in text, text
        assert text.startswith(str(path.with_suffix(""))), text  # names the file (or its .data/.schema.json)
        return
    assert ds.X.shape[0] == ds.y.shape[0]


@FUZZ
@given(ext=st.sampled_from([".csv", ".parquet", ".arff", ".names"]), part=st.integers(0, 1), edits=_edits)
def test_mutated_files_are_read_or_refused_in_one_line(tmp_path_factory, ext, part, edits):
    root = tmp_path_factory.mktemp("fz")
    files = valid(tmp_path_factory.mktemp("valid"))[ext]
    names = list(files)
    target = names[part % len(names)]
    for p, data in files.items():
        (root / f"v{p}").write_bytes(mutate(data, edits) if p == target else data)
    _read_or_one_line(root / f"v{ext}")


@FUZZ
@given(ext=st.sampled_from([".csv", ".parquet", ".arff", ".names"]), data=st.binary(max_size=600),
       text=st.text(max_size=300))
def test_arbitrary_bytes_are_read_or_refused_in_one_line(tmp_path_factory, ext, data, text):
    root = tmp_path_factory.mktemp("fz")
    for payload, name in ((data, "b"), (text.encode("utf-8", "surrogatepass"), "t")):
        path = root / f"{name}{ext}"
        path.write_bytes(payload)
        if ext == ".names":
            path.with_suffix(".data").write_bytes(payload[::-1])
        _read_or_one_line(path)
