"""Player commands in the soccer server's syntax: parse, validate, execute, count the bad ones.

What the server does with a bad command, and what we do:

* unknown command or malformed arguments: the server answers `(error illegal_command_form)` and
  drops the rest of that message (earlier commands of the message stand). Counted as `unknown`.
* argument out of range (or not finite): the server bounds it (`NormalizeDashPower`, ...; a NaN
  ends at the lower bound). Executed bounded, counted as `out_of_range`.
* a second body command (dash, turn, kick, catch, move, tackle) in one cycle, or a second
  turn_neck: ignored by the server. Counted as `repeated`.
* a command not allowed now (move during play, catch by a field player or outside play_on, kick
  without the ball in reach): the server ignores it or marks a kick/catch fault. Counted as
  `not_allowed`.

Nothing here raises on bad input: agents cannot crash the match.
"""

from __future__ import annotations

import math
import re
from collections import Counter
from dataclasses import dataclass, field

from soccerdecide.sexp import split_top_level as split_message  # the name its users import
from soccerdecide.soccer2d.server.physics import (
    C_ATTENTIONTO,
    C_CHANGE_FOCUS,
    C_POINTTO,
    C_SAY,
    Physics,
)

BAD_KINDS = ("unknown", "out_of_range", "repeated", "not_allowed")
# the commands of which the server executes one per cycle (the player's body acts once)
BODY_COMMANDS = ("dash", "turn", "kick", "catch", "move", "tackle")
_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$|^[+-]?(nan|inf)$", re.I)
# name -> (number of numeric arguments: min, max), bounds per argument (server parameter names)
_SIGNATURES: dict[str, tuple[int, int]] = {
    "dash": (1, 2), "turn": (1, 1), "turn_neck": (1, 1), "kick": (2, 2), "catch": (1, 1),
    "move": (2, 2), "tackle": (1, 1), "change_focus": (2, 2),
}
_WORD_COMMANDS = {"change_view", "say", "pointto", "attentionto", "done", "ear", "clang", "synch_see",
                  "sense_body", "score", "bye", "compression"}


@dataclass
class CommandStats:
    """Bad commands per (team side, kind); every command seen per side."""

    bad: Counter = field(default_factory=Counter)
    total: Counter = field(default_factory=Counter)

    def count(self, side: str, kind: str) -> None:
        self.bad[(side, kind)] += 1

    def by_kind(self) -> dict[str, int]:
        out = dict.fromkeys(BAD_KINDS, 0)
        for (_, kind), n in self.bad.items():
            out[kind] += n
        return out


def format_number(value: float) -> str:
    return format(value, ".6g")


def format_command(name: str, args: tuple) -> str:
    """The server-syntax text of a command, e.g. `(dash 100)`, `(kick 85.9 -7.78)`."""
    if len(args) == 1 and type(args[0]) is float:  # the common case (dash, turn): the same text, directly
        return f"({name} {args[0]:.6g})"
    parts = [name]
    for a in args:
        t = type(a)
        if t is float or t is int:  # the common case first (`format_number`, without the isinstance checks)
            parts.append(format(a, ".6g"))
        else:
            parts.append(format_number(a) if isinstance(a, float | int) and not isinstance(a, bool) else str(a))
    return "(" + " ".join(parts) + ")"


def parse_command(group: str) -> tuple[str, tuple] | None:
    """(name, args) of one `(name args...)` group, or None if the server would reject it."""
    inner = group[1:-1].strip()
    if not inner:
        return None
    name, _, rest = inner.partition(" ")
    rest = rest.strip()
    if name in _SIGNATURES:
        lo, hi = _SIGNATURES[name]
        tokens = rest.split()
        if not lo <= len(tokens) <= hi or not all(_NUMBER.match(t) for t in tokens):
            if name == "tackle" and len(tokens) == 2 and _NUMBER.match(tokens[0]) \
                    and tokens[1] in ("on", "off", "true", "false"):
                return name, (float(tokens[0]), tokens[1] in ("on", "true"))  # the intentional foul
            return None
        return name, tuple(float(t) for t in tokens)
    if name in _WORD_COMMANDS:
        if name == "change_view":
            tokens = rest.split()
            if not tokens or tokens[0] not in ("narrow", "normal", "wide") or len(tokens) > 2:
                return None
            return name, (tokens[0],)
        if name == "say":
            return name, (rest,)
        return name, (rest,) if rest else ()
    return None


def command_name(group: str) -> str:
    """`"(dash 100 30)"` -> `"dash"`: the first word of one command group."""
    return group[1:].split(" ", 1)[0].rstrip(")").strip()


def keep_one_body_command(text: str) -> tuple[str, int]:
    """The message with only its first body command (`BODY_COMMANDS`), and how many were dropped.

    The server executes one body command per cycle; librcsc's `ActionEffector` likewise holds a single
    body command per cycle. A message the parser cannot split is returned as it is (the server will
    answer it with an error, which callers report)."""
    groups = split_message(text)
    if not groups:
        return text, 0
    kept: list[str] = []
    dropped = 0
    have_body = False
    for group in groups:
        if command_name(group) in BODY_COMMANDS:
            if have_body:
                dropped += 1
                continue
            have_body = True
        kept.append(group)
    return ("".join(kept) if dropped else text), dropped


class CommandExecutor:
    """Executes one player's commands on the physics, with the server's rules, and counts bad ones."""

    def __init__(self, phys: Physics, stats: CommandStats) -> None:
        self.phys = phys
        self.stats = stats
        sp = phys.sp
        self.bounds = {
            "dash": ((sp.min_dash_power, sp.max_dash_power), (sp.min_dash_angle, sp.max_dash_angle)),
            "turn": ((sp.minmoment, sp.maxmoment),),
            "turn_neck": ((sp.minneckmoment, sp.maxneckmoment),),
            "kick": ((sp.minpower, sp.maxpower), (sp.minmoment, sp.maxmoment)),
            "catch": ((sp.min_catch_angle, sp.max_catch_angle),),
            "tackle": ((sp.minmoment, sp.maxmoment),),
            # the server does not bound move; we keep it on the pitch plus margin so that an
            # absurd value cannot put a player at infinity (counted as out_of_range)
            "move": ((-57.5, 57.5), (-39.0, 39.0)),
        }
        # `execute_one_float`'s commands (named as their `Physics` methods) and their argument's bounds
        self._one_float = {name: self.bounds[name][0] for name in ("dash", "turn")}

    def _checked(self, side: str, name: str, args: tuple) -> tuple:
        """Arguments bounded like the server; out-of-range or non-finite ones are counted."""
        bounds = self.bounds.get(name)
        if bounds is None:
            return args
        n = len(args)
        if n == 1:  # the common case (turn, dash, catch, ...): one float within its bounds, as it is
            value = args[0]
            lo, hi = bounds[0]
            if type(value) is float and lo <= value <= hi:
                return args
        elif n <= len(bounds):  # floats within their bounds, returned as they are
            for value, (lo, hi) in zip(args, bounds, strict=False):
                if type(value) is not float or not lo <= value <= hi:
                    break
            else:
                return args
        out = []
        bad = False
        for value, (lo, hi) in zip(args, bounds, strict=False):
            if not math.isfinite(value):
                bad = True
                value = hi if value == math.inf else lo
            elif value < lo or value > hi:
                bad = True
                value = min(max(value, lo), hi)
            out.append(float(value))
        if bad:
            self.stats.count(side, "out_of_range")
        return tuple(out)

    def execute_one_float(self, i: int, side: str, name: str, value: float) -> None:
        """`execute(i, side, name, (value,))` for the players' usual command, a dash or a turn with one
        float argument within its bounds, without the general path's checks (the same effect and
        counts); anything else goes the general way."""
        bounds = self._one_float.get(name)
        if bounds is not None and bounds[0] <= value <= bounds[1]:
            self.stats.total[side] += 1
            if not getattr(self.phys, name)(i, value):
                self.stats.count(side, "repeated")
            return
        self.execute(i, side, name, (value,))

    def execute(self, i: int, side: str, name: str, args: tuple) -> None:
        """One command of player index `i` (0..21) of team `side` ('l'/'r')."""
        phys = self.phys
        self.stats.total[side] += 1
        foul = False
        if name == "tackle" and len(args) > 1:
            foul, args = bool(args[1]), args[:1]
        if name in self.bounds:  # dash, turn, turn_neck, kick, catch, move, tackle: numeric arguments
            args = self._checked(side, name, args)
        if name == "dash":
            ok = phys.dash(i, *args)
            if not ok:
                self.stats.count(side, "repeated")
        elif name == "turn":
            if not phys.turn(i, args[0]):
                self.stats.count(side, "repeated")
        elif name == "turn_neck":
            if not phys.turn_neck(i, args[0]):
                self.stats.count(side, "repeated")
        elif name == "kick":
            result = phys.kick(i, args[0], args[1])
            if result == "repeated":
                self.stats.count(side, "repeated")
            elif result == "fault":
                self.stats.count(side, "not_allowed")
        elif name == "catch":
            result = phys.catch(i, args[0])
            if result == "repeated":
                self.stats.count(side, "repeated")
            elif result == "fault":
                self.stats.count(side, "not_allowed")
        elif name == "move":
            result = phys.move(i, args[0], args[1])
            if result != "moved":
                self.stats.count(side, "repeated" if result == "repeated" else "not_allowed")
        elif name == "tackle":
            if phys.tackle(i, args[0], foul) == "repeated":
                self.stats.count(side, "repeated")
        elif name == "change_view":
            phys.change_view(i, args[0])
        elif name == "say":
            if len(args[0]) <= int(phys.sp.say_msg_size) + 2:
                phys.counts[i, C_SAY] += 1
            else:
                self.stats.count(side, "out_of_range")
        elif name == "pointto":
            phys.counts[i, C_POINTTO] += 1
        elif name == "attentionto":
            phys.counts[i, C_ATTENTIONTO] += 1
        elif name == "change_focus":
            phys.counts[i, C_CHANGE_FOCUS] += 1
        # done, ear, clang, synch_see, sense_body, score, bye, compression: accepted, no effect here

    def execute_text(self, i: int, side: str, text: str) -> None:
        """A raw message: commands run in order until the first one the server would reject."""
        groups = split_message(text)
        if groups is None or not groups:
            self.stats.total[side] += 1
            self.stats.count(side, "unknown")
            return
        for group in groups:
            parsed = parse_command(group)
            if parsed is None:
                self.stats.total[side] += 1
                self.stats.count(side, "unknown")
                return
            self.execute(i, side, *parsed)
