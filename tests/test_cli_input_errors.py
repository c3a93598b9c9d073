"""Every CLI input error of issue 20 is one line (`soccerdecide: error: ...`, exit 2), never a traceback:
a folder given as a file, a non-UTF-8 `.names`, a dataset with no rows, a deeply nested or broken
model file, a CSV cut inside its last line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from soccerdecide.cli import main
from soccerdecide.data.io import write_dataset
from tests.data.conftest import make_dataset


@pytest.fixture(scope="module")
def files(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("inputs")
    for name in ("folder.csv", "folder.parquet", "folder.arff", "folder.names", "plain_folder", "out.csv"):
        (d / name).mkdir()
    ds = make_dataset(n=40)
    write_dataset(ds, d / "good.csv")
    write_dataset(_empty(ds), d / "empty.csv")
    (d / "bad.names").write_bytes(b"a, b.\nx: contin\xffuous.\n")
    (d / "bad.data").write_text("1,a\n")
    (d / "nocases.names").write_text("a, b.\nx: continuous.\n")
    (d / "nocases.data").write_text("\n")
    (d / "deep.json").write_text('{"format": "soccerdecide-model", "model": ' + "[" * 100_000 + "]" * 100_000 + "}")
    (d / "nan.json").write_text('{"format": "soccerdecide-model", "format_version": 1, "kind": "frbcs", '
                                '"kind_version": 1, "feature_names": [], "label_names": [], "model": {"w": NaN}}')
    (d / "bool.json").write_text(json.dumps({"format": "soccerdecide-model", "format_version": True, "kind": "frbcs",
                                             "kind_version": 1, "feature_names": [], "label_names": [], "model": {}}))
    cut = (d / "good.csv").read_bytes()[:-9]
    (d / "cut.csv").write_bytes(cut)
    (d / "cut.schema.json").write_bytes((d / "good.schema.json").read_bytes())
    return d


def _empty(ds):
    from soccerdecide.data import Dataset

    return Dataset(ds.X[:0], ds.y[:0], ds.schema, {k: v[:0] for k, v in ds.meta.items()}, ds.provenance)


CASES = [
    (["data", "info", "{d}/folder.csv"], "{d}/folder.csv: is a folder, not a dataset file"),
    (["data", "info", "{d}/folder.parquet"], "{d}/folder.parquet: is a folder, not a dataset file"),
    (["data", "info", "{d}/folder.arff"], "{d}/folder.arff: is a folder, not a dataset file"),
    (["data", "info", "{d}/folder.names"], "{d}/folder.names: is a folder, not a dataset file"),
    (["data", "info", "{d}/plain_folder"], "{d}/plain_folder: unknown file type '(none)' (known: .csv, .parquet, "
                                           ".arff, .names, .data, .dat)"),
    (["data", "convert", "{d}/folder.csv", "{d}/x.csv"], "{d}/folder.csv: is a folder, not a dataset file"),
    (["data", "convert", "{d}/good.csv", "{d}/out.csv"], "{d}/out.csv: is a folder: give a file name to write"),
    (["data", "critical", "{d}/good.csv", "--alpha", "1", "-o", "{d}/out.csv"],
     "{d}/out.csv: is a folder: give a file name to write"),
    (["train", "c45", "{d}/folder.csv", "-o", "{d}/m.json"], "{d}/folder.csv: is a folder, not a dataset file"),
    (["train", "frbcs", "{d}/good.csv", "-o", "{d}/plain_folder"],
     "{d}/plain_folder: is a folder, not a file (give a file name)"),
    (["humanoid", "plot", "{d}/folder.csv", "-o", "{d}/p.png"], "{d}/folder.csv: is a folder, not a dataset file"),
    (["data", "info", "{d}/bad.names"], "{d}/bad.names: line 2: not UTF-8 text (byte 0xff)"),
    (["c45", "-f", "{d}/bad"], "{d}/bad.names: line 2: not UTF-8 text (byte 0xff)"),
    (["train", "c45", "{d}/empty.csv", "-o", "{d}/m.json"],
     "{d}/empty.csv: the dataset has no rows (only its header): nothing to learn from"),
    (["train", "frbcs", "{d}/empty.csv", "-o", "{d}/m.json"],
     "{d}/empty.csv: the dataset has no rows (only its header): nothing to learn from"),
    (["train", "mlp", "{d}/empty.csv", "-o", "{d}/m.json"],
     "{d}/empty.csv: the dataset has no rows (only its header): nothing to learn from"),
    (["c45", "-f", "{d}/nocases"], "{d}/nocases.data: no cases (the file holds no data line): nothing to learn from"),
    (["rules", "{d}/deep.json"], "{d}/deep.json: not a valid model file (JSON error: nested deeper than 64 levels "
                                 "(at line 1, character 106))"),
    (["rules", "{d}/nan.json"], "{d}/nan.json: not a valid model file (JSON error: non-finite number NaN (only "
                                "finite numbers are allowed))"),
    (["rules", "{d}/bool.json"], "{d}/bool.json: field 'format_version' is missing or not an integer"),
    (["rules", "{d}/folder.csv"], None),
    (["data", "info", "{d}/cut.csv"], "{d}/cut.csv, row 41: the last line is cut off (the file ends inside this row, "
                                      "without a newline: truncated?)"),
    (["train", "c45", "{d}/cut.csv", "-o", "{d}/m.json"], "{d}/cut.csv, row 41: the last line is cut off (the file "
                                                          "ends inside this row, without a newline: truncated?)"),
]


@pytest.mark.parametrize(("argv", "message"), CASES,
                         ids=[" ".join(a[:-1] if len(a) < 3 else a[:2]) + " " + a[-1].split("/")[-1] for a, _ in CASES])
def test_one_line_errors(files, capsys, argv, message):
    code = main([a.format(d=files) for a in argv])
    out = capsys.readouterr()
    assert code == 2
    assert out.err.count("\n") == 1 and out.err.startswith("soccerdecide: error: ")
    if message is not None:
        assert out.err == f"soccerdecide: error: {message.format(d=files)}\n"
