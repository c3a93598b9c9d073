"""What happened in a game, from its .rcg and .rcl: possession, shots, passes, commands per side.

Definitions (all on `play_on` cycles unless said otherwise):

* possession: cycles in which a player of the side has the ball within his kickable area (his
  type's `player_size + kickable_margin` plus `ball_size`); when players of both sides do, the
  nearer one's side. `possession_share` = ours / (ours + theirs).
* near_ball: cycles in which a player of the side is within 3 m of the ball (contesting it).
* kicks: a player's kick counter (the show's `(c ...)`) went up between two shows.
* shots: kicks after which the ball, left to roll with `ball_decay` from the next show, crosses the
  attacked goal line between the posts plus 1 m (left attacks +x).
* passes completed: the ball went from one player's reach to a team-mate's (a different player),
  with nobody else touching it in between; `turnovers`: it went from ours to theirs.
* body commands (from the .rcl): the first of `dash turn kick catch move tackle` a player sends in a
  step (a run of .rcl lines with one (time, stoppage) label: rcssserver's half time can repeat a
  label); `turn_share` = turns / body commands in play_on steps; `max_body_per_step`
  the most body commands one player sent in one step (the server executes only the first), with
  the .rcl lines that made a step exceed one (`extra_body_examples`);
  `illegal` the command groups the server would reject (`commands.parse_command`) or whose
  arguments it would bound (out of range), with examples.

Written by hand: these read our own data model of the logs (`logs.rcg`, `logs.rcl`).
"""

from __future__ import annotations

import bisect
import math
from collections import Counter
from dataclasses import asdict, dataclass, field
from pathlib import Path

from soccerdecide.soccer2d.server.commands import BODY_COMMANDS, command_name, parse_command, split_message
from soccerdecide.soccer2d.server.logs.rcg import RcgLog, read_rcg
from soccerdecide.soccer2d.server.logs.rcl import RclLog, read_rcl

GOAL_HALF_WIDTH = 7.01
SHOT_MARGIN = 1.0
NEAR_BALL = 3.0
# argument bounds of rcssserver 19's defaults (server_param), checked when the log does not say
_BOUNDS = {"dash": [("min_dash_power", "max_dash_power"), ("min_dash_angle", "max_dash_angle")],
           "turn": [("minmoment", "maxmoment")], "turn_neck": [("minneckmoment", "maxneckmoment")],
           "kick": [("minpower", "maxpower"), ("minmoment", "maxmoment")],
           "catch": [("min_catch_angle", "max_catch_angle")], "tackle": [("minmoment", "maxmoment")]}
_ALWAYS_LEGAL = ("(init ", "(reconnect ", "(bye")


@dataclass
class SideStats:
    team: str
    possession: int = 0
    near_ball: int = 0  # play_on cycles with a player of the side within NEAR_BALL m of the ball
    kicks: int = 0
    shots: int = 0
    passes: int = 0
    turnovers: int = 0
    body_commands: Counter = field(default_factory=Counter)  # play_on steps
    body_commands_all: Counter = field(default_factory=Counter)
    max_body_per_step: int = 0
    extra_body_examples: list[str] = field(default_factory=list)  # steps with more than one (rcl lines)
    illegal: int = 0
    illegal_examples: list[str] = field(default_factory=list)
    players_in_rcl: int = 0

    @property
    def turn_share(self) -> float:
        n = sum(self.body_commands.values())
        return self.body_commands["turn"] / n if n else math.nan

    @property
    def dash_share(self) -> float:
        n = sum(self.body_commands.values())
        return self.body_commands["dash"] / n if n else math.nan

    def as_dict(self) -> dict:
        d = asdict(self)
        d["body_commands"] = dict(self.body_commands)
        d["body_commands_all"] = dict(self.body_commands_all)
        d["turn_share"] = self.turn_share
        d["dash_share"] = self.dash_share
        return d


@dataclass
class GameStats:
    left: SideStats
    right: SideStats
    score: tuple[int, int]
    cycles: int
    play_on_cycles: int

    def side(self, s: str) -> SideStats:
        return self.left if s == "l" else self.right

    @property
    def possession_share(self) -> tuple[float, float]:
        n = self.left.possession + self.right.possession
        return (self.left.possession / n, self.right.possession / n) if n else (math.nan, math.nan)

    def as_dict(self) -> dict:
        return {"left": self.left.as_dict(), "right": self.right.as_dict(), "score": list(self.score),
                "cycles": self.cycles, "play_on_cycles": self.play_on_cycles,
                "possession_share": list(self.possession_share)}


def _kickable_areas(log: RcgLog) -> dict[int, float]:
    ball = float(log.server_param.get("ball_size", 0.085))
    out = {}
    for t in log.player_types:
        out[int(t.get("id", 0))] = float(t.get("player_size", 0.3)) + float(t.get("kickable_margin", 0.7)) + ball
    return out


def ball_holder(show, areas: dict[int, float]) -> tuple[str, int] | None:
    """(side, unum) of the player who has the ball in this show: the nearest one within his type's
    kickable area (`areas`: `_kickable_areas`), or None."""
    bx, by = show.ball[0], show.ball[1]
    near = [(d, p.side, p.unum) for p in show.players
            if (d := math.hypot(p.x - bx, p.y - by)) <= areas.get(p.type_id, 1.085)]
    return min(near)[1:] if near else None


def _crosses_goal(x: float, y: float, vx: float, vy: float, decay: float, goal_x: float) -> bool:
    """Does a ball at (x, y) with velocity (vx, vy) reach the line x = goal_x between the posts + margin?"""
    if (goal_x - x) * vx <= 0.0 or abs(vx) < 1e-9:
        return False
    reach = abs(vx) / (1.0 - decay)  # total distance along x before it stops
    dx = abs(goal_x - x)
    if dx > reach:
        return False
    # cycles k with vx (1 - decay^k) / (1 - decay) = dx; the y reached then
    frac = dx / reach
    y_at = y + vy / (1.0 - decay) * frac
    return abs(y_at) <= GOAL_HALF_WIDTH + SHOT_MARGIN


def game_stats(rcg: str | Path | RcgLog, rcl: str | Path | RclLog | None = None) -> GameStats:
    """The statistics of a game from its logs (see the module docstring)."""
    log = rcg if isinstance(rcg, RcgLog) else read_rcg(rcg)
    left_name, right_name = log.team_names
    left, right = SideStats(left_name), SideStats(right_name)
    sides = {"l": left, "r": right}
    areas = _kickable_areas(log)
    decay = float(log.server_param.get("ball_decay", 0.94))
    prev_counts: dict[tuple[str, int], int] = {}
    last_holder: tuple[str, int] | None = None
    play_on = 0
    for show in log.shows:
        on = show.playmode == "play_on"
        bx, by = show.ball[0], show.ball[1]
        kicked: list[tuple[str, int]] = []
        close = {"l": False, "r": False}
        for p in show.players:
            key = (p.side, p.unum)
            if p.counts:
                c = p.counts[0]
                if key in prev_counts and c > prev_counts[key]:
                    kicked.append(key)
                prev_counts[key] = c
            if math.hypot(p.x - bx, p.y - by) <= NEAR_BALL:
                close[p.side] = True
        if not on:
            last_holder = None
            continue
        play_on += 1
        for side in sides:
            sides[side].near_ball += close[side]
        for side, _unum in kicked:
            sides[side].kicks += 1
            goal_x = 52.5 if side == "l" else -52.5
            if _crosses_goal(bx, by, show.ball[2], show.ball[3], decay, goal_x):
                sides[side].shots += 1
        holder = ball_holder(show, areas)
        if holder is not None:
            side = holder[0]
            sides[side].possession += 1
            if last_holder is not None and holder != last_holder:
                if holder[0] == last_holder[0]:
                    sides[side].passes += 1
                else:
                    sides[last_holder[0]].turnovers += 1
            last_holder = holder
    cycles = max((s.time for s in log.shows), default=0)
    stats = GameStats(left, right, log.final_score, cycles, play_on)
    if rcl is not None:
        _command_stats(rcl if isinstance(rcl, RclLog) else read_rcl(rcl), log, sides)
    return stats


def _bounds(log: RcgLog) -> dict[str, list[tuple[float, float]]]:
    sp = log.server_param
    defaults = {"min_dash_power": -100, "max_dash_power": 100, "min_dash_angle": -180, "max_dash_angle": 180,
                "minmoment": -180, "maxmoment": 180, "minneckmoment": -180, "maxneckmoment": 180,
                "minpower": -100, "maxpower": 100, "min_catch_angle": -180, "max_catch_angle": 180}
    return {name: [(float(sp.get(lo, defaults[lo])), float(sp.get(hi, defaults[hi]))) for lo, hi in pairs]
            for name, pairs in _BOUNDS.items()}


def illegal_groups(text: str, bounds: dict[str, list[tuple[float, float]]]) -> list[str]:
    """The command groups of one message the server would reject or bound; [] when all are fine."""
    if text.startswith(_ALWAYS_LEGAL):
        return []
    groups = split_message(text)
    if not groups:
        return [text[:80]]
    bad = []
    for g in groups:
        parsed = parse_command(g)
        if parsed is None:
            bad.append(g[:80])
            continue
        name, args = parsed
        for value, (lo, hi) in zip(args, bounds.get(name, ()), strict=False):
            if not (math.isfinite(value) and lo <= value <= hi):
                bad.append(g[:80])
                break
    return bad


def _command_stats(rcl: RclLog, log: RcgLog, sides: dict[str, SideStats]) -> None:
    by_team = {s.team: s for s in sides.values()}
    bounds = _bounds(log)
    mode_times = [t for t, _ in log.playmodes]
    mode_names = [m for _, m in log.playmodes]
    step_body: Counter = Counter()
    first_body: dict[tuple, str] = {}
    players: dict[str, set[int]] = {name: set() for name in by_team}
    # a step is a run of lines with one (time, stoppage) label: the label alone is not unique, since at
    # half time rcssserver sets the clock back (`callHalfTime`: a kick-off that ends a goal's stoppage at
    # 149 gives step 150,0, the next step 151,0 is set back to 150,0), with its referee lines between
    step, label = 0, None
    for e in rcl:
        if (e.time, e.stoppage) != label:
            step, label = step + 1, (e.time, e.stoppage)
        if e.kind != "player" or e.team not in by_team:
            continue
        st = by_team[e.team]
        players[e.team].add(int(e.unum or 0))
        for g in illegal_groups(e.text, bounds):
            st.illegal += 1
            if len(st.illegal_examples) < 10:
                st.illegal_examples.append(f"{e.time},{e.stoppage} {e.team}_{e.unum}: {g}")
        groups = split_message(e.text) or []
        key = (step, e.time, e.stoppage, e.team, e.unum)
        for g in groups:
            name = command_name(g)
            if name in BODY_COMMANDS:
                step_body[key] += 1
                first_body.setdefault(key, name)
                if step_body[key] > 1 and len(st.extra_body_examples) < 10:
                    st.extra_body_examples.append(f"{e.time},{e.stoppage} {e.team}_{e.unum}: {e.text[:120]}")
    for (_step, t, s, team, _unum), name in first_body.items():
        st = by_team[team]
        st.body_commands_all[name] += 1
        k = bisect.bisect_right(mode_times, t) - 1
        mode = mode_names[k] if k >= 0 else "before_kick_off"
        # a command received during cycle t acts in the step to t + 1, under the mode in force at t
        if mode == "play_on" and s == 0 and t > 0:
            st.body_commands[name] += 1
    for (_, _, _, team, _), n in step_body.items():
        st = by_team[team]
        st.max_body_per_step = max(st.max_body_per_step, n)
    for name, units in players.items():
        by_team[name].players_in_rcl = len(units)
