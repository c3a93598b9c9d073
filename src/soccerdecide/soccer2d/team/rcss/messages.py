"""The soccer server's messages to players and trainers, as typed records.

`parse_message(text)` never raises: a message it cannot make sense of comes back as `Unparsed` with
the reason, so a client counts and logs it and goes on (the server is not ours to trust). Protocol
versions 15 to 19 differ only in optional fields (e.g. `change_focus` counts, `focus_point`), which
are read when present.
"""

from __future__ import annotations

import contextlib
import functools
import json
import math
import re
from dataclasses import dataclass, field
from typing import Any

from soccerdecide.sexp import Quoted, SexpError, parse

MAX_MAGNITUDE = 1e9  # no number of the protocol comes near (stamina capacity is 130,600 by default)
MAX_TIME = 10**7  # cycles: more than a thousand games


def _num(tok: Any) -> float:
    """A finite number of sane size from an atom (ValueError otherwise, so the message is Unparsed)."""
    if not isinstance(tok, str) or isinstance(tok, Quoted):
        raise ValueError(f"expected a number, got ({_flat(tok)})")
    value = float(tok)
    if not math.isfinite(value) or abs(value) > MAX_MAGNITUDE:
        raise ValueError(f"number {tok} is out of range")
    return value


def _int(tok: Any, lo: int, hi: int, what: str) -> int:
    """An integer atom within [lo, hi] (ValueError otherwise)."""
    if not isinstance(tok, str) or isinstance(tok, Quoted):
        raise ValueError(f"expected {what}, got ({_flat(tok)})")
    value = int(tok)
    if not lo <= value <= hi:
        raise ValueError(f"{what} {value} is outside {lo}..{hi}")
    return value


def _time(tok: Any) -> int:
    return _int(tok, 0, MAX_TIME, "time")


def _unum(tok: Any) -> int:
    return _int(tok, 1, 11, "uniform number")


def _value(tok: Any) -> Any:
    """A parameter value: int, float, or string (quoted strings stay strings)."""
    if isinstance(tok, Quoted):
        return str(tok)
    if not isinstance(tok, str):
        raise ValueError(f"bad parameter value ({_flat(tok)})")
    try:
        return int(tok)
    except ValueError:
        try:
            value = float(tok)
        except ValueError:
            return tok
        if not math.isfinite(value):
            raise ValueError(f"parameter value {tok} is not finite") from None
        return value


@dataclass(frozen=True)
class InitReply:
    side: str | None  # 'l' / 'r' for players and online coaches ("(init l ok)"); None for a trainer's "(init ok)"
    unum: int | None
    playmode: str | None
    reconnect: bool = False


@dataclass(frozen=True)
class Params:
    """server_param, player_param or one player_type: name -> value."""

    kind: str
    values: dict[str, Any]


@dataclass(frozen=True)
class SenseBody:
    time: int
    view_quality: str
    view_width: str
    stamina: float
    effort: float
    capacity: float | None
    speed: float
    speed_dir: float
    head_angle: float
    counts: dict[str, int]
    collision: tuple[str, ...] = ()
    extra: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class SeenObject:
    """One object of a `see`: kind flag|goal|line|ball|player (capital-letter close objects too)."""

    kind: str
    name: tuple[str, ...]
    distance: float | None
    direction: float
    dist_change: float | None = None
    dir_change: float | None = None
    body_dir: float | None = None
    head_dir: float | None = None
    team: str | None = None
    unum: int | None = None
    goalie: bool = False
    close: bool = False  # only the kind is known (F, G, B, P)


@dataclass(frozen=True)
class See:
    time: int
    objects: tuple[SeenObject, ...]


@dataclass(frozen=True)
class Hear:
    time: int
    sender: str  # referee, self, coach, online_coach_left/right, our/opp, or a direction in degrees
    message: str
    unum: int | None = None


@dataclass(frozen=True)
class GlobalObject:
    """An object of a trainer's `look`/`see_global` or a player's `fullstate`, global coordinates."""

    kind: str  # ball, player, goal
    name: tuple[str, ...]
    x: float
    y: float
    vx: float = 0.0
    vy: float = 0.0
    body: float | None = None
    neck: float | None = None
    team: str | None = None
    unum: int | None = None
    goalie: bool = False
    stamina: tuple[float, ...] = ()


@dataclass(frozen=True)
class GlobalView:
    kind: str  # look, see_global, fullstate
    time: int
    objects: tuple[GlobalObject, ...]
    playmode: str | None = None
    score: tuple[int, int] | None = None
    view_mode: tuple[str, str] | None = None  # fullstate's (vmode quality width)


@dataclass(frozen=True)
class Ok:
    command: str
    args: tuple[Any, ...] = ()


@dataclass(frozen=True)
class ServerError:
    text: str


@dataclass(frozen=True)
class Warning_:
    text: str


@dataclass(frozen=True)
class Other:
    """A known but (for playing) uninteresting message: think, score, clang, change_player_type..."""

    head: str
    args: tuple[Any, ...]


@dataclass(frozen=True)
class Unparsed:
    text: str
    reason: str


Message = (InitReply | Params | SenseBody | See | Hear | GlobalView | Ok | ServerError | Warning_ | Other
           | Unparsed)

_OBJECT_KIND = {"f": "flag", "g": "goal", "l": "line", "b": "ball", "p": "player",
                "F": "flag", "G": "goal", "B": "ball", "P": "player"}
_STATE_FLAGS = {"k", "t", "f", "y", "r"}  # kicking, tackling, fouled, yellow/red card markers
_OTHER_HEADS = {"think", "score", "clang", "change_player_type", "player_type_change", "reconnect_ok"}


def _flat(x: Any) -> str:
    return " ".join(_flat(i) for i in x) if isinstance(x, list) else str(x)


def _params(kind: str, body: list) -> Params:
    values = {}
    for item in body:
        if not isinstance(item, list) or len(item) != 2 or isinstance(item[0], list):
            raise ValueError(f"bad parameter entry ({_flat(item)})")
        values[str(item[0])] = _value(item[1])
    return Params(kind, values)


def _sense_body(body: list) -> SenseBody:
    time = _time(body[0])
    parts: dict[str, list] = {}
    for item in body[1:]:
        if isinstance(item, list) and item and isinstance(item[0], str):
            parts[item[0]] = item[1:]
    vm = parts["view_mode"]
    st = parts["stamina"]
    sp = parts["speed"]
    counted = ("kick", "dash", "turn", "say", "turn_neck", "catch", "move", "change_view", "change_focus")
    counts = {k: _int(parts[k][0], 0, MAX_TIME * 10, k) for k in counted if k in parts}
    collision = tuple(_flat(c) for c in parts.get("collision", []))
    extra = {k: v for k, v in parts.items() if k not in counted and k not in
             ("view_mode", "stamina", "speed", "head_angle", "collision")}
    if vm[0] not in ("high", "low") or vm[1] not in ("narrow", "normal", "wide"):
        raise ValueError(f"bad view_mode ({_flat(vm)})")
    return SenseBody(time=time, view_quality=str(vm[0]), view_width=str(vm[1]), stamina=_num(st[0]),
                     effort=_num(st[1]), capacity=_num(st[2]) if len(st) > 2 else None, speed=_num(sp[0]),
                     speed_dir=_num(sp[1]), head_angle=_num(parts["head_angle"][0]), counts=counts,
                     collision=collision, extra=extra)


def _seen(item: list) -> SeenObject:
    name = item[0]
    if not isinstance(name, list) or not name:
        raise ValueError(f"bad object ({_flat(item)})")
    head = str(name[0])
    kind = _OBJECT_KIND.get(head)
    if kind is None:
        raise ValueError(f"unknown object '{head}'")
    nums = [_num(v) for v in item[1:] if not (isinstance(v, str) and v in _STATE_FLAGS)]
    if not nums:
        raise ValueError(f"object without a direction ({_flat(item)})")
    close = head.isupper()
    team = unum = None
    goalie = False
    if kind == "player" and not close:
        team = str(name[1]) if len(name) > 1 else None
        unum = _unum(name[2]) if len(name) > 2 else None
        goalie = len(name) > 3 and name[3] == "goalie"
    if len(nums) == 1:  # only a direction (far objects)
        return SeenObject(kind, tuple(str(n) for n in name), None, nums[0], team=team, unum=unum,
                          goalie=goalie, close=close)
    def get(i):
        return (nums[i] if len(nums) > i else None)
    return SeenObject(kind, tuple(str(n) for n in name), nums[0], nums[1], get(2), get(3), get(4), get(5),
                      team=team, unum=unum, goalie=goalie, close=close)


def _see(body: list) -> See:
    return See(_time(body[0]), tuple(_seen(item) for item in body[1:]))


def _hear(body: list) -> Hear:
    time = _time(body[0])
    if not isinstance(body[1], str):
        raise ValueError(f"bad sender ({_flat(body[1])})")
    sender = str(body[1])
    if len(body) >= 4 and sender not in _NAMED_SENDERS:
        # (hear T dir our|opp unum "msg") or (hear T dir our|opp "msg")
        if len(body) == 5:
            return Hear(time, f"{body[2]} {sender}", _flat(body[4]), unum=_unum(body[3]))
        return Hear(time, f"{body[2]} {sender}", _flat(body[3]))
    return Hear(time, sender, _flat(body[2]) if len(body) > 2 else "")


def _global_object(item: list) -> GlobalObject:
    name = item[0]
    head = str(name[0])
    rest = item[1:]
    nums = [_num(v) for v in rest if not isinstance(v, list) and v not in _STATE_FLAGS]
    if len(nums) < 2:
        raise ValueError(f"object without a position ({_flat(item)})")
    subs = {str(s[0]): s[1:] for s in rest if isinstance(s, list) and s}
    if head == "b":
        return GlobalObject("ball", ("b",), nums[0], nums[1], nums[2], nums[3])
    if head == "g":
        return GlobalObject("goal", tuple(str(n) for n in name), nums[0], nums[1])
    if head == "p":
        team = str(name[1])
        unum = _unum(name[2]) if len(name) > 2 else None
        goalie = "g" in [str(n) for n in name[3:]] or "goalie" in [str(n) for n in name[3:]]
        stamina = tuple(_num(v) for v in subs.get("stamina", []))
        return GlobalObject("player", tuple(str(n) for n in name), nums[0], nums[1], nums[2], nums[3],
                            body=nums[4] if len(nums) > 4 else None, neck=nums[5] if len(nums) > 5 else None,
                            team=team, unum=unum, goalie=goalie, stamina=stamina)
    raise ValueError(f"unknown object '{head}'")


def _global_view(kind: str, body: list) -> GlobalView:
    time = _time(body[0])
    playmode = None
    score = None
    view_mode = None
    objects = []
    for item in body[1:]:
        if not isinstance(item, list) or not item:
            raise ValueError(f"bad entry ({_flat(item)})")
        if isinstance(item[0], list):
            objects.append(_global_object(item))
        elif item[0] == "pmode":
            playmode = str(item[1])
        elif item[0] == "score":
            score = (_int(item[1], 0, 10**6, "score"), _int(item[2], 0, 10**6, "score"))
        elif item[0] == "vmode" and len(item) >= 3:
            view_mode = (str(item[1]), str(item[2]))
    return GlobalView(kind, time, tuple(objects), playmode, score, view_mode)


# ---- fast paths: the same records for well-formed messages, found with C-level regex/json work.
# Anything they do not accept exactly goes through the careful path above, which says what is wrong.
_END = "\x00 \n\r\t"
_SEE = re.compile(r"\(see (\d+)((?: \(\([^()]*\)[^()\"]*\))*)\)")
_SEE_OBJECT = re.compile(r" \(\(([^()]*)\)([^()\"]*)\)")
_PLAIN_QUOTED = re.compile(r'"[^"\\\s()]*"')
_NOT_JSON_SAFE = re.compile(r'["\\\x00-\x08\x0b\x0c\x0e-\x1f]')  # quotes, escapes, control characters
_PLAIN_NUMBERS = re.compile(r"(?: -?[0-9]{1,9}(?:\.[0-9]*)?)+")
_HEAR_MATE = re.compile(r'\(hear ([0-9]+) ([^\s()"]+) ([^\s()"]+) ([^\s()"]+) "([^"\\]*)"\)')  # dir our|opp unum
_NAMED_SENDERS = frozenset(("referee", "self", "coach", "online_coach_left", "online_coach_right"))
_MISSING: Any = object()
_CACHE_MAX = 20000  # the fast paths' remembered texts (pure functions of them; a game has far fewer)


def _fast_sexp(text: str) -> list | None:
    """`parse(text)` for a message without quoted strings, built by `json` (None: not that simple).

    The tokens (parse's own: parentheses and runs of other non-space characters) joined as JSON
    strings, then each parenthesis token with its comma turned into a bracket (only they contain a
    quote next to a parenthesis, so atoms stay as they are):
    `(a (b) ())` -> `"(","a","(","b",")","(",")",")"` -> `["a",["b"],[]]`."""
    if _NOT_JSON_SAFE.search(text) is not None or not text.startswith("("):
        return None
    joined = '"' + '","'.join(text.replace("(", " ( ").replace(")", " ) ").split()) + '"'
    joined = joined.replace('"(",")"', "[]").replace('"(",', "[").replace(',")"', "]")
    if '"("' in joined or '")"' in joined:  # a lone parenthesis at an end: unbalanced
        return None
    try:
        sx = json.loads(joined)
    except ValueError:
        return None
    return sx if isinstance(sx, list) else None


def _fast_see(text: str) -> See | None:
    """A well-formed `see` straight from its text: one regex for its objects, each object's record
    cached by its text (a player standing still sees the same flags the same way, cycle after cycle)."""
    m = _SEE.fullmatch(text)
    if m is None:
        return None
    time = _time(m.group(1))
    seen = _sight(m.group(2))
    return None if seen is None else See(time, seen)


@functools.lru_cache(maxsize=_CACHE_MAX)
def _sight(text_objects: str) -> tuple[SeenObject, ...] | None:
    """The objects of a `see`'s text (remembered: a player standing still sees the same sight)."""
    objects = []
    for found in _SEE_OBJECT.finditer(text_objects):
        obj = _fast_seen(found.group(1), found.group(2))
        if obj is None:
            return None
        objects.append(obj)
    return tuple(objects)


@functools.lru_cache(maxsize=_CACHE_MAX)
def _seen_name(name: str) -> tuple | None:
    """(kind, name, team, unum, goalie, close) of a seen object's name text, as `_seen` reads it;
    None when the careful path must decide. Cached: a game has some 80 names."""
    got = None
    words = name.split()
    if words and all('"' not in w for w in words[:1] + words[2:]) and (len(words) < 2 or '"' not in words[1]
                                                                        or _PLAIN_QUOTED.fullmatch(words[1])):
        if len(words) > 1 and '"' in words[1]:
            words[1] = words[1][1:-1]
        kind = _OBJECT_KIND.get(words[0])
        if kind is not None:
            close = words[0].isupper()
            team = unum = None
            goalie = False
            n = len(words)
            if kind == "player" and not close:
                team = words[1] if n > 1 else None
                try:
                    unum = _unum(words[2]) if n > 2 else None
                except ValueError:
                    unum = _MISSING
                goalie = n > 3 and words[3] == "goalie"
            if unum is not _MISSING:
                got = (kind, tuple(words), team, unum, goalie, close)
    return got


@functools.lru_cache(maxsize=_CACHE_MAX)
def _fast_seen(name: str, nums_text: str) -> SeenObject | None:
    """`_seen` of one object's name and number texts, or None when the careful path must decide
    (remembered: the flags a still player sees come the same way cycle after cycle)."""
    named = _seen_name(name)
    if named is None:
        return None
    if _PLAIN_NUMBERS.fullmatch(nums_text) is not None:  # finite and well below MAX_MAGNITUDE
        nums = list(map(float, nums_text.split()))
    else:
        nums = []
        for v in nums_text.split():
            if v in _STATE_FLAGS:
                continue
            x = float(v)
            if not -MAX_MAGNITUDE <= x <= MAX_MAGNITUDE:  # also False for nan
                return None
            nums.append(x)
    if not nums:
        return None
    kind, words, team, unum, goalie, close = named
    if len(nums) == 1:  # only a direction (far objects)
        return SeenObject(kind, words, None, nums[0], team=team, unum=unum, goalie=goalie, close=close)
    nums += [None] * (6 - len(nums))
    return SeenObject(kind, words, nums[0], nums[1], nums[2], nums[3], nums[4], nums[5], team=team,
                      unum=unum, goalie=goalie, close=close)


def parse_message(text: str) -> Message:
    """The typed record of one server message (Unparsed, with the reason, if it makes no sense).

    The same record as `parse_message_careful(text)`, sooner: a `see`, a team-mate's `hear` and
    `(think)` are read straight from their text, other messages without quoted strings go through
    `json`; whatever those fast paths do not accept exactly takes the careful path."""
    stripped = text.rstrip(_END)
    if stripped == "(think)":
        return Other("think", ())
    if stripped.startswith("(see "):
        try:
            see = _fast_see(stripped)
        except (IndexError, KeyError, ValueError, TypeError, OverflowError):
            see = None
        if see is not None:
            return see
    if stripped.startswith("(hear "):
        m = _HEAR_MATE.fullmatch(stripped)
        if m is not None and m.group(2) not in _NAMED_SENDERS:
            with contextlib.suppress(ValueError):
                return Hear(_time(m.group(1)), f"{m.group(3)} {m.group(2)}", m.group(5), unum=_unum(m.group(4)))
    return _typed(text, _fast_sexp(stripped))


def parse_message_careful(text: str) -> Message:
    """`parse_message` by the careful S-expression parser only (the reference for the fast paths)."""
    return _typed(text, None)


def _typed(text: str, sx: list | None) -> Message:
    """The record of a message from its S-expression (parsed here carefully when `sx` is None)."""
    if sx is None:
        try:
            sx = parse(text)
        except SexpError as exc:
            return Unparsed(text, str(exc))
    if not sx or not isinstance(sx[0], str):
        return Unparsed(text, "message has no head")
    head, body = sx[0], sx[1:]
    try:
        if head in ("init", "reconnect"):
            if body and body[0] == "ok":
                return InitReply(None, None, None)
            if len(body) == 2 and body[0] in ("l", "r") and body[1] == "ok":  # an online coach's "(init l ok)"
                return InitReply(str(body[0]), None, None)
            if body[0] not in ("l", "r"):
                raise ValueError(f"side must be l or r, not ({_flat(body[0])})")
            return InitReply(str(body[0]), _unum(body[1]), str(body[2]) if len(body) > 2 else None,
                             reconnect=head == "reconnect")
        if head in ("server_param", "player_param", "player_type"):
            return _params(head, body)
        if head == "sense_body":
            return _sense_body(body)
        if head == "see":
            return _see(body)
        if head == "hear":
            return _hear(body)
        if head in ("see_global", "fullstate"):
            return _global_view(head, body)
        if head == "ok":
            if body and body[0] == "look":
                return _global_view("look", body[1:])
            return Ok(str(body[0]) if body else "", tuple(body[1:]))
        if head == "error":
            return ServerError(_flat(body))
        if head == "warning":
            return Warning_(_flat(body))
        if head in _OTHER_HEADS:
            return Other(head, tuple(body))
    except (IndexError, KeyError, ValueError, TypeError, OverflowError, RecursionError) as exc:
        return Unparsed(text, f"malformed '{head}' ({exc.__class__.__name__}: {exc})")
    return Unparsed(text, f"unknown message '{head}'")
