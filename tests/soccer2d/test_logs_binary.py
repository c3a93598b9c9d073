"""Binary game logs, format 3: struct layout as in the spec, and the write -> read round trip."""

from __future__ import annotations

import ctypes
import gzip
import math
import struct
from pathlib import Path

import pytest

from soccerdecide.errors import DataError
from soccerdecide.soccer2d.server.logs import rcg3
from soccerdecide.soccer2d.server.logs.rcg import RcgLog, read_rcg
from soccerdecide.soccer2d.server.logs.rcg3 import encode_v3, write_rcg_v3
from soccerdecide.soccer2d.server.match import Match
from soccerdecide.soccer2d.server.params import ServerParams
from soccerdecide.soccer2d.team.teams import make_teams

from ..shared_paths import SHARED

ULG5 = SHARED / "rcss2d" / "helios_vs_helios_ulg5_first100.rcg.gz"
ULG6 = SHARED / "rcss2d" / "helios_vs_helios_ulg6_first500.rcg.gz"
Q = 0.5 / 65536 + 1e-12  # rounding to 1/65536
DEG_Q = math.degrees(0.5 / 65536) + 1e-9


def test_struct_sizes_match_the_spec() -> None:
    # spec section 4: 64 bytes per player, 1428 per show record under x86-64 alignment
    assert ctypes.sizeof(rcg3.PlayerT) == 64 and ctypes.sizeof(rcg3.ShortShowInfoT2) == 1428
    assert rcg3.SHOW_STRUCT.size == 1428
    # the padding: 2 bytes after view_quality, 2 after the time
    assert rcg3.PlayerT.view_quality.offset == 32 and rcg3.PlayerT.stamina.offset == 36
    assert rcg3.PlayerT.change_view_count.offset == 62
    assert rcg3.ShortShowInfoT2.time.offset == 16 + 22 * 64
    assert ctypes.sizeof(rcg3.TeamT) == 18 and ctypes.sizeof(rcg3.PlayerTypeT) == 88
    # server_params_t / player_params_t as in librcsc's types.h, counted by hand with the padding
    assert ctypes.sizeof(rcg3.ServerParamsT) == 396 and ctypes.sizeof(rcg3.PlayerParamsT) == 132
    fmt = rcg3.struct_format(rcg3.PlayerT)[0]
    assert fmt == ">hhiiiiiiih2xiiihhhhhhhh" and struct.calcsize(fmt) == 64


def test_hand_made_record_decodes_like_the_server_wrote_it(tmp_path: Path) -> None:
    """One show record packed by hand (big-endian, explicit padding) with known values."""
    player = struct.pack(">hhiiiiiiih2xiiihhhhhhhh", 0x9, 3, -49 * 65536, 65536 // 2, 0, -655,
                         int(round(math.pi / 2 * 65536)), int(round(-math.pi / 4 * 65536)),
                         int(round(math.pi / 2 * 65536)), 1, 8000 * 65536, 65536, 65536 // 4,
                         1, 2, 3, 4, 5, 6, 7, 8)
    empty = bytes(64)
    show = struct.pack(">iiii", 65536, -2 * 65536, 0, 0) + player + empty * 21 + struct.pack(">h2x", 42)
    team = b"Left\0" + bytes(11) + struct.pack(">h", 2) + b"Right" + bytes(11) + struct.pack(">h", 1)
    data = (b"ULG\x03" + struct.pack(">h", 5) + bytes([3]) + struct.pack(">h", 6) + team
            + struct.pack(">h", 1) + show + struct.pack(">hhh", 2, 1, 6) + b"hello\0")
    path = tmp_path / "hand.rcg"
    path.write_bytes(data)
    log = read_rcg(path)
    assert log.version == 3 and log.format == "binary" and log.unknown_lines == []
    (s,) = log.shows
    assert (s.time, s.ball, s.playmode, s.score, s.teams) == (42, (1.0, -2.0, 0.0, 0.0), "play_on", (2, 1),
                                                              ("Left", "Right"))
    p = s.players[0]
    assert (p.side, p.unum, p.type_id, p.state, p.x, p.y, p.vy) == ("l", 1, 3, 9, -49.0, 0.5, -655 / 65536)
    assert abs(p.body - 90) < DEG_Q and abs(p.neck + 45) < DEG_Q and abs(p.view_width - 90) < DEG_Q
    assert (p.view_quality, p.stamina, p.effort, p.recovery) == ("h", 8000.0, 1.0, 0.25)
    # stored kick dash turn say tneck catch move chg -> text order kick dash turn catch move tneck chg say
    assert p.counts == (1, 2, 3, 6, 7, 5, 8, 4)
    assert (p.point, p.focus_point, p.capacity, p.focus) == (None, None, None, None)
    assert s.players[1].state == 0 and s.players[21].side == "r" and s.players[21].unum == 11
    assert log.msgs == [(42, 1, "hello")]
    assert log.playmodes == [(42, "play_on")] and log.teams == [(42, "Left", "Right", 2, 1)]


def assert_same_game(a: RcgLog, b: RcgLog) -> None:
    """`b` (read from binary) holds `a`'s game, within the format's 1/65536 quantisation."""
    assert len(a.shows) == len(b.shows)
    assert a.playmodes == b.playmodes and a.team_names == b.team_names and a.final_score == b.final_score
    for s, t in zip(a.shows, b.shows, strict=True):
        assert (s.time, s.stoppage, s.playmode, s.score) == (t.time, t.stoppage, t.playmode, t.score)
        assert all(abs(u - v) <= Q for u, v in zip(s.ball, t.ball, strict=True))
        for p, q in zip(s.players, t.players, strict=True):
            assert (p.side, p.unum, p.type_id, p.state & 0xFFFF, p.view_quality) == (
                q.side, q.unum, q.type_id, q.state, q.view_quality)
            for name in ("x", "y", "vx", "vy"):
                assert abs(getattr(p, name) - getattr(q, name)) <= Q, name
            for name in ("body", "neck", "view_width"):
                assert abs(getattr(p, name) - getattr(q, name)) <= DEG_Q, name
            assert abs(p.stamina - q.stamina) <= Q and abs(p.effort - q.effort) <= Q
            assert q.counts == p.counts[:8]


@pytest.mark.parametrize("path", [ULG5, ULG6], ids=["ulg5", "ulg6"])
def test_real_log_round_trips_through_format_3(path: Path, tmp_path: Path) -> None:
    a = read_rcg(path)
    out = write_rcg_v3(a, tmp_path / "real.rcg")
    assert out.read_bytes()[:4] == b"ULG\x03"
    b = read_rcg(out)
    assert b.unknown_lines == [] and b.warnings == [] and b.version == 3
    assert_same_game(a, b)
    assert len(b.player_types) == 18 and b.player_types[5]["id"] == "5"
    for k in ("player_decay", "kickable_margin", "dash_power_rate", "kick_rand"):
        # two roundings: the text's 6 digits and the shortest decimal of the stored Int32
        assert abs(float(b.player_types[5][k]) - float(a.player_types[5][k])) <= 2 * Q
    assert b.server_param["goal_width"] == "14.02" and b.server_param["half_time"] == "300"
    assert b.server_param["maxneckang"] == a.server_param["maxneckang"] == "90"
    assert b.player_param["player_types"] == "18"
    assert b.player_param["random_seed"] == a.player_param["random_seed"]


def test_our_game_round_trips_through_format_3_plain_and_gzip(tmp_path: Path) -> None:
    left, right = make_teams("simple", "simple")
    rcg = tmp_path / "g.rcg"
    Match(left, right, seed=4, rcg=rcg, kick_off_wait=10, server_params=ServerParams(half_time=30)).run()
    a = read_rcg(rcg)
    assert a.final_score == (1, 1)
    plain = read_rcg(write_rcg_v3(a, tmp_path / "g3.rcg"))
    packed = read_rcg(write_rcg_v3(a, tmp_path / "g3.rcg.gz"))
    assert gzip.decompress((tmp_path / "g3.rcg.gz").read_bytes()) == (tmp_path / "g3.rcg").read_bytes()
    assert_same_game(a, plain)
    assert packed.compressed and not plain.compressed
    assert packed.shows == plain.shows and packed.playmodes == plain.playmodes and packed.teams == plain.teams
    assert plain.repeated_cycles() == a.repeated_cycles() and plain.missing_cycles() == [300]
    assert write_rcg_v3(plain, tmp_path / "again.rcg").read_bytes() == (tmp_path / "g3.rcg").read_bytes()


def test_cut_off_binary_log_keeps_the_records_before(tmp_path: Path) -> None:
    data = encode_v3(read_rcg(ULG5))
    show_starts = [s.row for s in read_rcg(_write(tmp_path / "full.rcg", data)).shows]
    cut = show_starts[-1] + 700  # in the middle of the last show record
    log = read_rcg(_write(tmp_path / "cut.rcg", data[:cut]))
    assert len(log.shows) == 99
    assert log.unknown_lines == [(show_starts[-1], "<700 bytes>")]  # 2 of mode + 698 of the show
    assert log.unknown_lines[0].reason == (
        "cut off: a show record needs 1428 bytes, only 698 left at the end of the file")
    assert log.warnings == [f"byte {show_starts[-1]}: cut off: a show record needs 1428 bytes, only 698 left "
                            "at the end of the file; the 99 shows before it are kept"]
    one_byte = read_rcg(_write(tmp_path / "cut1.rcg", data[:show_starts[-1] + 1]))
    assert len(one_byte.shows) == 99 and one_byte.unknown_lines[0].reason.startswith("cut off: a record mode")


def test_bad_binary_logs(tmp_path: Path) -> None:
    p = _write(tmp_path / "short.rcg", b"ULG\x03" + struct.pack(">h", 1) + bytes(100))
    with pytest.raises(DataError) as err:
        read_rcg(p)
    assert str(err.value) == f"{p}: binary log cut off at byte 4: a show record needs 1428 bytes, 100 left"
    p = _write(tmp_path / "mode.rcg", b"ULG\x03" + struct.pack(">h", 77) + bytes(30))
    with pytest.raises(DataError) as err:
        read_rcg(p)
    assert str(err.value) == f"{p}: binary record at byte 4: unknown record mode 77 (expected 0-2 or 5-9)"
    # garbage after valid records: what came before is kept, the rest reported (boundaries are lost)
    good = read_rcg(ULG5)
    data = encode_v3(good)
    starts = [s.row for s in read_rcg(_write(tmp_path / "ok.rcg", data)).shows]
    bad_at = starts[50]
    p = _write(tmp_path / "mode2.rcg", data[:bad_at] + struct.pack(">h", 77) + data[bad_at + 2:])
    log = read_rcg(p)
    assert len(log.shows) == 50 and log.unknown_lines == [(bad_at, f"<{len(data) - bad_at} bytes>")]
    assert log.warnings == [f"byte {bad_at}: unknown record mode 77 (expected 0-2 or 5-9); reading stopped there "
                            "(record boundaries are lost), the 50 shows before it are kept"]
    p = _write(tmp_path / "v2.rcg", b"ULG\x02" + bytes(50))
    with pytest.raises(DataError) as err:
        read_rcg(p)
    assert str(err.value) == f"{p}, row 1: game log version 2 is not supported (text 4, 5, 6 and binary 3 are)"
    header_only = read_rcg(_write(tmp_path / "h.rcg", b"ULG\x03"))
    assert header_only.shows == [] and header_only.unknown_lines == []


def test_binary_message_with_any_bytes(tmp_path: Path) -> None:
    log = read_rcg(ULG5)
    log.msgs = [(50, 1, '(team_graphic_l (0 0 "x"))'), (60, 2, "raw \udcff\udcfe \" ) (")]
    back = read_rcg(write_rcg_v3(log, tmp_path / "m.rcg"))
    assert [m[1:] for m in back.msgs] == [m[1:] for m in log.msgs]
    assert [m[0] for m in back.msgs] == [50, 60]  # written after its show, dated by the show before it


def _write(path: Path, data: bytes) -> Path:
    path.write_bytes(data)
    return path
