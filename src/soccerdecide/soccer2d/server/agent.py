"""The agent interface of the embedded simulator: what a player sees, and how it acts.

A team is an object with a `name` and `create_agents(side) -> list[Agent]` (11 agents, index 0 is
the goalie, unum = index + 1), and optionally `choose_types(types) -> 11 type ids` to field
heterogeneous player types (default: all type 0; a non-default type at most `pt_max` times).
Every cycle each agent's `act(world, commands)` is called once:

* `world` (`WorldModel`) is the full state, like the server's `fullstate` option, **in the team's own
  frame**: the team always attacks toward +x and defends the goal at x = -52.5, whichever side it
  plays on (for the right team the server's coordinates are mirrored, angles turned by 180 degrees,
  exactly as rcssserver mirrors what it sends to right-side players). Angles are degrees; body is
  global (in the own frame), neck is relative to the body. Play modes are the server's strings
  (`kick_off_l`, `play_on`, ...); `world.our_side` says which letter is ours, `world.mode_side` says
  'our' / 'their' / None for the mode's beneficiary.
* `commands` (`Commands`) takes the server's commands: `dash(power, direction=0)`, `turn(moment)`,
  `kick(power, direction)`, `turn_neck(moment)`, `catch(direction)`, `move(x, y)` (own frame),
  `change_view(width)`, `say(text)`, `tackle(angle)`, or `send(text)` with raw server syntax
  (`"(dash 100)(turn_neck 30)"`). One body command per cycle counts; extra or bad ones are handled as
  the server handles them and counted (see `commands.py`).

Commands act immediately after `act` returns, in a random order of players per cycle (as the
server processes messages in arrival order); their effect is visible in the next cycle's world.

With the optional view-cone filter (`Match(view_cone=True)`), players and the ball outside the
agent's view cone (body + neck direction, view width) and beyond `visible_distance` are given as
NaN in `world.player(k)` / `world.ball` / `teammates` / `opponents`, and `world.visible` marks
which of the 22 players are seen. (`world.view` always holds the full state: a filtered agent should
not read it.)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from soccerdecide.angles import wrap_deg
from soccerdecide.soccer2d.server.params import PlayerType, ServerParams
from soccerdecide.soccer2d.server.playmodes import side_letter
from soccerdecide.soccer2d.server.sides import FIRST_TEAM, UNUMS


class Agent(Protocol):
    def act(self, world: WorldModel, commands: Commands) -> None: ...


class Team(Protocol):
    name: str

    def create_agents(self, side: str) -> list[Agent]: ...


@dataclass(frozen=True, slots=True)
class PlayerState:
    """One player as seen by an agent (own frame, degrees)."""

    unum: int
    teammate: bool
    goalie: bool
    type_id: int
    x: float
    y: float
    vx: float
    vy: float
    body: float
    neck: float
    stamina: float
    effort: float
    recovery: float
    capacity: float


class _once:  # noqa: N801 (used like `functools.cached_property`)
    """`functools.cached_property` without its lock (Python 3.11 takes an RLock on every first read):
    computed on the first read, then an instance attribute. A team view is read by one thread."""

    def __init__(self, func) -> None:
        self.func = func
        self.name = func.__name__
        self.__doc__ = func.__doc__

    def __set_name__(self, owner, name: str) -> None:
        self.name = name

    def __get__(self, obj, objtype=None):
        if obj is None:
            return self
        value = obj.__dict__[self.name] = self.func(obj)
        return value


#: the 22 server indices in a team's own order (ours first), by side
_ORDER = {"l": np.arange(22), "r": np.r_[11:22, 0:11]}


class TeamView:
    """The state of one cycle in one team's own frame, shared by the team's 11 agents.

    Arrays: `pos`, `vel` (22, 2) with our players 0..10 then the opponents 0..10 (unum = k % 11 + 1),
    `body`, `neck` (22,) degrees, `stamina`, `effort`, `recovery`, `capacity`, `type_id`, `goalie`,
    `kickable_area` (22,); `ball_pos`, `ball_vel` (2,). The same numbers as Python floats, for the
    agents' one-number reads: `pos_list`, `vel_list`, `body_list`, `stamina_list`, `effort_list`,
    `type_list`, `ball_tuple` (x, y, vx, vy).
    """

    def __init__(self, *, side: str, time: int, stoppage: int, playmode: str, score: tuple[int, int],
                 sp: ServerParams, player_types: list[PlayerType], phys, ball_catcher: int) -> None:
        self.side = side
        self.time = time
        self.stoppage = stoppage
        self.playmode = playmode
        self.sp = sp
        self.player_types = player_types
        flip = side == "r"
        order = _ORDER["r" if flip else "l"]
        s = -1.0 if flip else 1.0
        if flip:  # the right team: its players first (indexing with `order` copies)
            def take(a: np.ndarray) -> np.ndarray:
                return a[order]
        else:  # the left team: the server's order (a copy, cheaper than indexing with 0..21)
            def take(a: np.ndarray) -> np.ndarray:
                return a.copy()
        self.pos = (phys.pos[order] if flip else phys.pos) * s
        self.vel = (phys.vel[order] if flip else phys.vel) * s
        body = np.degrees(phys.body[order] if flip else phys.body) + (180.0 if flip else 0.0)
        self.body = wrap_deg(body)
        self.neck = np.degrees(phys.neck[order] if flip else phys.neck)
        self.stamina = take(phys.stamina)
        self.effort = take(phys.effort)
        self.recovery = take(phys.recovery)
        self.capacity = take(phys.capacity)
        self.type_id = take(phys.type_id)
        self.goalie = take(phys.goalie)
        self.kickable_area = take(phys.kickable_area)
        self.view_width = take(phys.view_width)
        self.ball_pos = phys.ball_pos * s
        self.ball_vel = phys.ball_vel * s
        self.score_ours, self.score_theirs = (score[1], score[0]) if flip else score
        if ball_catcher < 0:
            self.ball_catcher = -1
        else:
            self.ball_catcher = int(np.flatnonzero(order == ball_catcher)[0])
        self.cache: dict = {}  # free for the team's own per-cycle computations

    # The arrays as Python lists, made on first use (the same floats: `float(v.pos[k, 0]) ==
    # v.pos_list[k][0]`): reading one number from a list is ~10x cheaper than from an array, and the
    # agents read a few hundred per cycle. Like the arrays, they are the cycle's state: not to be
    # changed.
    @_once
    def pos_list(self) -> list[list[float]]:
        return self.pos.tolist()

    @_once
    def vel_list(self) -> list[list[float]]:
        return self.vel.tolist()

    @_once
    def body_list(self) -> list[float]:
        return self.body.tolist()

    @_once
    def stamina_list(self) -> list[float]:
        return self.stamina.tolist()

    @_once
    def effort_list(self) -> list[float]:
        return self.effort.tolist()

    @_once
    def type_list(self) -> list[int]:
        return self.type_id.tolist()

    @_once
    def ball_tuple(self) -> tuple[float, float, float, float]:
        """(x, y, vx, vy) of the ball as floats."""
        return tuple(self.ball_pos.tolist() + self.ball_vel.tolist())

    # The play mode's parts, worked out once per view (the 11 agents each ask several times a cycle).
    @_once
    def mode_side(self) -> str | None:
        """'our' / 'their' for the play mode's beneficiary, None for a mode without a side."""
        letter = side_letter(self.playmode)
        if letter is None:
            return None
        return "our" if letter == self.side else "their"

    @_once
    def mode_base(self) -> str:
        """The play mode without its side: 'kick_off', 'kick_in', 'goal', 'play_on', ..."""
        pm = self.playmode
        return pm[:-2] if pm.endswith(("_l", "_r")) else pm


class WorldModel:
    """What agent `index` (0..10, unum index + 1) of a team sees in one cycle."""

    __slots__ = ("view", "index", "_visible")

    def __init__(self, view: TeamView, index: int, view_cone: bool = False) -> None:
        self.view = view
        self.index = index
        self._visible: np.ndarray | None = None
        if view_cone:
            self._visible = self._cone()

    # ---- identity and game state
    @property
    def unum(self) -> int:
        return self.index + 1

    @property
    def our_side(self) -> str:
        return self.view.side

    @property
    def time(self) -> int:
        return self.view.time

    @property
    def stoppage(self) -> int:
        return self.view.stoppage

    @property
    def playmode(self) -> str:
        return self.view.playmode

    @property
    def mode_side(self) -> str | None:
        """'our' / 'their' for the play mode's beneficiary, None for a mode without a side."""
        return self.view.mode_side

    @property
    def mode_base(self) -> str:
        """The play mode without its side: 'kick_off', 'kick_in', 'goal', 'play_on', ..."""
        return self.view.mode_base

    @property
    def score(self) -> tuple[int, int]:
        return self.view.score_ours, self.view.score_theirs

    @property
    def params(self) -> ServerParams:
        return self.view.sp

    @property
    def my_type(self) -> PlayerType:
        v = self.view
        return v.player_types[v.type_list[self.index]]

    # ---- positions
    @property
    def me(self) -> PlayerState:
        return self.player(self.index)

    @property
    def ball(self) -> tuple[float, float, float, float]:
        """(x, y, vx, vy) of the ball; NaN when filtered out by the view cone."""
        if self._visible is not None and not self._ball_visible():
            return (math.nan,) * 4
        return self.view.ball_tuple

    def player(self, k: int) -> PlayerState:
        """Player k of 22 (0..10 ours, 11..21 theirs); NaN position when out of the view cone."""
        v = self.view
        if self._visible is not None and not self._visible[k]:
            nan = math.nan
            return PlayerState(unum=UNUMS[k], teammate=FIRST_TEAM[k], goalie=bool(v.goalie[k]),
                               type_id=int(v.type_id[k]), x=nan, y=nan, vx=nan, vy=nan, body=nan, neck=nan,
                               stamina=nan, effort=nan, recovery=nan, capacity=nan)
        return PlayerState(unum=UNUMS[k], teammate=FIRST_TEAM[k], goalie=bool(v.goalie[k]), type_id=int(v.type_id[k]),
                           x=float(v.pos[k, 0]), y=float(v.pos[k, 1]), vx=float(v.vel[k, 0]),
                           vy=float(v.vel[k, 1]), body=float(v.body[k]), neck=float(v.neck[k]),
                           stamina=float(v.stamina[k]), effort=float(v.effort[k]),
                           recovery=float(v.recovery[k]), capacity=float(v.capacity[k]))

    @property
    def teammates(self) -> list[PlayerState]:
        return [self.player(k) for k in range(11) if k != self.index]

    @property
    def opponents(self) -> list[PlayerState]:
        return [self.player(k) for k in range(11, 22)]

    @property
    def visible(self) -> np.ndarray:
        """Which of the 22 players this agent sees (all, without the view-cone filter)."""
        return np.ones(22, dtype=bool) if self._visible is None else self._visible.copy()

    @property
    def kickable(self) -> bool:
        v = self.view
        d = v.ball_pos - v.pos[self.index]
        return float(d @ d) <= float(v.kickable_area[self.index]) ** 2

    @property
    def ball_caught_by_me(self) -> bool:
        return self.view.ball_catcher == self.index

    def _cone(self) -> np.ndarray:
        v = self.view
        me = v.pos[self.index]
        rel = v.pos - me
        dist = np.hypot(rel[:, 0], rel[:, 1])
        face = v.body[self.index] + v.neck[self.index]
        ang = wrap_deg(np.degrees(np.arctan2(rel[:, 1], rel[:, 0])) - face)
        seen = (np.abs(ang) <= v.view_width[self.index] * 0.5) | (dist <= float(v.sp.visible_distance))
        seen[self.index] = True
        return seen

    def _ball_visible(self) -> bool:
        v = self.view
        rel = v.ball_pos - v.pos[self.index]
        face = v.body[self.index] + v.neck[self.index]
        ang = wrap_deg(math.degrees(math.atan2(rel[1], rel[0])) - face)
        return abs(ang) <= v.view_width[self.index] * 0.5 or math.hypot(*rel) <= float(v.sp.visible_distance)


class Commands:
    """The server's player commands, for one agent in one cycle (executed after `act` returns)."""

    __slots__ = ("queue",)

    def __init__(self) -> None:
        self.queue: list[tuple[str, tuple] | str] = []

    def dash(self, power: float, direction: float = 0.0) -> None:
        self.queue.append(("dash", (power, direction) if direction else (power,)))

    def turn(self, moment: float) -> None:
        self.queue.append(("turn", (moment,)))

    def kick(self, power: float, direction: float) -> None:
        self.queue.append(("kick", (power, direction)))

    def turn_neck(self, moment: float) -> None:
        self.queue.append(("turn_neck", (moment,)))

    def catch(self, direction: float) -> None:
        self.queue.append(("catch", (direction,)))

    def move(self, x: float, y: float) -> None:
        self.queue.append(("move", (x, y)))

    def tackle(self, angle: float, foul: bool = False) -> None:
        """`(tackle angle)`; `foul=True` sends the intentional foul `(tackle angle on)`."""
        if foul:
            self.queue.append(f"(tackle {float(angle):.6g} on)")
        else:
            self.queue.append(("tackle", (angle,)))

    def change_view(self, width: str) -> None:
        self.queue.append(("change_view", (width,)))

    def say(self, text: str) -> None:
        self.queue.append(("say", (f'"{text}"',)))

    def send(self, text: str) -> None:
        """Raw server syntax, one or several commands: `"(dash 100)(turn_neck 30)"`."""
        self.queue.append(text)
