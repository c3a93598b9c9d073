"""Binary game logs, format 3 (`ULG\\x03`, rcssserver <= 11): read into `RcgLog`, and write.

Layout, as rcssserver writes it (`InitSenderLoggerV3`, `DispSenderLoggerV3`) and librcsc reads it
(`rcsc/rcg/parser_v3.cpp`, `rcsc/rcg/types.h`): the 4 bytes `U L G 3`, then records, each an `Int16
mode` followed by its payload. Every integer is big-endian; every struct is written with the C
compiler's native alignment (x86-64 GCC), so the payloads hold padding bytes:

    SHOW_MODE   1  short_showinfo_t2: ball_t (4 x Int32), player_t[22] (64 bytes each), Int16 time
                   (+2 pad) = 1428 bytes
    MSG_MODE    2  Int16 board, Int16 len, char[len] (NUL-terminated inside len)
    PM_MODE     5  char playmode (index into PLAYMODE_STRINGS)
    TEAM_MODE   6  team_t[2] = (char name[16], Int16 score) x 2 = 36 bytes
    PT_MODE     7  player_type_t (88 bytes)
    PARAM_MODE  8  server_params_t
    PPARAM_MODE 9  player_params_t
    NO_INFO     0  nothing

Int32 values are scaled by 65536 (`SHOWINFO_SCALE2`); angles and the view width are in radians.
The structs are declared once below as `ctypes.BigEndianStructure`s, whose native alignment rules
give the offsets; the fast `struct` formats used to decode shows are generated from those offsets
(so the two cannot disagree), and the test suite checks the sizes against the spec (64 / 1428).

Why by hand: no Python library reads or writes these logs (librcsc is C++ and not on PyPI).

What format 3 lacks, and what the reader puts there: no arm (`point=None`), focus point
(`focus_point=None`), stamina capacity (`capacity=None`) or attention target (`focus=None`); 8
command counters, not 11/12 (`counts` holds kick, dash, turn, catch, move, turn_neck, change_view,
say: the first 8 of the text order, so indices agree with text logs); the player state is an Int16
(bits above 0x8000, e.g. cards, are lost). Shows carry no playmode or score: they come from the PM /
TEAM records before them, as in text logs. The parameters are the struct's ~130 fields (text logs
have ~200), stored under the text log's names where the struct has the same parameter.
"""

from __future__ import annotations

import ctypes
import itertools
import math
import struct
from collections.abc import Iterable
from pathlib import Path

import numpy as np

from soccerdecide.errors import DataError, SoccerdecideError
from soccerdecide.soccer2d.server.logs.model import PlayerShow, RcgLog, Show, UnknownLine
from soccerdecide.soccer2d.server.logs.reader import finish_stoppage
from soccerdecide.soccer2d.server.logs.source import MAX_RECORDS, ChunkReader, StopReading
from soccerdecide.soccer2d.server.logs.writer import atomic_bytes
from soccerdecide.soccer2d.server.playmodes import PLAYMODE_INDEX, PLAYMODE_STRINGS
from soccerdecide.soccer2d.server.sides import SIDE_CHARS, UNUMS

SCALE = 65536.0
MAX_BLANK_BYTES = 1 << 16  # of NO_INFO records in a row or not: a real log has next to none
HEADER = b"ULG\x03"
NO_INFO, SHOW_MODE, MSG_MODE, DRAW_MODE, BLANK_MODE = 0, 1, 2, 3, 4
PM_MODE, TEAM_MODE, PT_MODE, PARAM_MODE, PPARAM_MODE = 5, 6, 7, 8, 9

I16, I32 = ctypes.c_int16, ctypes.c_int32


class BallT(ctypes.BigEndianStructure):
    _fields_ = [("x", I32), ("y", I32), ("deltax", I32), ("deltay", I32)]


class PlayerT(ctypes.BigEndianStructure):
    _fields_ = [("mode", I16), ("type", I16), ("x", I32), ("y", I32), ("deltax", I32), ("deltay", I32),
                ("body_angle", I32), ("head_angle", I32), ("view_width", I32), ("view_quality", I16),
                ("stamina", I32), ("effort", I32), ("recovery", I32),
                ("kick_count", I16), ("dash_count", I16), ("turn_count", I16), ("say_count", I16),
                ("turn_neck_count", I16), ("catch_count", I16), ("move_count", I16),
                ("change_view_count", I16)]


class ShortShowInfoT2(ctypes.BigEndianStructure):
    _fields_ = [("ball", BallT), ("pos", PlayerT * 22), ("time", I16)]


class TeamT(ctypes.BigEndianStructure):
    _fields_ = [("name", ctypes.c_char * 16), ("score", I16)]


def _i32(*names: str) -> list[tuple[str, type]]:
    return [(n, I32) for n in names]


def _i16(*names: str) -> list[tuple[str, type]]:
    return [(n, I16) for n in names]


class PlayerTypeT(ctypes.BigEndianStructure):
    _fields_ = _i16("id") + _i32(
        "player_speed_max", "stamina_inc_max", "player_decay", "inertia_moment", "dash_power_rate",
        "player_size", "kickable_margin", "kick_rand", "extra_stamina", "effort_max", "effort_min",
        "kick_power_rate", "foul_detect_probability", "catchable_area_l_stretch",
        *(f"sparelong{i}" for i in range(4, 11)))


class ServerParamsT(ctypes.BigEndianStructure):
    _fields_ = (_i32("goal_width", "inertia_moment", "player_size", "player_decay", "player_rand",
                     "player_weight", "player_speed_max", "player_accel_max", "stamina_max", "stamina_inc",
                     "recover_init", "recover_dec_thr", "recover_min", "recover_dec", "effort_init",
                     "effort_dec_thr", "effort_min", "effort_dec", "effort_inc_thr", "effort_inc", "kick_rand")
                + _i16("team_actuator_noise")
                + _i32("player_rand_factor_l", "player_rand_factor_r", "kick_rand_factor_l", "kick_rand_factor_r",
                       "ball_size", "ball_decay", "ball_rand", "ball_weight", "ball_speed_max", "ball_accel_max",
                       "dash_power_rate", "kick_power_rate", "kickable_margin", "control_radius",
                       "control_radius_width", "max_power", "min_power", "max_moment", "min_moment",
                       "max_neck_moment", "min_neck_moment", "max_neck_angle", "min_neck_angle",
                       "visible_angle", "visible_distance", "wind_dir", "wind_force", "wind_ang", "wind_rand",
                       "kickable_area", "catch_area_l", "catch_area_w", "catch_probability")
                + _i16("goalie_max_moves")
                + _i32("corner_kick_margin", "offside_active_area")
                + _i16("wind_none", "use_wind_random", "coach_say_count_max", "coach_say_msg_size",
                       "clang_win_size", "clang_define_win", "clang_meta_win", "clang_advice_win",
                       "clang_info_win", "clang_mess_delay", "clang_mess_per_cycle", "half_time",
                       "simulator_step", "send_step", "recv_step", "sense_body_step", "lcm_step",
                       "player_say_msg_size", "player_hear_max", "player_hear_inc", "player_hear_decay",
                       "catch_ban_cycle", "slow_down_factor", "use_offside", "kickoff_offside")
                + _i32("offside_kick_margin", "audio_cut_dist", "dist_quantize_step",
                       "landmark_dist_quantize_step", "dir_quantize_step", "dist_quantize_step_l",
                       "dist_quantize_step_r", "landmark_dist_quantize_step_l", "landmark_dist_quantize_step_r",
                       "dir_quantize_step_l", "dir_quantize_step_r")
                + _i16("coach_mode", "coach_with_referee_mode", "use_old_coach_hear", "online_coach_look_step")
                + _i32("slowness_on_top_for_left_team", "slowness_on_top_for_right_team", "ka_length",
                       "ka_width", "ball_stuck_area", "max_tackle_power", "max_back_tackle_power",
                       "tackle_dist", "tackle_back_dist", "tackle_width")
                + _i16("start_goal_l", "start_goal_r", "fullstate_l", "fullstate_r", "drop_ball_time",
                       "synch_mode", "synch_offset", "synch_micro_sleep", "point_to_ban", "point_to_duration"))


class PlayerParamsT(ctypes.BigEndianStructure):
    _fields_ = (_i16("player_types", "substitute_max", "pt_max")
                + _i32("player_speed_max_delta_min", "player_speed_max_delta_max", "stamina_inc_max_delta_factor",
                       "player_decay_delta_min", "player_decay_delta_max", "inertia_moment_delta_factor",
                       "dash_power_rate_delta_min", "dash_power_rate_delta_max", "player_size_delta_factor",
                       "kickable_margin_delta_min", "kickable_margin_delta_max", "kick_rand_delta_factor",
                       "extra_stamina_delta_min", "extra_stamina_delta_max", "effort_max_delta_factor",
                       "effort_min_delta_factor", "random_seed", "new_dash_power_rate_delta_min",
                       "new_dash_power_rate_delta_max", "new_stamina_inc_max_delta_factor",
                       "kick_power_rate_delta_min", "kick_power_rate_delta_max",
                       "foul_detect_probability_delta_factor", "catchable_area_l_stretch_min",
                       "catchable_area_l_stretch_max", "sparelong10")
                + _i16("allow_mult_default_type", *(f"spareshort{i}" for i in range(2, 11))))


# struct field -> the text log's parameter name, where they differ (same parameter, other spelling)
SERVER_PARAM_NAMES = {
    "stamina_inc": "stamina_inc_max", "player_rand_factor_l": "prand_factor_l",
    "player_rand_factor_r": "prand_factor_r", "max_power": "maxpower", "min_power": "minpower",
    "max_moment": "maxmoment", "min_moment": "minmoment", "max_neck_moment": "maxneckmoment",
    "min_neck_moment": "minneckmoment", "max_neck_angle": "maxneckang", "min_neck_angle": "minneckang",
    "catch_area_l": "catchable_area_l", "catch_area_w": "catchable_area_w", "corner_kick_margin": "ckick_margin",
    "offside_active_area": "offside_active_area_size", "use_wind_random": "wind_random",
    "coach_say_count_max": "say_coach_cnt_max", "coach_say_msg_size": "say_coach_msg_size",
    "player_say_msg_size": "say_msg_size", "player_hear_max": "hear_max", "player_hear_inc": "hear_inc",
    "player_hear_decay": "hear_decay", "dist_quantize_step": "quantize_step",
    "landmark_dist_quantize_step": "quantize_step_l", "coach_mode": "coach",
    "coach_with_referee_mode": "coach_w_referee", "use_old_coach_hear": "old_coach_hear",
    "online_coach_look_step": "send_vi_step", "ka_length": "keepaway_length", "ka_width": "keepaway_width",
}
PLAYER_PARAM_NAMES = {"substitute_max": "subs_max"}
UNSCALED_INT32 = {"random_seed"}


def struct_format(cls: type[ctypes.Structure]) -> tuple[str, list[str]]:
    """A big-endian `struct` format with explicit pad bytes at ctypes' offsets, and the flat field names."""
    fmt, names, pos = [">"], [], 0

    def walk(c: type[ctypes.Structure], base: int, prefix: str) -> None:
        nonlocal pos
        for name, ftype in c._fields_:
            off = base + getattr(c, name).offset
            if off > pos:
                fmt.append(f"{off - pos}x")
                pos = off
            if isinstance(ftype, type) and issubclass(ftype, ctypes.Array) and issubclass(ftype._type_,
                                                                                           ctypes.Structure):
                size = ctypes.sizeof(ftype._type_)
                for i in range(ftype._length_):
                    walk(ftype._type_, off + i * size, f"{prefix}{name}{i}.")
            elif isinstance(ftype, type) and issubclass(ftype, ctypes.Structure):
                walk(ftype, off, f"{prefix}{name}.")
            else:
                code = {ctypes.sizeof(I16): "h", ctypes.sizeof(I32): "i"}[ctypes.sizeof(ftype)]
                fmt.append(code)
                names.append(prefix + name)
                pos = off + ctypes.sizeof(ftype)
    walk(cls, 0, "")
    total = ctypes.sizeof(cls)
    if total > pos:
        fmt.append(f"{total - pos}x")
    return "".join(fmt), names


SHOW_STRUCT = struct.Struct(struct_format(ShortShowInfoT2)[0])
assert SHOW_STRUCT.size == ctypes.sizeof(ShortShowInfoT2)
_MODE = struct.Struct(">h")
_MSG_HEAD = struct.Struct(">hh")
_PLAYER_VALUES = len(PlayerT._fields_)  # 21 numbers per player in the flat tuple


# ---------------------------------------------------------------------- reading

def shortest_decimal(raw: int) -> str:
    """The shortest decimal that the server would have stored as `raw` (= round(value * 65536))."""
    for digits in range(0, 10):
        v = round(raw / SCALE, digits)
        if int(round(v * SCALE)) == raw:
            return format(v, "g") if digits < 6 else format(v, ".10g")
    return format(raw / SCALE, ".10g")


def _param_dict(raw: ctypes.Structure, renames: dict[str, str], skip: Iterable[str] = ()) -> dict[str, str]:
    out: dict[str, str] = {}
    for name, ftype in raw._fields_:
        if name in skip or name.startswith("spare"):
            continue
        value = getattr(raw, name)
        text = str(value) if ctypes.sizeof(ftype) == 2 or name in UNSCALED_INT32 else shortest_decimal(value)
        out[renames.get(name, name)] = text
    return out


_FLOAT_COLS = (2, 3, 4, 5, 6, 7, 8, 10, 11, 12)  # x y dx dy body head width stamina effort recovery
_DEG = 180.0 / math.pi


def _scale_vector() -> np.ndarray:
    """Per value of a show record: the factor from the stored Int32 to metres / degrees / units."""
    per_player = np.ones(_PLAYER_VALUES)
    per_player[list(_FLOAT_COLS)] = 1.0 / SCALE
    per_player[[6, 7, 8]] = _DEG / SCALE
    return np.concatenate([np.full(4, 1.0 / SCALE), np.tile(per_player, 22), [1.0]])


_SCALES = _scale_vector()


def _build_shows(raws: list[tuple], metas: list[tuple]) -> list[Show]:
    """The show records, decoded all at once: numpy scales whole columns, `map` builds the objects."""
    if not raws:
        return []
    ints = np.asarray(raws, dtype=np.int64)
    n = len(raws)
    scaled = ints * _SCALES
    pi = ints[:, 4:4 + 22 * _PLAYER_VALUES].reshape(n * 22, _PLAYER_VALUES)
    pf = scaled[:, 4:4 + 22 * _PLAYER_VALUES].reshape(n * 22, _PLAYER_VALUES)

    def col(a: np.ndarray, j: int) -> list:
        return a[:, j].tolist()

    none = itertools.repeat(None)
    sides = ["l"] * 11 + ["r"] * 11
    unums = list(range(1, 12)) * 2
    counts = list(zip(*(col(pi, j) for j in (13, 14, 15, 18, 19, 17, 20, 16)), strict=True))
    quality = ["h" if q else "l" for q in col(pi, 9)]
    players = list(map(PlayerShow, sides * n, unums * n, col(pi, 1), (pi[:, 0] & 0xFFFF).tolist(),
                       col(pf, 2), col(pf, 3), col(pf, 4), col(pf, 5), col(pf, 6), col(pf, 7), none, quality,
                       col(pf, 8), none, col(pf, 10), col(pf, 11), col(pf, 12), none, none, counts))
    balls = scaled[:, :4].tolist()
    times = ints[:, -1].tolist()
    return [Show(times[i], tuple(balls[i]), players[22 * i:22 * i + 22], mode_name, score, row=row, teams=names)
            for i, (mode_name, score, row, names) in enumerate(metas)]


def parse_v3(data: bytes, path: str, log: RcgLog) -> RcgLog:
    """Decode a whole v3 stream (header included) into `log`; see `parse_v3_stream`."""
    parse_v3_stream(ChunkReader(iter([data])), path, log)
    log.n_bytes = len(data)
    return log


def parse_v3_stream(reader: ChunkReader, path: str, log: RcgLog) -> RcgLog:
    """Decode a v3 stream (header included) record by record as it streams (see the module docstring);
    at most `MAX_RECORDS` records (past them: one line, as `reader._stopped` says)."""
    from soccerdecide.soccer2d.server.logs.reader import _stopped

    reader.read(4)  # ULG\x03
    mode_name, score = "", (0, 0)
    names = ("null", "null")
    time_pos = 4 + 22 * _PLAYER_VALUES
    unpack_show = SHOW_STRUCT.unpack_from
    pending: list[tuple[str, int]] = []  # PM / TEAM records dated by the show that follows them
    raws: list[tuple] = []
    metas: list[tuple] = []
    last_time = 0
    records = blanks = 0
    sizes = {PM_MODE: 1, TEAM_MODE: 2 * ctypes.sizeof(TeamT), PT_MODE: ctypes.sizeof(PlayerTypeT),
             PARAM_MODE: ctypes.sizeof(ServerParamsT), PPARAM_MODE: ctypes.sizeof(PlayerParamsT),
             SHOW_MODE: SHOW_STRUCT.size}
    try:
        while True:
            start = reader.offset
            head = reader.read(2)
            if not head:
                break
            if len(head) < 2:
                _truncated(log, path, start, len(raws), "a record mode", len(head), 2)
                break
            (mode,) = _MODE.unpack(head)
            if mode == NO_INFO:
                blanks += 2
                if blanks > MAX_BLANK_BYTES:
                    raise StopReading(start, f"more than {MAX_BLANK_BYTES >> 10} KiB of empty (NO_INFO) records")
                continue
            records += 1
            if records > MAX_RECORDS:
                raise StopReading(start, f"more than {MAX_RECORDS:,} records, more than a game log holds")
            if mode == MSG_MODE:
                mh = reader.read(4)
                if len(mh) < 4:
                    _truncated(log, path, start, len(raws), "a message header", len(mh), 4)
                    break
                board, length = _MSG_HEAD.unpack(mh)
                if length < 0:
                    _unreadable(log, path, start, len(raws), 6 + reader.drain(),
                                f"message length {length} is negative")
                    break
                raw = reader.read(length)
                if len(raw) < length:
                    _truncated(log, path, start, len(raws), "a message", len(raw), length)
                    break
                if raw.endswith(b"\0"):
                    raw = raw.split(b"\0", 1)[0]
                log.msgs.append((last_time, board, raw.decode("utf-8", "surrogateescape")))
                continue
            size = sizes.get(mode)
            if size is None:
                # librcsc stops at an unknown mode too: past it, record boundaries are lost
                _unreadable(log, path, start, len(raws), 2 + reader.drain(),
                            f"unknown record mode {mode} (expected 0-2 or 5-9)")
                break
            data = reader.read(size)
            if len(data) < size:
                _truncated(log, path, start, len(raws), f"a {_MODE_NAMES[mode]} record", len(data), size)
                break
            if mode == SHOW_MODE:
                v = unpack_show(data, 0)
                raws.append(v)
                metas.append((mode_name, score, start, names))
                last_time = v[time_pos]
                if pending:
                    _stamp(log, pending, last_time)
            elif mode == PM_MODE:
                idx = data[0]
                idx = idx - 256 if idx > 127 else idx
                mode_name = PLAYMODE_STRINGS[idx] if 0 <= idx < len(PLAYMODE_STRINGS) else f"playmode_{idx}"
                log.playmodes.append((-1, mode_name))
                pending.append(("pm", len(log.playmodes) - 1))
            elif mode == TEAM_MODE:
                left = TeamT.from_buffer_copy(data, 0)
                right = TeamT.from_buffer_copy(data, ctypes.sizeof(TeamT))
                names = (_team_name(left.name), _team_name(right.name))
                score = (left.score, right.score)
                log.teams.append((-1, names[0], names[1], score[0], score[1]))
                pending.append(("team", len(log.teams) - 1))
            elif mode == PT_MODE:
                pt = PlayerTypeT.from_buffer_copy(data, 0)
                log.player_types.append({"id": str(pt.id), **_param_dict(pt, {}, skip=("id",))})
            elif mode == PARAM_MODE:
                log.server_param = _param_dict(ServerParamsT.from_buffer_copy(data, 0), SERVER_PARAM_NAMES)
            elif mode == PPARAM_MODE:
                log.player_param = _param_dict(PlayerParamsT.from_buffer_copy(data, 0), PLAYER_PARAM_NAMES)
    except StopReading as stop:
        log.shows = _build_shows(raws, metas)
        _stopped(log, path, stop, "byte")
        raws, metas = [], []
    _stamp(log, pending, last_time)
    if raws:
        log.shows = _build_shows(raws, metas)
    finish_stoppage(log.shows)
    return log


def _unreadable(log: RcgLog, path: str, start: int, n_shows: int, n_left: int, reason: str) -> None:
    """Garbage where a record should start: keep the records before it (if any), report the rest."""
    if not n_shows and not log.server_param:
        raise DataError(f"binary record at byte {start}: {reason}", file=path)
    log.unknown_lines.append(UnknownLine(start, f"<{n_left} bytes>", reason))
    log.warnings.append(f"byte {start}: {reason}; reading stopped there (record boundaries are lost), "
                        f"the {n_shows} shows before it are kept")


def _stamp(log: RcgLog, pending: list[tuple[str, int]], time: int) -> None:
    """PM and TEAM records come before the show they belong to; text logs date them with its time."""
    for kind, i in pending:
        if kind == "pm":
            log.playmodes[i] = (time, log.playmodes[i][1])
        else:
            log.teams[i] = (time, *log.teams[i][1:])
    pending.clear()


_MODE_NAMES = {SHOW_MODE: "show", PM_MODE: "playmode", TEAM_MODE: "team", PT_MODE: "player_type",
               PARAM_MODE: "server_param", PPARAM_MODE: "player_param"}


def _team_name(raw: bytes) -> str:
    name = raw.split(b"\0", 1)[0].decode("utf-8", "surrogateescape")
    return name or "null"


def _truncated(log: RcgLog, path: str, start: int, n_shows: int, what: str, have: int, need: int) -> None:
    """A cut-off last record: keep what came before (a crash mid-game keeps what was logged)."""
    if not n_shows and not log.server_param:
        raise DataError(f"binary log cut off at byte {start}: {what} needs {need} bytes, {have} left",
                        file=path)
    reason = f"cut off: {what} needs {need} bytes, only {have} left at the end of the file"
    log.unknown_lines.append(UnknownLine(start, f"<{have + 2 if what != 'a record mode' else have} bytes>",
                                         reason))
    log.warnings.append(f"byte {start}: {reason}; the {n_shows} shows before it are kept")


# ---------------------------------------------------------------------- writing

def _scaled(value: float) -> int:
    v = int(round(float(value) * SCALE))
    if not -2**31 <= v < 2**31:
        raise SoccerdecideError(f"value {value} does not fit the binary format's scaled Int32")
    return v


def _fill_params(cls: type[ctypes.Structure], values: dict[str, str], renames: dict[str, str]) -> bytes:
    raw = cls()
    for name, ftype in cls._fields_:
        text = values.get(renames.get(name, name))
        if text is None:
            continue
        try:
            num = float(text.strip('"'))
        except ValueError:
            continue
        setattr(raw, name, int(round(num)) if ctypes.sizeof(ftype) == 2 or name in UNSCALED_INT32 else _scaled(num))
    return bytes(raw)


def _player_values(p: PlayerShow) -> tuple[int, ...]:
    c = tuple(p.counts) + (0,) * (8 - len(p.counts))
    rad = math.pi / 180.0 * SCALE
    state = p.state & 0xFFFF
    return (state - 0x10000 if state > 0x7FFF else state, p.type_id, _scaled(p.x), _scaled(p.y),
            _scaled(p.vx), _scaled(p.vy), int(round(p.body * rad)), int(round(p.neck * rad)),
            int(round(p.view_width * rad)), 1 if p.view_quality == "h" else 0, _scaled(p.stamina),
            _scaled(p.effort), _scaled(p.recovery), c[0], c[1], c[2], c[7], c[5], c[3], c[4], c[6])


def _team_record(names: tuple[str, str], score: tuple[int, int]) -> bytes:
    out = bytearray(_MODE.pack(TEAM_MODE))
    for name, goals in zip(names, score, strict=True):
        raw = b"" if name == "null" else name.encode("utf-8", "surrogateescape")[:15]
        t = TeamT()
        t.name = raw
        t.score = goals
        out += bytes(t)
    return bytes(out)


def encode_v3(log: RcgLog) -> bytes:
    """`log` as a format-3 byte stream, record for record as `InitSenderLoggerV3`/`DispSenderLoggerV3`."""
    out = bytearray(HEADER)
    out += _MODE.pack(PARAM_MODE) + _fill_params(ServerParamsT, log.server_param, SERVER_PARAM_NAMES)
    out += _MODE.pack(PPARAM_MODE) + _fill_params(PlayerParamsT, log.player_param, PLAYER_PARAM_NAMES)
    for pt in log.player_types:
        out += _MODE.pack(PT_MODE) + _fill_params(PlayerTypeT, pt, {})
    mode, team = None, None
    msgs = sorted(log.msgs, key=lambda m: m[0])
    k = 0
    for show in log.shows:
        while k < len(msgs) and msgs[k][0] < show.time:
            out += _msg_record(msgs[k][1], msgs[k][2])
            k += 1
        if show.playmode != mode:
            mode = show.playmode
            out += _MODE.pack(PM_MODE) + bytes([PLAYMODE_INDEX.get(mode, 0)])
        names = _names_at(log, show.time)
        if (names, show.score) != team:
            team = (names, show.score)
            out += _team_record(names, show.score)
        values = [_scaled(b) for b in show.ball]
        by_key = {(p.side, p.unum): p for p in show.players}
        for i in range(22):
            p = by_key.get((SIDE_CHARS[i], UNUMS[i]))
            values.extend(_player_values(p) if p is not None else (0,) * _PLAYER_VALUES)
        values.append(show.time)
        out += _MODE.pack(SHOW_MODE) + SHOW_STRUCT.pack(*values)
        while k < len(msgs) and msgs[k][0] <= show.time:  # the server logs a message after the show
            out += _msg_record(msgs[k][1], msgs[k][2])
            k += 1
    for m in msgs[k:]:
        out += _msg_record(m[1], m[2])
    return bytes(out)


def _names_at(log: RcgLog, time: int) -> tuple[str, str]:
    names = ("null", "null")
    for t, left, right, *_ in log.teams:
        if t > time:
            break
        names = (left, right)
    return names


def _msg_record(board: int, text: str) -> bytes:
    raw = text.encode("utf-8", "surrogateescape") + b"\0"
    return _MODE.pack(MSG_MODE) + _MSG_HEAD.pack(board, len(raw)) + raw


def write_rcg_v3(log: RcgLog, path: str | Path) -> Path:
    """Write `log` (read from any format) as a binary format-3 log; gzip when the name ends in `.gz`."""
    return atomic_bytes(path, encode_v3(log))

