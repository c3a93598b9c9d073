"""Bounded memory on every log reader (.rcg text and binary, .rcl): they stream, and stop with one line
after a bounded amount of input they cannot read; fuzzed whole files only ever give a log or a
one-line DataError."""

from __future__ import annotations

import gzip
import subprocess
import sys
import tracemalloc
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from soccerdecide.errors import DataError
from soccerdecide.soccer2d.server.logs import reader as rcg_reader
from soccerdecide.soccer2d.server.logs import source
from soccerdecide.soccer2d.server.logs.rcg import read_rcg
from soccerdecide.soccer2d.server.logs.rcl import read_rcl
from soccerdecide.soccer2d.server.logs.summary import describe, printable

from ..shared_paths import SHARED

ULG5 = SHARED / "rcss2d" / "helios_vs_helios_ulg5_first100.rcg.gz"
RCL = SHARED / "rcss2d" / "helios_vs_helios_ulg6_first500.rcl.gz"
MB = 1 << 20


def nul_bomb(path: Path, header: bytes, megabytes: int) -> Path:
    """The issue's file: a ~150 KB gzip holding a header and `megabytes` MB of NUL bytes."""
    with gzip.open(path, "wb", compresslevel=9) as fh:
        fh.write(header)
        zeros = b"\0" * MB
        for _ in range(megabytes):
            fh.write(zeros)
    return path


def peak_mb(fn) -> tuple[object, float]:
    tracemalloc.start()
    try:
        try:
            result = fn()
        except DataError as exc:
            result = exc
        return result, tracemalloc.get_traced_memory()[1] / MB
    finally:
        tracemalloc.stop()


def test_the_issues_nul_bomb_stops_with_one_line_in_bounded_memory(tmp_path):
    bomb = nul_bomb(tmp_path / "bomb.rcg.gz", b"ULG6\n", 150)
    assert bomb.stat().st_size < 200_000
    err, peak = peak_mb(lambda: read_rcg(bomb))
    assert isinstance(err, DataError)
    assert str(err) == (f"{bomb}, row 2: stopped reading: more than 1 MiB or 10,000 lines of input it cannot read "
                        "(1 line, 1,114,107 bytes; the first: line of more than 1,048,576 bytes, longer than any log "
                        "line); not a game log")
    assert peak < 8, peak  # was past 9 GB


def test_a_binary_nul_bomb_stops_too(tmp_path):
    bomb = nul_bomb(tmp_path / "bomb3.rcg.gz", b"ULG\x03", 3)
    err, peak = peak_mb(lambda: read_rcg(bomb))
    assert str(err) == f"{bomb}: stopped reading: more than 64 KiB of empty (NO_INFO) records; not a game log"
    assert peak < 8, peak


def test_log_info_on_the_bomb_is_one_line_and_small(tmp_path):
    """The CLI process as a whole: one line, and no more memory than reading a real log takes."""
    bomb = nul_bomb(tmp_path / "bomb.rcg.gz", b"ULG6\n", 20)

    def run(path: Path) -> tuple[subprocess.CompletedProcess, float]:
        code = ("import resource, sys; from soccerdecide.cli import main; rc = main(['soccer2d', 'log-info', "
                f"{str(path)!r}]); sys.stdout.flush(); print('MAXRSS', resource.getrusage(resource.RUSAGE_SELF)"
                ".ru_maxrss, file=sys.stderr); sys.exit(rc)")
        r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
        rss = float(r.stderr.rsplit("MAXRSS", 1)[1]) / 1024
        return r, rss

    r, rss = run(bomb)
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.splitlines()[0].startswith(f"soccerdecide: error: {bomb}, row 2: stopped reading: ")
    assert len(r.stderr.splitlines()) == 2  # the error line (+ the RSS line of this test)
    _, rss_real = run(ULG5)
    assert rss < rss_real + 64, (rss, rss_real)


def test_many_unknown_lines_stop_after_the_bound_and_keep_what_came_before(tmp_path):
    good = gzip.decompress(ULG5.read_bytes())
    path = tmp_path / "tail.rcg"
    path.write_bytes(good + b"garbage line\n" * (source.MAX_UNREADABLE_LINES + 500))
    log = read_rcg(path)
    assert len(log.shows) == len(read_rcg(ULG5).shows)
    assert len(log.unknown_lines) == source.MAX_UNREADABLE_LINES + 1
    stop_row = good.count(b"\n") + source.MAX_UNREADABLE_LINES + 1
    assert log.warnings[-1].startswith(f"row {stop_row}: stopped reading: "
                                       "more than 1 MiB or 10,000 lines of input it cannot read")
    assert log.warnings[-1].endswith(f"the {len(log.shows)} shows before it are kept")
    text = describe(str(path))
    assert "warning    row " in text and "stopped reading" in text


def test_more_records_than_a_game_holds_stop(tmp_path, monkeypatch):
    monkeypatch.setattr(rcg_reader, "MAX_RECORDS", 40)  # the text reader's bound
    good = gzip.decompress(ULG5.read_bytes())
    path = tmp_path / "long.rcg"
    path.write_bytes(good)
    log = read_rcg(path)
    assert 0 < len(log.shows) < 40
    assert "stopped reading: more than 40 records, more than a game log holds" in log.warnings[-1]


def test_an_rcl_with_a_garbage_tail_and_an_rcl_bomb(tmp_path):
    good = gzip.decompress(RCL.read_bytes())
    path = tmp_path / "x.rcl"
    path.write_bytes(good[:20_000].rsplit(b"\n", 1)[0] + b"\n" + b"\0" * (3 * MB))
    log, peak = peak_mb(lambda: read_rcl(path))
    assert len(log) > 100 and "stopped reading" in log.warnings[-1] and peak < 12
    bomb = nul_bomb(tmp_path / "b.rcl.gz", b"", 20)
    err, peak = peak_mb(lambda: read_rcl(bomb))
    assert isinstance(err, DataError) and "stopped reading" in str(err) and peak < 8


def test_printable_cuts_before_it_converts():
    _, peak = peak_mb(lambda: printable("\0" * (50 * MB)))
    assert printable("\0" * 1000, 20).endswith("...") and peak < 60  # the input itself is 50 MB


def test_lines_cut_across_chunks_come_out_whole():
    data = b"".join(b"line %d\n" % i for i in range(5000)) + b"last"
    chunks = [data[i:i + 7] for i in range(0, len(data), 7)]
    lines = list(source.iter_lines(iter(chunks)))
    assert [ln for _, ln, _ in lines] == data.split(b"\n")
    assert [r for r, _, _ in lines] == list(range(1, 5002))


# ---------------------------------------------------------------- fuzz: whole files

_HEADERS = st.sampled_from([b"ULG6\n", b"ULG5\n", b"ULG4\n", b"ULG\x03", b"", b"0,0\t"])
_SHOW = next(x for x in gzip.decompress(ULG5.read_bytes()).split(b"\n") if x.startswith(b"(show "))


def _mutate(data: bytes, edits: list[tuple[int, int]]) -> bytes:
    b = bytearray(data)
    for pos, val in edits:
        b[pos % len(b)] = val
    return bytes(b)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(header=_HEADERS, body=st.one_of(st.binary(max_size=3000),
                                       st.lists(st.integers(0, len(_SHOW) - 1).flatmap(
                                           lambda i: st.tuples(st.just(i), st.integers(0, 255))), max_size=8)
                                       .map(lambda e: _mutate(_SHOW, e) + b"\n")),
       gz=st.booleans(), cut=st.integers(0, 50))
def test_any_file_is_a_log_or_one_data_error(tmp_path_factory, header, body, gz, cut):
    data = header + body
    if gz:
        data = gzip.compress(data)
        data = data[:len(data) - cut] if cut < len(data) else data
    path = tmp_path_factory.mktemp("fz") / "f.rcg"
    path.write_bytes(data)
    for reader in (read_rcg, read_rcl, describe):
        try:
            reader(path) if reader is not describe else reader(str(path))
        except DataError as exc:
            assert "\n" not in str(exc) and str(exc).startswith(str(path))
