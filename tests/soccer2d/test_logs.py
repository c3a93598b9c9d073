"""Game and command logs: the real server's logs round-trip byte for byte; ours have its layout."""

from __future__ import annotations

import gzip
import re
from pathlib import Path

import pytest

from soccerdecide.errors import DataError
from soccerdecide.soccer2d.server.logs.rcg import format_show, parse_show, read_rcg
from soccerdecide.soccer2d.server.logs.rcl import read_rcl
from soccerdecide.soccer2d.server.match import Match
from soccerdecide.soccer2d.server.params import ServerParams
from soccerdecide.soccer2d.team.teams import make_teams

from ..shared_paths import SHARED

REAL = SHARED / "rcss2d"
ULG6 = REAL / "helios_vs_helios_ulg6_first500.rcg.gz"
ULG5 = REAL / "helios_vs_helios_ulg5_first100.rcg.gz"
RCL = REAL / "helios_vs_helios_ulg6_first500.rcl.gz"


def structure(line: str) -> str:
    """A show line with every number replaced by N: what must agree between logs."""
    return re.sub(r"-?\d+(\.\d+)?(e[-+]\d+)?|0x[0-9a-f]+", "N", line)


@pytest.fixture(scope="module")
def short_game(tmp_path_factory) -> tuple[Path, Path]:
    folder = tmp_path_factory.mktemp("game")
    left, right = make_teams("simple", "simple")
    rcg, rcl = folder / "g.rcg", folder / "g.rcl"
    # 50-cycle halves: the whole game (both halves, time over) in a few seconds
    Match(left, right, seed=4, rcg=rcg, rcl=rcl, kick_off_wait=10,
          server_params=ServerParams(half_time=5)).run()
    return rcg, rcl


@pytest.mark.parametrize(("path", "version"), [(ULG6, 6), (ULG5, 5)])
def test_real_show_lines_round_trip_byte_for_byte(path: Path, version: int) -> None:
    n = 0
    with gzip.open(path, "rt") as fh:
        for line in fh:
            if line.startswith("(show "):
                assert format_show(parse_show(line.rstrip("\n")), version) == line.rstrip("\n")
                n += 1
    assert n >= 100


def test_real_log_read() -> None:
    log = read_rcg(ULG6)
    assert log.version == 6 and len(log.player_types) == 18
    assert log.team_names == ("HELIOS_A", "HELIOS_B")
    assert log.playmodes[:3] == [(1, "kick_off_l"), (24, "play_on"), (157, "corner_kick_l")]
    assert sum(1 for s in log.shows if s.time == 291) == 31  # stopped clock after the foul
    p = log.shows[0].player("r", 11)
    assert (p.x, p.stamina, p.capacity, p.counts[-1]) == (14.6306, 7975.86, 130552.0, 0)


def test_our_log_has_the_real_layout(short_game) -> None:
    rcg, _ = short_game
    ours = rcg.read_text().splitlines()
    assert ours[0] == "ULG6"
    assert ours[1].startswith("(server_param ") and ours[2].startswith("(player_param ")
    assert all(x.startswith("(player_type (id ") for x in ours[3:21])
    assert re.fullmatch(r"\(playmode 1 \w+\)", ours[21]) and ours[22] == "(team 1 simple_A simple_B 0 0)"
    with gzip.open(ULG6, "rt") as fh:
        real = fh.read().splitlines()
    key = re.compile(r"\((\w+) ")
    for k in (1, 2, 3):
        assert key.findall(ours[k]) == key.findall(real[k])  # same parameters, same order
    real_show = structure(next(x for x in real if x.startswith("(show ")))
    real_show = real_show.replace(" (f l N)", "").replace(" (f r N)", "")
    our_show = structure(next(x for x in ours if x.startswith("(show ")))
    assert our_show == real_show


def test_our_log_reads_back(short_game) -> None:
    rcg, rcl = short_game
    log = read_rcg(rcg)
    times = [s.time for s in log.shows]
    assert 50 not in times  # no show at half time, as the real server
    assert times[-1] == 100 and log.shows[-1].playmode == "time_over"
    assert all(len(s.players) == 22 for s in log.shows)
    lines = rcg.read_text().splitlines()
    shows = [x for x in lines if x.startswith("(show ")]
    assert [format_show(parse_show(x), 6) for x in shows] == shows
    entries = read_rcl(rcl)
    assert {e.kind for e in entries} == {"player", "referee"}
    refs = [e.text for e in entries if e.kind == "referee"]
    assert refs[0] == "kick_off_l" and "half_time" in refs and refs[-1] == "time_over"
    assert entries[0].text == "(init simple_A (version 19) (goalie))"


def test_log_version_5(tmp_path: Path) -> None:
    left, right = make_teams("simple", "simple")
    rcg = tmp_path / "g5.rcg.gz"
    Match(left, right, seed=1, rcg=rcg, log_version=5, kick_off_wait=2).run(20)
    log = read_rcg(rcg)
    assert log.version == 5
    p = log.shows[0].players[0]
    assert p.focus_point is None and len(p.counts) == 11 and p.capacity is not None


def test_real_rcl_read() -> None:
    entries = read_rcl(RCL)
    kicks = [e for e in entries if e.kind == "player" and "(kick " in e.text]
    assert kicks[0].time == 23 and kicks[0].team == "HELIOS_A" and kicks[0].unum == 11
    assert kicks[0].commands[0] == "(kick 100 -80.0249)"
    assert (0, 174, "referee", None, None, "kick_off_l") in [
        (e.time, e.stoppage, e.kind, e.team, e.unum, e.text) for e in entries]


def test_bad_log_files(tmp_path: Path) -> None:
    bad = tmp_path / "x.rcg"
    bad.write_text("hello\n")
    with pytest.raises(DataError, match=r"x.rcg, row 1: not a text game log: first line is 'hello'"):
        read_rcg(bad)
    broken = tmp_path / "y.rcg"
    broken.write_text("ULG6\n(show 1 ((b) 0 0 0 0) ((l 1) zz))\n")
    log = read_rcg(broken)  # a malformed line is kept and reported, not fatal
    assert log.shows == [] and log.unknown_lines == [(2, "(show 1 ((b) 0 0 0 0) ((l 1) zz))")]
    assert log.unknown_lines[0].reason == "malformed show line: show line does not close after its last player"
    rcl = tmp_path / "z.rcl"
    rcl.write_text("12 Recv x\n")
    with pytest.raises(DataError, match=r"z.rcl, row 1: not a command log: expected 'time,stoppage<TAB>message'"):
        read_rcl(rcl)
    with pytest.raises(DataError, match="cannot read log"):
        read_rcg(tmp_path / "missing.rcg")
