"""Garbage in a game log never crashes the reader: each bad line is kept, counted and reported.

And input that is not a log at all fails with one exact line naming the file and where.
"""

from __future__ import annotations

import gzip
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from soccerdecide.errors import DataError
from soccerdecide.soccer2d.server.logs.rcg import read_rcg
from soccerdecide.soccer2d.server.logs.rcl import read_rcl

from ..shared_paths import SHARED

ULG5 = SHARED / "rcss2d" / "helios_vs_helios_ulg5_first100.rcg.gz"
RCL = SHARED / "rcss2d" / "helios_vs_helios_ulg6_first500.rcl.gz"

with gzip.open(ULG5, "rb") as _fh:
    _ALL = _fh.read().split(b"\n")
# a small valid log: header, parameters, types, events and the first 12 shows
BASE: list[bytes] = [x for x in _ALL if not x.startswith(b"(show ")] [:-1] + [
    x for x in _ALL if x.startswith(b"(show ")][:12]
SHOW_LINES = [x for x in BASE if x.startswith(b"(show ")]


def blank(line: bytes) -> bool:
    """The reader skips lines that are whitespace only (as `str.strip` sees them)."""
    return not line.decode("utf-8", "surrogateescape").strip()


printable = st.text(st.characters(blacklist_categories=("Cs",), blacklist_characters="\n"), min_size=1,
                    max_size=80).map(lambda s: s.encode("utf-8"))
random_bytes = st.binary(min_size=1, max_size=80).map(lambda b: b.replace(b"\n", b""))
# parentheses and the letters of "show" but no 'b': can never form a known record
paren_soup = st.text(st.sampled_from("() show0123456789.-x\""), min_size=1, max_size=120).map(str.encode)
truncated_show = st.tuples(st.sampled_from(SHOW_LINES), st.floats(0.0, 1.0)).map(
    lambda t: t[0][:max(1, min(len(t[0].rstrip()) - 1, int(len(t[0]) * t[1])))])
garbage = st.one_of(printable, random_bytes, paren_soup, truncated_show).filter(lambda g: not blank(g))


def _base_log(tmp: Path):
    path = tmp / "base.rcg"
    path.write_bytes(b"\n".join(BASE) + b"\n")
    return read_rcg(path)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(inserts=st.lists(st.tuples(st.integers(1, len(BASE)), garbage), min_size=1, max_size=6),
       gz=st.booleans())
def test_garbage_lines_are_counted_and_valid_lines_all_read(tmp_path_factory, inserts, gz) -> None:
    tmp = tmp_path_factory.mktemp("garbage")
    clean = _base_log(tmp)
    marked = [(False, x) for x in BASE]
    for pos, junk in sorted(inserts, key=lambda t: t[0], reverse=True):
        marked.insert(pos, (True, junk))
    data = b"\n".join(x for _, x in marked) + b"\n"
    path = tmp / ("g.rcg.gz" if gz else "g.rcg")
    path.write_bytes(gzip.compress(data) if gz else data)
    log = read_rcg(path)
    junk_rows = [k + 1 for k, (is_junk, _) in enumerate(marked) if is_junk]
    assert len(log.unknown_lines) == len(inserts)
    assert [u.row for u in log.unknown_lines] == junk_rows
    assert all(u.reason for u in log.unknown_lines)
    assert log.shows.__len__() == len(clean.shows)
    for a, b in zip(log.shows, clean.shows, strict=True):
        assert (a.time, a.ball, a.players, a.playmode, a.score, a.stoppage) == (
            b.time, b.ball, b.players, b.playmode, b.score, b.stoppage)
    assert log.playmodes == clean.playmodes and log.teams == clean.teams
    assert log.server_param == clean.server_param and log.player_types == clean.player_types
    assert len(str(log.summary()).splitlines()) >= 8  # the report prints whatever the garbage is


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(junk=st.lists(garbage.filter(lambda g: not g[:1].isdigit()), min_size=1, max_size=5))
def test_rcl_garbage_is_counted(tmp_path_factory, junk) -> None:
    tmp = tmp_path_factory.mktemp("rclg")
    good = [b"0,0\tRecv A_1: (init A (version 19))", b"1,0\t(referee kick_off_l)", b"2,0\tRecv A_1: (dash 1)"]
    path = tmp / "x.rcl"
    path.write_bytes(b"\n".join(good[:1] + junk + good[1:]) + b"\n")
    log = read_rcl(path)
    assert len(log) == 3 and len(log.unknown_lines) == len(junk)
    assert [u.row for u in log.unknown_lines] == list(range(2, 2 + len(junk)))


@pytest.mark.parametrize(("content", "message"), [
    (b"", "row 1: empty file, expected a game log (ULG4/ULG5/ULG6 text or ULG\\x03 binary)"),
    (b"  \n\n", "row 1: empty file, expected a game log (ULG4/ULG5/ULG6 text or ULG\\x03 binary)"),
    (b"hello\n(show 1)\n", "row 1: not a text game log: first line is 'hello', expected ULG4, ULG5 or ULG6"),
    (b"zO\x95\x99ab\x1e\n", "row 1: not a text game log: first line is 'zO\\x95\\x99ab\\x1e', expected ULG4, ULG5 "
                              "or ULG6"),
    (b"0,20\tRecv HELIOS_A_1: (init HELIOS_A (version 18))\n", "row 1: this is a command log (.rcl), not a game "
                                                              "log: give the .rcg (the .rcl next to it is read with it)"),
    (b"ULG7\n", "row 1: game log version 7 is not supported (text 4, 5, 6 and binary 3 are)"),
    (b"ULG55\n", "row 1: not a text game log: first line is 'ULG55', expected ULG4, ULG5 or ULG6"),
    (b'[{"type": "show"}]', "row 1: JSON game logs (game_log_version -1) are not supported; write text logs "
                            "(version 6)"),
    (b"\x1f\x8bnot really gzip", "not a readable gzip file (Unknown compression method)"),
])
def test_not_a_log_is_one_exact_line(tmp_path: Path, content: bytes, message: str) -> None:
    path = tmp_path / "bad.rcg"
    path.write_bytes(content)
    with pytest.raises(DataError) as err:
        read_rcg(path)
    sep = ", " if message.startswith("row") else ": "
    assert str(err.value) == f"{path}{sep}{message}"
    assert "\n" not in str(err.value)


def test_unreadable_paths(tmp_path: Path) -> None:
    with pytest.raises(DataError) as err:
        read_rcg(tmp_path / "missing.rcg")
    assert str(err.value) == f"{tmp_path / 'missing.rcg'}: cannot read log: No such file or directory"
    with pytest.raises(DataError) as err:
        read_rcg(tmp_path)
    assert str(err.value) == f"{tmp_path}: cannot read log: it is a directory"
    empty = tmp_path / "e.rcl"
    empty.write_bytes(b"")
    with pytest.raises(DataError) as err:
        read_rcl(empty)
    assert str(err.value) == f"{empty}, row 1: empty file, expected a command log (time,stoppage<TAB>message lines)"


def test_cut_off_gzip_keeps_what_was_logged(tmp_path: Path) -> None:
    """A game that crashed mid-write: the gzip stream ends early, the shows before the cut are kept."""
    raw = ULG5.read_bytes()
    path = tmp_path / "cut.rcg.gz"
    path.write_bytes(raw[:len(raw) * 2 // 3])
    log = read_rcg(path)
    assert 10 < len(log.shows) < 100
    assert log.warnings and log.warnings[0].startswith("gzip stream ends early (file cut off?); kept the ")
    assert len(log.unknown_lines) <= 1  # the last, cut line (if the cut fell inside one)
    full = read_rcg(ULG5)
    assert log.shows == full.shows[:len(log.shows)]
    s = str(log.summary())
    assert "warning    gzip stream ends early" in s
    cut_rcl = tmp_path / "cut.rcl.gz"
    rcl_raw = RCL.read_bytes()
    cut_rcl.write_bytes(rcl_raw[:len(rcl_raw) // 2])
    entries = read_rcl(cut_rcl)
    assert len(entries) > 1000 and entries.warnings[0].startswith("gzip stream ends early")


def test_gzip_members_and_trailing_bytes(tmp_path: Path) -> None:
    data = gzip.decompress(ULG5.read_bytes())
    cut = data.index(b"(show 50 ")
    multi = tmp_path / "multi.rcg.gz"
    multi.write_bytes(gzip.compress(data[:cut]) + gzip.compress(data[cut:]))  # as `cat a.gz b.gz`
    full = read_rcg(ULG5)
    log = read_rcg(multi)
    assert log.shows == full.shows and log.warnings == []
    trailing = tmp_path / "trailing.rcg.gz"
    trailing.write_bytes(ULG5.read_bytes() + b"garbage!")
    log = read_rcg(trailing)
    assert log.shows == full.shows
    assert log.warnings == [f"gzip data corrupt (Not a gzipped file (b'ga')); kept the {len(data)} bytes "
                            "decoded before it"]
