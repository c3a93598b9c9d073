"""`soccerdecide data info|critical|convert|sample`: look at, balance, convert datasets; write samples."""

from __future__ import annotations

import argparse


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("data", help="inspect, balance (critical rows) and convert datasets",
                              description="Inspect, balance and convert datasets "
                              "(.csv + .schema.json, .parquet, .arff, C4.5 .names/.data, KEEL .dat).")
    sub = p.add_subparsers(dest="data_command", metavar="ACTION", required=True)

    info = sub.add_parser("info", help="rows, columns, class histogram and provenance of a dataset")
    info.add_argument("file", help="dataset file")
    info.set_defaults(func=run_info)

    crit = sub.add_parser("critical", help="keep the alpha rows before and after each label change (seed A)")
    crit.add_argument("file", help="input dataset")
    crit.add_argument("--alpha", type=int, required=True, help="rows kept on each side of a label change")
    crit.add_argument("--episode-column", default="episode",
                      help="bookkeeping column that separates episodes (default: episode)")
    crit.add_argument("-o", "--output", required=True, help="output dataset (format by extension)")
    crit.set_defaults(func=run_critical)

    conv = sub.add_parser("convert", help="convert between formats (by extension)")
    conv.add_argument("input", help="input dataset")
    conv.add_argument("output", help="output dataset")
    conv.set_defaults(func=run_convert)

    samp = sub.add_parser("sample", help="write a sample dataset (iris, wine, golf) to try things with")
    samp.add_argument("name", choices=("iris", "wine", "golf"), help="which sample")
    samp.add_argument("-o", "--output", required=True, help="output dataset (format by extension; .names "
                                                            "writes STEM.names and STEM.data)")
    samp.set_defaults(func=run_sample)


def _console():
    from rich.console import Console

    return Console(highlight=False, soft_wrap=True)


def histogram_table(title: str, columns: list[str], rows: list[tuple]):
    from rich.table import Table

    table = Table(title=title, title_justify="left")
    for i, c in enumerate(columns):
        table.add_column(c, justify="left" if i == 0 else "right")
    for r in rows:
        table.add_row(*[str(v) for v in r])
    return table


def _read(path: str):
    """The dataset, and a note when it is a journal whose cut-off last row was dropped."""
    from soccerdecide.data.csvio import JOURNAL_SUFFIX
    from soccerdecide.data.io import read_dataset
    from soccerdecide.data.recorder import read_journal

    if not path.endswith(JOURNAL_SUFFIX):
        return read_dataset(path), None
    ds, dropped = read_journal(path)
    note = (f"{path}: journal of an interrupted run; dropped {dropped} cut-off last row (the run stopped "
            "while writing it), kept the {n} complete rows") if dropped else None
    return ds, None if note is None else note.replace("{n}", str(ds.n_rows))


def run_info(args: argparse.Namespace) -> int:
    ds, note = _read(args.file)
    con = _console()
    if note:
        con.print(note)
    con.print(f"[bold]{args.file}[/bold]: {ds.n_rows} rows, {len(ds.feature_names)} features, "
              f"label '{ds.schema.label}' with {len(ds.classes)} classes")
    cols = histogram_table("Columns", ["column", "role", "unit"],
                           [(f.name, f"feature ({f.kind})", f.unit) for f in ds.schema.features]
                           + [(ds.schema.label, "label", "")]
                           + [(b.name, f"bookkeeping ({b.kind})", b.unit) for b in ds.schema.bookkeeping])
    con.print(cols)
    total = max(ds.n_rows, 1)
    hist = ds.class_histogram()
    con.print(histogram_table("Class histogram", ["class", "value", "rows", "share"],
                              [(name, value, n, f"{100 * n / total:.1f}%")
                               for (name, n), value in zip(hist.items(), ds.classes, strict=True)]))
    prov = ds.provenance
    con.print(f"provenance: source={prov.source or '-'} seed={prov.seed} tool={prov.tool_version or '-'} "
              f"created={prov.created_at or '-'}")
    for k, v in prov.extra.items():
        con.print(f"  {k}: {v}")
    return 0


def run_critical(args: argparse.Namespace) -> int:
    from soccerdecide.data.critical import select_critical
    from soccerdecide.data.io import read_dataset, write_dataset
    from soccerdecide.errors import SoccerdecideError

    ds = read_dataset(args.file)
    out, report = select_critical(ds, args.alpha, args.episode_column)
    if out.n_rows == 0:
        raise SoccerdecideError(f"{args.file}: alpha={args.alpha} selects no rows "
                                f"({report.changes} label changes); nothing written")
    write_dataset(out, args.output)
    con = _console()
    con.print(f"{report.changes} label changes; kept {report.rows_after} of {report.rows_before} rows "
              f"(alpha={args.alpha}) -> {args.output}")
    con.print(histogram_table("Class histogram", ["class", "before", "after"], report.as_table()))
    return 0


def run_convert(args: argparse.Namespace) -> int:
    from soccerdecide.data.io import write_dataset

    ds, note = _read(args.input)
    if note:
        print(note)
    write_dataset(ds, args.output)
    print(f"{args.input} -> {args.output}: {ds.n_rows} rows")
    return 0


def run_sample(args: argparse.Namespace) -> int:
    from soccerdecide.data.io import write_dataset
    from soccerdecide.data.samples import sample

    ds = sample(args.name)
    write_dataset(ds, args.output)
    print(f"{args.name}: {ds.n_rows} rows, {len(ds.feature_names)} features, {len(ds.classes)} classes "
          f"-> {args.output}")
    return 0
