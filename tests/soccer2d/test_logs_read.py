"""Reading game logs: the real server's logs, formats 4/5/6, bookkeeping (repeats, gaps, scores), rcl, log-info.

Expected values are computed independently of the reader, from the raw text with plain regular
expressions (what `grep` would count), not from the reader's own output.
"""

from __future__ import annotations

import gzip
import re
from collections import Counter
from pathlib import Path

import pytest

from soccerdecide.cli import main
from soccerdecide.soccer2d.server.logs.rcg import format_show, read_rcg
from soccerdecide.soccer2d.server.logs.rcl import read_rcl
from soccerdecide.soccer2d.server.match import Match
from soccerdecide.soccer2d.server.params import ServerParams
from soccerdecide.soccer2d.team.teams import make_teams

from ..shared_paths import SHARED

REAL = SHARED / "rcss2d"
ULG6 = REAL / "helios_vs_helios_ulg6_first500.rcg.gz"
ULG5 = REAL / "helios_vs_helios_ulg5_first100.rcg.gz"
RCL = REAL / "helios_vs_helios_ulg6_first500.rcl.gz"
SHOW_TIME = re.compile(r"^\(show (\d+) ", re.M)


def raw_lines(path: Path) -> list[str]:
    with gzip.open(path, "rt") as fh:
        return fh.read().split("\n")


def expected_bookkeeping(lines: list[str]) -> tuple[list[int], list[str], list[tuple[int, int]]]:
    """Per show line, from the raw text: its time, the last playmode before it, the last score before it."""
    times, modes, scores = [], [], []
    mode, score = "", (0, 0)
    for line in lines:
        if m := re.match(r"^\(playmode \d+ (\w+)\)$", line):
            mode = m.group(1)
        elif m := re.match(r"^\(team \d+ \S+ \S+ (\d+) (\d+)\)$", line):
            score = (int(m.group(1)), int(m.group(2)))
        elif m := SHOW_TIME.match(line):
            times.append(int(m.group(1)))
            modes.append(mode)
            scores.append(score)
    return times, modes, scores


@pytest.fixture(scope="module")
def short_game(tmp_path_factory) -> tuple[Path, Path]:
    """A whole game with 300-cycle halves (30 s): both logs of our simulator."""
    folder = tmp_path_factory.mktemp("game2")
    left, right = make_teams("simple", "simple")
    rcg, rcl = folder / "g.rcg", folder / "g.rcl"
    Match(left, right, seed=4, rcg=rcg, rcl=rcl, kick_off_wait=10,
          server_params=ServerParams(half_time=30)).run()
    return rcg, rcl


@pytest.mark.parametrize("path", [ULG6, ULG5], ids=["ulg6", "ulg5"])
def test_real_logs_parse_with_zero_unknown_lines(path: Path) -> None:
    lines = raw_lines(path)
    log = read_rcg(path)
    assert log.unknown_lines == [] and log.warnings == []
    times, modes, scores = expected_bookkeeping(lines)
    assert [s.time for s in log.shows] == times
    assert [s.playmode for s in log.shows] == modes
    assert [s.score for s in log.shows] == scores
    counts = Counter(times)
    assert log.repeated_cycles() == {t: n for t, n in counts.items() if n > 1}
    assert log.missing_cycles() == [t for t in range(min(times), max(times) + 1) if t not in counts]
    assert all(len(s.players) == 22 for s in log.shows)
    assert log.team_names == ("HELIOS_A", "HELIOS_B") and log.final_score == (0, 0)
    assert len(log.player_types) == sum(x.startswith("(player_type ") for x in lines)
    assert log.format == "text" and log.compressed


def test_real_ulg6_counts() -> None:
    log = read_rcg(ULG6)
    # the file: 530 show lines over cycles 1..500; cycle 291 (foul_charge_l, clock stopped) x31
    assert (len(log.shows), log.shows[0].time, log.shows[-1].time) == (530, 1, 500)
    assert log.repeated_cycles() == {291: 31} and log.missing_cycles() == []
    at291 = [s for s in log.shows if s.time == 291]
    assert [s.stoppage for s in at291] == list(range(31))
    assert {(s.time, s.stoppage) for s in log.shows}.__len__() == len(log.shows)  # a frame's identity
    assert log.frame(291, 30) is at291[-1] and log.show_at(291) is at291[-1]
    assert [s.playmode for s in at291] == ["play_on"] + ["foul_charge_l"] * 30
    first_show_row = next(k for k, x in enumerate(raw_lines(ULG6), start=1) if x.startswith("(show "))
    assert log.shows[0].row == first_show_row == 24 and log.shows[0].teams == ("HELIOS_A", "HELIOS_B")


def test_rcg_repeat_index_is_the_rcl_stoppage() -> None:
    """The frame (T, k) of the rcg is what the players answered at rcl (T, k): the say counter and the
    attention target set by a command at (291, S) first show in frame (291, S + 1)."""
    log = read_rcg(ULG6)
    frames = {(s.time, s.stoppage): s for s in log.shows}
    checked = 0
    for e in read_rcl(RCL):
        if e.kind != "player" or e.time != 291 or e.stoppage >= 30:
            continue
        side = "l" if e.team == "HELIOS_A" else "r"
        before = frames[(291, e.stoppage)].player(side, e.unum)
        after = frames[(291, e.stoppage + 1)].player(side, e.unum)
        if "(say " in e.text:
            assert after.counts[7] == before.counts[7] + 1
            checked += 1
        if m := re.search(r"\(attentionto our (\d+)\)", e.text):
            assert after.focus == (side, int(m.group(1)))
            checked += 1
    assert checked > 100
    # the rcl has S = 0..31 at 291; S = 31 holds only the referee's free_kick_r, and no frame is logged
    s291 = {e.stoppage for e in read_rcl(RCL) if e.time == 291}
    assert s291 == set(range(32))
    assert [(e.kind, e.text) for e in read_rcl(RCL) if (e.time, e.stoppage) == (291, 31)] == [
        ("referee", "free_kick_r")]
    assert log.playmodes[log.playmodes.index((292, "free_kick_r"))] == (292, "free_kick_r")


def test_our_game_bookkeeping(short_game) -> None:
    rcg, _ = short_game
    lines = rcg.read_text().split("\n")
    log = read_rcg(rcg)
    assert log.unknown_lines == []
    times, modes, scores = expected_bookkeeping(lines)
    assert [s.time for s in log.shows] == times and [s.playmode for s in log.shows] == modes
    assert [s.score for s in log.shows] == scores
    assert log.missing_cycles() == [300]  # no frame at half time (cycle 300 of 600), as the real server
    goals = [t for t, m in log.playmodes if m in ("goal_l", "goal_r")]
    assert len(goals) == 2, "seed 4 ends 1-1"
    team_lines = [x for x in lines if x.startswith("(team ")]
    last = team_lines[-1][1:-1].split()
    assert log.final_score == (int(last[4]), int(last[5])) == log.shows[-1].score
    assert sum(log.final_score) == len(goals)
    for t in goals:  # the goal cycle repeats while the clock is stopped (51 shows, as the real server)
        assert log.repeated_cycles()[t] == Counter(times)[t] == 51
    # as in the real pair: the rcl's stoppage steps at a repeated cycle run one past the last frame
    _, rcl = short_game
    max_s = {}
    for e in read_rcl(rcl):
        max_s[e.time] = max(max_s.get(e.time, 0), e.stoppage)
    assert {t: max_s[t] for t in log.repeated_cycles()} == {t: n for t, n in log.repeated_cycles().items()}


def test_version_4_fixture_from_the_real_ulg5() -> None:
    """The real ULG5 log turned into ULG4 (capacity dropped from `(s ...)`) reads to the same shows."""
    lines = raw_lines(ULG5)
    v4 = ["ULG4"] + [re.sub(r"\(s (\S+) (\S+) (\S+) \S+\)", r"(s \1 \2 \3)", x) if x.startswith("(show ") else x
                     for x in lines[1:]]
    assert v4 != lines
    from soccerdecide.soccer2d.server.logs.rcg import RcgLog, parse_text

    log4 = parse_text("\n".join(v4), "v4.rcg", RcgLog(version=4))
    log5 = read_rcg(ULG5)
    assert log4.unknown_lines == [] and len(log4.shows) == len(log5.shows) == 100
    for a, b in zip(log4.shows, log5.shows, strict=True):
        assert a.time == b.time and a.ball == b.ball and a.playmode == b.playmode
        for p, q in zip(a.players, b.players, strict=True):
            assert p.capacity is None and q.capacity is not None
            assert (p.x, p.y, p.stamina, p.counts) == (q.x, q.y, q.stamina, q.counts)
    shows4 = [x for x in v4 if x.startswith("(show ")]
    assert [format_show(s, 4) for s in log4.shows] == shows4  # byte for byte in format 4 too


def test_our_version_4_log(tmp_path: Path) -> None:
    left, right = make_teams("simple", "simple")
    path = tmp_path / "g4.rcg"
    Match(left, right, seed=1, rcg=path, log_version=4, kick_off_wait=2).run(20)
    text = path.read_text()
    assert text.startswith("ULG4\n") and "(fp " not in text
    log = read_rcg(path)
    assert log.version == 4 and log.unknown_lines == [] and len(log.shows) == 20
    p = log.shows[0].players[0]
    assert p.capacity is None and p.focus_point is None and len(p.counts) == 11
    real4 = re.sub(r"\(s (\S+) (\S+) (\S+) \S+\)", r"(s \1 \2 \3)",
                   next(x for x in raw_lines(ULG5) if x.startswith("(show ")))
    def shape(x: str) -> str:
        return re.sub(r" \(f [lr] N\)", "", re.sub(r"-?\d+(\.\d+)?(e[-+]\d+)?|0x[0-9a-f]+", "N", x))

    ours = next(x for x in text.split("\n") if x.startswith("(show "))
    assert shape(ours) == shape(real4)


def test_monitor_stream_pm_and_tm_groups() -> None:
    show_line = next(x for x in raw_lines(ULG5) if x.startswith("(show 30 "))
    stream = show_line.replace("(show 30 ", "(show 30 (pm 3) (tm HELIOS_A HELIOS_B 2 1) ", 1)
    later = show_line.replace("(show 30 ", "(show 31 (pm 15) (tm HELIOS_A HELIOS_B 2 2 1 0 3 1) ", 1)
    from soccerdecide.soccer2d.server.logs.rcg import RcgLog, parse_text

    log = parse_text("ULG5\n" + stream + "\n" + later + "\n", "stream", RcgLog(version=5))
    assert log.unknown_lines == []
    a, b = log.shows
    assert (a.playmode, a.score, a.teams) == ("play_on", (2, 1), ("HELIOS_A", "HELIOS_B"))
    assert (b.playmode, b.score, b.penalties) == ("goal_r", (2, 2), (1, 0, 3, 1))
    assert log.playmodes == [(30, "play_on"), (31, "goal_r")]
    assert log.teams == [(30, "HELIOS_A", "HELIOS_B", 2, 1), (31, "HELIOS_A", "HELIOS_B", 2, 2)]
    assert log.penalties == [(31, 1, 0, 3, 1)]
    assert a.players == read_rcg(ULG5).shows[29].players


def test_plain_and_gzip_read_the_same(tmp_path: Path) -> None:
    plain = tmp_path / "real.rcg"
    plain.write_bytes(gzip.decompress(ULG6.read_bytes()))
    a, b = read_rcg(plain), read_rcg(ULG6)
    assert not a.compressed and b.compressed
    for name in ("version", "server_param", "player_param", "player_types", "playmodes", "teams", "msgs",
                 "shows", "unknown_lines", "n_bytes"):
        assert getattr(a, name) == getattr(b, name), name


def test_messages_with_any_team_text(tmp_path: Path) -> None:
    weird = ['(team_graphic_l (0 0 "8 8 1 1" "a c #FF0000" "aaaaaaaa"))', 'say "hi" (x) ))) ((', "",
             "quote \" inside", "ünïcödé ✓"]
    body = "".join(f'(msg {k + 1} 1 "{t}")\n' for k, t in enumerate(weird))
    path = tmp_path / "m.rcg"
    path.write_bytes(b"ULG5\n" + body.encode() + b'(msg 9 2 "bytes \xff\xfe here")\n')
    log = read_rcg(path)
    assert log.unknown_lines == []
    assert [m[2] for m in log.msgs[:-1]] == weird
    assert log.msgs[-1][:2] == (9, 2)
    assert log.msgs[-1][2].encode("utf-8", "surrogateescape") == b"bytes \xff\xfe here"


def test_rcl_keeps_unknown_lines(tmp_path: Path) -> None:
    path = tmp_path / "x.rcl"
    path.write_bytes(b"0,1\tRecv A_1: (init A (version 19))\nnonsense here\n\n3\tRecv A_2: (dash 50)\n"
                     b"4,0\tRecv A_Coach: (say \"\xff\")\n5,0\tRecv Coach: (look)\n")
    log = read_rcl(path)
    assert isinstance(log, list) and len(log) == 4
    assert log.unknown_lines == [(2, "nonsense here")]
    assert log.unknown_lines[0].reason == "expected 'time,stoppage<TAB>message'"
    assert [(e.time, e.stoppage, e.kind, e.team, e.unum) for e in log] == [
        (0, 1, "player", "A", 1), (3, 0, "player", "A", 2), (4, 0, "coach", "A", None), (5, 0, "coach", None, None)]


def test_real_rcl_has_no_unknown_lines() -> None:
    log = read_rcl(RCL)
    with gzip.open(RCL, "rt") as fh:
        n = sum(1 for x in fh if x.strip())
    assert len(log) == n and log.unknown_lines == []


def test_summary_and_log_info(capsys, tmp_path: Path) -> None:
    s = read_rcg(ULG6).summary()
    assert (s.n_shows, s.first_cycle, s.last_cycle, s.n_cycles, s.extra_frames) == (530, 1, 500, 500, 30)
    assert s.missing == [] and s.n_unknown == 0 and s.team_names == ("HELIOS_A", "HELIOS_B")
    bad = tmp_path / "bad.rcg"
    bad.write_text("ULG5\n(show 1 ((b) 0 0\nhello\n(playmode 1 play_on)\n")
    assert main(["soccer2d", "log-info", str(ULG6), str(bad)]) == 0
    out = capsys.readouterr().out
    assert "  format     text v6, gzip, 1,753,671 bytes uncompressed\n" in out
    assert "  teams      HELIOS_A vs HELIOS_B, final score 0-0\n" in out
    assert "  shows      530 over cycles 1..500 (500 distinct cycles)\n" in out
    assert "  repeated   1 cycle, 30 extra shows (stopped clock): 291 x31\n" in out
    assert "  events     12 playmode changes, 1 team line, 0 messages, 18 player types\n" in out
    assert "  unknown    2 lines\n" in out
    assert "    row 2: malformed show line: unbalanced parentheses (line cut off?): (show 1 ((b) 0 0\n" in out
    assert "    row 3: unknown line: hello\n" in out
    assert main(["soccer2d", "log-info", str(tmp_path / "none.rcg")]) == 2
    assert capsys.readouterr().err.strip() == (
        f"soccerdecide: error: {tmp_path / 'none.rcg'}: cannot read log: No such file or directory")


def test_lenient_player_forms() -> None:
    """librcsc's `(fl 1)` attention spelling, and a pointing player's arm target after the neck."""
    line = next(x for x in raw_lines(ULG6) if x.startswith("(show ") and " (f l 1) " in x)
    from soccerdecide.soccer2d.server.logs.rcg import parse_show

    base = parse_show(line)
    librcsc = parse_show(line.replace(" (f l 1) ", " (fl 1) "))
    assert librcsc.players == base.players
    key = "((l 2) "
    start = line.index(key)
    head = line[start:].split(" (v ", 1)[0]
    pointing = parse_show(line.replace(head, head + " 10.5 -3.25", 1))
    p = pointing.player("l", 2)
    assert p.point == (10.5, -3.25) and format_show(pointing, 6) == line.replace(head, head + " 10.5 -3.25", 1)
    assert [q for q in pointing.players if q is not p] == [q for q in base.players if q.unum != 2 or q.side != "l"]


def test_log_info_on_command_logs(capsys) -> None:
    assert main(["soccer2d", "log-info", str(RCL)]) == 0
    assert capsys.readouterr().out == (
        f"{RCL}\n"
        "  format     command log (rcl)\n"
        "  entries    15819 (coach 1325, player 14480, referee 14) over cycles 0..500\n"
        "  teams      HELIOS_A, HELIOS_B\n"
        "  stoppage   2 cycles with stoppage steps: 0 S<=174, 291 S<=31\n"
        "  unknown    0 lines\n")
