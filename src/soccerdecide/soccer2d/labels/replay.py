"""Replay of a game log: the global state per frame, who can kick the ball, and who kicked how.

A *frame* is one `(show ...)` line of the .rcg. Cycles repeat while the clock is stopped (before
kick-off, after goals, fouls), so a frame is identified by `(time, stoppage)`: the game time and its
repeat index within that time (0 for the first show of a cycle). Every cycle where a player can
kick the ball is a *situation* (seed B, section 3.3): the supervisor stops there, builds that
player's egocentric world model from the global data (`EgoWorld.from_show`, the same code the live
agent's view goes through) and computes the 35 attributes.

Kicks come from the .rcl when one is given (`(kick POWER DIR)` of `Recv TEAM_UNUM:` lines, with the
arguments), otherwise from the kick counters of consecutive shows (no arguments). A command
received during frame (T, S) acts in the step to the next frame.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.server._defaults import SERVER_DEFAULTS
from soccerdecide.soccer2d.server.logs.model import LazyShow
from soccerdecide.soccer2d.server.logs.rcg import RcgLog, Show, read_rcg
from soccerdecide.soccer2d.server.logs.rcl import RclEntry, read_rcl
from soccerdecide.soccer2d.team.attributes import compute_attributes
from soccerdecide.soccer2d.team.worldmodel import EgoWorld

GOALIE_FLAG = 0x8
KICK_COUNTER = 0  # index of the kick count in a show's `(c ...)` counters
SIDES = ("l", "r")
_KICK = re.compile(r"\(kick\s+([-+0-9.eE]+)\s+([-+0-9.eE]+)\)")


def parse_kick(text: str) -> tuple[float, float] | None:
    """(power, direction) of the first `(kick POWER DIR)` in a player's message (the one the server executes)."""
    m = _KICK.search(text)
    return None if m is None else (float(m.group(1)), float(m.group(2)))


@dataclass(frozen=True, slots=True)
class Situation:
    """One player who can kick the ball in one frame, with his view of the game."""

    frame: int
    time: int
    stoppage: int
    side: str
    unum: int
    playmode: str
    ego: EgoWorld
    attributes: np.ndarray

    @property
    def key(self) -> tuple[int, int, str, int]:
        return (self.time, self.stoppage, self.side, self.unum)


@dataclass(frozen=True, slots=True)
class SituationRef:
    """Where a situation is, without its world model (cheap to list for a whole game)."""

    frame: int
    time: int
    stoppage: int
    side: str
    unum: int


@dataclass(frozen=True, slots=True)
class Kick:
    """A kick: decided in `frame` (the ball moves in the step to the next frame)."""

    frame: int
    time: int
    stoppage: int
    side: str
    unum: int
    power: float  # NaN when only the counters tell (no rcl)
    direction: float  # degrees relative to the body; NaN without rcl


def sibling_rcl(rcg: Path) -> Path | None:
    """The .rcl written next to a .rcg (`game.rcg[.gz]` -> `game.rcl[.gz]`), if it exists."""
    name = rcg.name
    stem = name[: -len(".rcg.gz")] if name.endswith(".rcg.gz") else name[: -len(".rcg")] if name.endswith(
        ".rcg") else None
    if stem is None:
        return None
    for candidate in (rcg.with_name(stem + ".rcl"), rcg.with_name(stem + ".rcl.gz")):
        if candidate.is_file():
            return candidate
    return None


class Replay:
    """A game log opened for replay (frames, kickable players, situations, kicks)."""

    def __init__(self, log: RcgLog, *, name: str = "log", rcl: list[RclEntry] | None = None) -> None:
        if not log.shows:
            raise SoccerdecideError(f"{name}: the log has no show lines, nothing to replay")
        self.log = log
        self.name = name
        self.rcl = rcl
        self.frames: list[Show] = log.shows
        self.stoppage: list[int] = [show.stoppage for show in self.frames]  # the rcl's S of the frame
        self._frame_of = {(s.time, k): i for i, (s, k) in enumerate(zip(self.frames, self.stoppage, strict=True))}
        sp = log.server_param
        self.player_size = float(sp.get("player_size", SERVER_DEFAULTS["player_size"]))
        self.ball_size = float(sp.get("ball_size", SERVER_DEFAULTS["ball_size"]))
        default_margin = float(sp.get("kickable_margin", SERVER_DEFAULTS["kickable_margin"]))
        margins: dict[int, float] = {}
        for t in log.player_types:
            try:
                margins[int(t["id"])] = float(t.get("kickable_margin", default_margin))
            except (KeyError, ValueError):
                continue
        self._margins = margins
        self._default_margin = default_margin

    @classmethod
    def open(cls, rcg: str | Path, rcl: str | Path | None = None, *, find_rcl: bool = True,
             lazy: bool = False) -> Replay:
        """Read `rcg` (and `rcl`, or the .rcl next to it when `find_rcl`).

        `lazy`: shows are parsed in full only where needed (`LazyShow`: a frame where someone can kick,
        or one a caller reads); the situations are the same. For a log just written by our simulator
        (a malformed show line is then an error when used, not a skipped line)."""
        rcg = Path(rcg)
        log = read_rcg(rcg, lazy_shows=lazy)
        rcl_path = Path(rcl) if rcl is not None else (sibling_rcl(rcg) if find_rcl else None)
        entries = read_rcl(rcl_path) if rcl_path is not None else None
        return cls(log, name=rcg.name, rcl=entries)

    # ------------------------------------------------------------------ frames

    def __len__(self) -> int:
        return len(self.frames)

    def frame_index(self, time: int, stoppage: int = 0) -> int:
        found = self.frame_at(time, stoppage)
        if found is None:
            raise SoccerdecideError(f"{self.name}: no frame for cycle {time} (stoppage {stoppage})")
        return found

    def frame_at(self, time: int, stoppage: int = 0) -> int | None:
        """The frame of `(time, stoppage)` (an rcl line's `T,S`), or None if the rcg has none."""
        return self._frame_of.get((time, stoppage))

    def kickable_area(self, type_id: int) -> float:
        return self.player_size + self.ball_size + self._margins.get(type_id, self._default_margin)

    def _positions(self, frame: int) -> tuple[float, float, list[tuple[str, int, int, int, float, float]]]:
        """Ball x, y and every player's (side, unum, type_id, state, x, y) in `frame`."""
        show = self.frames[frame]
        if isinstance(show, LazyShow):
            return show.positions()
        return show.ball[0], show.ball[1], [(p.side, p.unum, p.type_id, p.state, p.x, p.y) for p in show.players]

    def kickable_players(self, frame: int) -> list[tuple[str, int]]:
        """Players who can kick the ball in `frame`, nearest first."""
        bx, by, players = self._positions(frame)
        found = []
        for side, unum, type_id, state, x, y in players:
            if not state:
                continue
            d = math.hypot(x - bx, y - by)
            if d <= self.kickable_area(type_id):
                found.append((d, side, unum))
        found.sort()
        return [(side, unum) for _, side, unum in found]

    def is_goalie(self, frame: int, side: str, unum: int) -> bool:
        for s, u, _, state, _, _ in self._positions(frame)[2]:
            if s == side and u == unum:
                return bool(state & GOALIE_FLAG)
        raise KeyError((side, unum))

    # ------------------------------------------------------------------ situations

    def situation_refs(self, *, sides: tuple[str, ...] = SIDES, playmodes: tuple[str, ...] | None = ("play_on",),
                       goalies: bool = False) -> list[SituationRef]:
        """Every (frame, player) where the player can kick the ball, in log order.

        By default only in play_on and without goalies, as the team consults its ball holder
        (set plays and the goalie follow the base behaviour). `playmodes=None` keeps every mode.
        """
        out = []
        for i, show in enumerate(self.frames):
            if playmodes is not None and show.playmode not in playmodes:
                continue
            for side, unum in self.kickable_players(i):
                if side in sides and (goalies or not self.is_goalie(i, side, unum)):
                    out.append(SituationRef(i, show.time, self.stoppage[i], side, unum))
        return out

    def ego(self, frame: int, side: str, unum: int) -> EgoWorld:
        """The player's egocentric world model in `frame`, from the global log data."""
        show = self.frames[frame]
        keys = [("l", u) for u in range(1, 12)] + [("r", u) for u in range(1, 12)]
        types = {(p.side, p.unum): p.type_id for p in show.players}
        ka = np.array([self.kickable_area(types.get(k, 0)) for k in keys])
        return EgoWorld.from_show(show, side, unum, kickable_area=ka)

    def situation(self, ref: SituationRef) -> Situation:
        ego = self.ego(ref.frame, ref.side, ref.unum)
        return Situation(ref.frame, ref.time, ref.stoppage, ref.side, ref.unum, self.frames[ref.frame].playmode,
                         ego, compute_attributes(ego))

    def situations(self, **kwargs) -> Iterator[Situation]:
        """`situation_refs(**kwargs)` with each player's world model and 35 attributes."""
        for ref in self.situation_refs(**kwargs):
            yield self.situation(ref)

    # ------------------------------------------------------------------ kicks

    @cached_property
    def team_sides(self) -> dict[str, str]:
        left, right = self.log.team_names
        return {left: "l", right: "r"}

    @cached_property
    def kicks(self) -> list[Kick]:
        """Every kick of the game, in order: from the rcl if present, else from the counters."""
        return self._kicks_from_rcl() if self.rcl is not None else self._kicks_from_counters()

    def _kicks_from_rcl(self) -> list[Kick]:
        sides = self.team_sides
        out = []
        for e in self.rcl or ():
            if e.kind != "player" or e.team not in sides or "(kick" not in e.text:
                continue
            args = parse_kick(e.text)
            frame = self.frame_at(e.time, e.stoppage)
            if args is None or frame is None:  # frame None: a stopped-clock repeat the rcg does not have
                continue
            out.append(Kick(frame, e.time, e.stoppage, sides[e.team], int(e.unum or 0), *args))
        return out

    def _kicks_from_counters(self) -> list[Kick]:
        out = []
        prev: dict[tuple[str, int], int] = {}
        for i, show in enumerate(self.frames):
            for p in show.players:
                if not p.counts:
                    continue
                key = (p.side, p.unum)
                count = p.counts[KICK_COUNTER]
                if key in prev and count > prev[key] and i > 0:
                    before = self.frames[i - 1]
                    out.append(Kick(i - 1, before.time, self.stoppage[i - 1], p.side, p.unum, math.nan, math.nan))
                prev[key] = count
        return out

    def kick_at(self, frame: int, side: str, unum: int) -> Kick | None:
        """The player's kick decided in `frame`, if he kicked then."""
        return self._kick_index.get((frame, side, unum))

    @cached_property
    def _kick_index(self) -> dict[tuple[int, str, int], Kick]:
        return {(k.frame, k.side, k.unum): k for k in self.kicks}
