"""Labelling by what the player actually did next (issue 11, way (c)): learn from a real team's games.

For every situation (a player who can kick the ball in a frame) the labeller looks at his commands
in that frame (from the .rcl: kick with its power and direction, tackle, turn, dash, catch; without
an .rcl, from the command counters of the .rcg) and follows the ball over the next frames until
something decides where it went: the next player who can kick it (a team-mate = receiver, the
kicker himself = he kept it, an opponent = lost), a play-mode change (goal, ball out over a touch or
goal line, a goalie catch, offside) or `HORIZON` cycles. That outcome, with the geometry at the
kick, is mapped to one of the 15 meta-level actions by numeric rules that mirror the actions'
definitions (`actions.DESCRIPTIONS`). Every threshold is a module constant; docs/observed.md lists
them with the measured agreement.

The ball's start velocity: with an .rcl, the velocity the player's kick asked for (the server's
kick model on his `(kick POWER DIR)`, without the kick noise and without what another player did to
the ball in the same cycle); without an .rcl, the velocity seen in the next frame.

A release kick (the ball leaves his kickable area), first rule that fits:

1. SHOOT: his team scores, or the ball leaves at shooting speed (>= SHOT_SPEED) on a line that
   crosses the opponent goal line between the posts (+ SHOT_WIDE) within its roll, and it is not
   aimed at the team-mate who got it.
2. Reached by a team-mate (or a team-mate called offside on it, or his goalie catching it) = a
   pass. CROSS: from a wing (|y| > LANE_Y, x >= CROSS_X) into the opponent penalty area.
   SWITCH_WING: to the far side (y changes side by > 5 m and by >= SWITCH_DY in all). THROUGH_PASS:
   received behind the opponents' defensive line (the last field opponent the kicker saw), at
   least THROUGH_SPACE farther along the kick than the receiver stood. LEADING_PASS: received at
   least LEAD_RUN farther along the kick than the receiver stood (he ran onto it). Else a direct
   pass: BACK_PASS (receiver stood behind, x < kicker - AHEAD_MARGIN), then by player types
   (`attributes.player_type_of`): DIRECT_PASS_ATTACK (to an attacker), DIRECT_PASS_BUILDUP
   (defender or goalie to a midfielder), FORWARD_PASS (otherwise). A full-speed kick from the own
   third that passes where the receiver stood at >= CLEAR_ARRIVAL m/cycle was no pass to him:
   CLEAR_BALL. A slow kick (<= DRIBBLE_SPEED) not aimed at him, after which the kicker ran after
   the ball, was a dribble that a team-mate picked up (rule 3).
3. Regained by the kicker himself: DRIBBLE, or OUTPLAY_OPPONENT if it was played past a close
   opponent (within OUTPLAY_RANGE of the kicker, within OUTPLAY_ANGLE of the kick's direction, and
   kicked hard enough to roll OUTPLAY_BEHIND beyond him and still arrive at OUTPLAY_END_SPEED).
4. Not reached by his team (an opponent, out of play, horizon): KICK_OUT if it went out over a touch
   line, at >= KICK_OUT_SPEED, heading to that line (within KICK_OUT_ANGLE of its normal), under
   pressure (an opponent within KICK_OUT_PRESSURE); a pass of the kinds above if it was aimed at a
   team-mate (he stood within the kick's CORRIDOR and the ball would pass him at a pass's speed,
   PASS_ARRIVAL); CLEAR_BALL for a full-speed kick (>= CLEAR_SPEED) ahead from the own third;
   THROUGH_PASS if a team-mate wins the race for a point of its path behind the defensive line
   before any opponent the kicker saw reaches the path (as `tactics.pass_race` judges it); DRIBBLE
   or OUTPLAY_OPPONENT for a slow kick (<= DRIBBLE_SPEED); else unclassified (skipped).

A kick in a cycle where another player also kicked or tackled the ball (contested, common in a
tussle) is judged by its intended velocity alone (rules 1 and 4 without an outcome); without an
.rcl it is skipped.

Cycles without a release (the ball stays with him): a turn from facing his own half toward the
opponent goal (by >= TURN_GAIN) with no opponent within TURN_FREE is TURN_TO_OPPONENT_GOAL.
Otherwise the cycle belongs to what the player is doing: the label of the next release kick or such
turn of the same possession within PREPARE_WINDOW cycles (a kick that prepares a shot or a pass, a
freeze before a turn). Every cycle of an action carries that action, because the team consults its
model every kickable cycle and must keep choosing it. With nothing decisive that soon: DRIBBLE if he
pushed the ball on along his body (>= TOUCH_SPEED faster than himself); the label of his own release
kick of the last PREPARE_WINDOW cycles if the ball is still on its way from it (he turns or dashes
after his dribble kick); HOLD_BALL if the ball stayed within reach.

Skipped (counted by reason in `ObservedStats`): a goalie's catch, a contested kick without an .rcl,
a possession that ends without his kick (the ball taken or rolling away), the log ending or the play
stopping (foul, half time) before the outcome, unclassifiable kicks.

Written by hand: reading intent from a game log's trajectories is specific to this game and its log
format; no library does it.
"""

from __future__ import annotations

import math
import time as _time
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from soccerdecide.angles import wrap_deg as _norm
from soccerdecide.soccer2d.labels.examples import Example
from soccerdecide.soccer2d.labels.replay import GOALIE_FLAG, Replay, Situation, parse_kick
from soccerdecide.soccer2d.server.physics import kick_effective_power
from soccerdecide.soccer2d.server.playmodes import side_letter
from soccerdecide.soccer2d.server.sides import side_of, unum_of
from soccerdecide.soccer2d.team.actions import Action
from soccerdecide.soccer2d.team.attributes import player_type_of
from soccerdecide.soccer2d.team.regions import HALF_LENGTH, HALF_WIDTH, LANE_Y, PENALTY_X, PENALTY_Y

LABELLER = "observed"
HORIZON = 50  # cycles the ball is followed after a kick
GOAL_HALF_WIDTH = 7.01
SHOT_SPEED = 2.0  # m/cycle right after the kick: a shot (full speed is ~2.7)
SHOT_WIDE = 2.0  # m outside a post that still counts as aimed at the goal
CROSS_X = 30.0  # m: a cross comes from a wing this close to the goal line (own frame)
SWITCH_DY = 15.0  # m of y a switch of wings covers
LEAD_RUN = 4.0  # m farther along the kick than the receiver stood: he ran onto a leading pass
THROUGH_SPACE = 3.0  # m: the same for a through pass (received behind the defensive line)
THROUGH_REACH = 45.0  # m: how far along its path a through pass not received is judged
RACE_SPEED, RACE_REACH = 1.0, 1.0  # m/cycle, m: a player racing for the ball (tactics.OPPONENT_SPEED, _REACH)
AHEAD_MARGIN = 2.0  # m in x: behind / ahead (as tactics.AHEAD_MARGIN)
CLEAR_SPEED = 2.2  # m/cycle: a kick this fast, not at the goal nor at a team-mate, is a clearance
CLEAR_ARRIVAL = 1.6  # m/cycle: a ball this fast where the receiver stood was not passed to him
KICK_OUT_SPEED = 1.6  # m/cycle: a deliberate kick out
KICK_OUT_ANGLE = 55.0  # deg: the ball heads to the touch line within this of its normal
KICK_OUT_PRESSURE = 6.0  # m: "under pressure", an opponent this close (tactics.OPPONENT_CLOSE)
CLEAR_X = -17.5  # m (own frame): a clearance is kicked from behind this line (the own third)
DRIBBLE_SPEED = 1.6  # m/cycle: a kick this slow that nobody of his team reached is a dribble
OUTPLAY_RANGE = 8.0  # m (as actions.OUTPLAY_RANGE)
OUTPLAY_ANGLE = 45.0  # deg between the kick and the direction to the opponent it is played past
OUTPLAY_BEHIND = 5.0  # m beyond him the ball is played (as actions.outplay_opponent's target)
OUTPLAY_END_SPEED = 0.5  # m/cycle (as actions.outplay_opponent): where an unreceived one was meant to go
CORRIDOR = (2.5, 0.15)  # aimed at a team-mate: within max(2.5 m, 15 % of the distance) of the line
PASS_ARRIVAL = (0.5, 1.8)  # m/cycle: speed a pass passes the receiver with
TURN_FREE = 6.0  # m: no opponent this close for a turn to the opponent goal (tactics.OPPONENT_CLOSE)
TURN_GAIN = 20.0  # deg the turn must bring the body toward the opponent goal
PREPARE_WINDOW = 3  # cycles: a keeping cycle belongs to a release or turn this soon after it
TOUCH_SPEED = 0.3  # m/cycle the ball moves faster than the player along his body after a dribble touch
TOUCH_ANGLE = 30.0  # deg between the ball's direction and the body for a dribble touch
TACKLE_DIST = 2.0  # m: the server's tackle_dist (a tackle farther from the ball does nothing)

# command counters of a show, `(c kick dash turn catch move turn_neck change_view say tackle ...)`
COUNTERS = {0: "kick", 1: "dash", 2: "turn", 3: "catch", 8: "tackle"}
OUT_MODES = ("kick_in_", "corner_kick_", "goal_kick_")


@dataclass(frozen=True, slots=True)
class Outcome:
    """Where the ball went after a kick: decided at frame `end`."""

    kind: str  # touch kept mate opponent catch offside goal out stopped end horizon
    end: int
    side: str | None = None  # who got it, who scored, who was offside, who takes the throw-in
    unum: int | None = None
    detail: str = ""  # 'out': 'touch' or 'goal_line'; 'stopped': the play mode


@dataclass(frozen=True, slots=True)
class Verdict:
    """The label of one cycle, or None with the reason; `why` names the rule that decided."""

    action: Action | None
    why: str


@dataclass
class ObservedStats:
    """What `label_observed` did: labels, skipped situations by reason, and every kick of the log."""

    situations: int = 0
    labels: Counter = field(default_factory=Counter)
    skipped: Counter = field(default_factory=Counter)
    outcomes: Counter = field(default_factory=Counter)  # per kick of a labelled player: where the ball went
    kicks: Counter = field(default_factory=Counter)  # every kick / tackle of the log: what became of it
    seconds: float = 0.0

    def merge(self, other: ObservedStats) -> None:
        self.situations += other.situations
        for mine, theirs in ((self.labels, other.labels), (self.skipped, other.skipped),
                             (self.outcomes, other.outcomes), (self.kicks, other.kicks)):
            mine.update(theirs)
        self.seconds += other.seconds

    def lines(self) -> list[str]:
        """A short printable summary."""
        n_lab = sum(self.labels.values())
        out = [f"observed: {self.situations} situations, {n_lab} labelled, {sum(self.skipped.values())} skipped "
               f"({self.seconds:.2f} s)"]
        if self.skipped:
            out.append("  skipped: " + ", ".join(f"{k} {v}" for k, v in self.skipped.most_common()))
        if self.kicks:
            out.append(f"  {sum(self.kicks.values())} kicks/tackles in the log: "
                       + ", ".join(f"{k} {v}" for k, v in self.kicks.most_common()))
        if self.outcomes:
            out.append("  where the ball went after the situations' kicks: "
                       + ", ".join(f"{k} {v}" for k, v in self.outcomes.most_common()))
        return out


class _Game:
    """The replay as arrays (ball, 22 players per frame, kickable masks, commands) for fast following."""

    def __init__(self, replay: Replay) -> None:
        self.replay = replay
        frames = replay.frames
        n = self.n = len(frames)
        sp = replay.log.server_param
        self.decay = float(sp.get("ball_decay", 0.94))
        self.accel_max = float(sp.get("ball_accel_max", 2.7))
        self.speed_max = float(sp.get("ball_speed_max", 3.0))
        self.ball = np.array([f.ball for f in frames], dtype=float).reshape(n, 4)
        self.pos = np.full((n, 22, 2), np.nan)
        self.vel = np.zeros((n, 22, 2))
        self.body = np.zeros((n, 22))
        self.type_id = np.zeros((n, 22), dtype=int)
        self.goalie = np.zeros((n, 22), dtype=bool)
        ka = np.zeros((n, 22))
        for i, show in enumerate(frames):
            for p in show.players:
                if not p.state:
                    continue
                k = self.index(p.side, p.unum)
                self.pos[i, k] = (p.x, p.y)
                self.vel[i, k] = (p.vx, p.vy)
                self.body[i, k] = p.body
                self.type_id[i, k] = p.type_id
                self.goalie[i, k] = bool(p.state & GOALIE_FLAG)
                ka[i, k] = replay.kickable_area(p.type_id)
        self.ka = ka
        d = np.hypot(self.pos[..., 0] - self.ball[:, None, 0], self.pos[..., 1] - self.ball[:, None, 1])
        self.dist = np.where(np.isfinite(d), d, np.inf)
        self.kickable = self.dist <= ka
        self.playmode = [f.playmode for f in frames]
        self.time = [f.time for f in frames]
        self.kick_args: dict[tuple[int, int], tuple[float, float]] = {}
        self.commands = self._commands_from_rcl() if replay.rcl is not None else self._commands_from_counters()
        # a command log cut off before the game log ends (a crash mid-write, a partial copy) says nothing
        # about the later cycles: judging them would read "no command" as "did not kick"
        self.rcl_end = max((e.time for e in replay.rcl), default=-1) if replay.rcl is not None else None
        self.ball_commands: dict[int, list[int]] = {}
        for (f, k), names in sorted(self.commands.items()):
            # only commands that can move the ball count (a kick out of reach does nothing)
            if ("kick" in names and self.kickable[f, k]) or ("tackle" in names and self.dist[f, k] <= TACKLE_DIST):
                self.ball_commands.setdefault(f, []).append(k)
        types = {int(t["id"]): t for t in replay.log.player_types if "id" in t}
        self._kpr = {i: float(t.get("kick_power_rate", sp.get("kick_power_rate", 0.027))) for i, t in types.items()}
        self._margin = {i: float(t.get("kickable_margin", sp.get("kickable_margin", 0.7))) for i, t in types.items()}
        self._size = {i: float(t.get("player_size", sp.get("player_size", 0.3))) for i, t in types.items()}

    @staticmethod
    def index(side: str, unum: int) -> int:
        return unum - 1 + (0 if side == "l" else 11)

    @staticmethod
    def who(k: int) -> tuple[str, int]:
        return side_of(k).char, unum_of(k)

    def touched(self, f: int, k: int) -> bool:
        """Did player k send a kick or tackle in frame f that can move the ball?"""
        return k in self.ball_commands.get(f, ())

    def contested(self, f: int) -> bool:
        return len(self.ball_commands.get(f, ())) > 1

    def _commands_from_rcl(self) -> dict[tuple[int, int], set[str]]:
        r = self.replay
        sides = r.team_sides
        out: dict[tuple[int, int], set[str]] = {}
        for e in r.rcl or ():
            if e.kind != "player" or e.team not in sides or not e.unum:
                continue
            f = r.frame_at(e.time, e.stoppage)
            if f is None:
                continue
            names = {grp[1:].split(maxsplit=1)[0].rstrip(")") for grp in e.commands if len(grp) > 2}
            names &= {"kick", "tackle", "turn", "dash", "catch"}
            if not names:
                continue
            k = self.index(sides[e.team], e.unum)
            out.setdefault((f, k), set()).update(names)
            args = parse_kick(e.text) if "kick" in names else None
            if args is not None and (f, k) not in self.kick_args:  # the server executes the first kick
                self.kick_args[(f, k)] = args
        return out

    def _commands_from_counters(self) -> dict[tuple[int, int], set[str]]:
        out: dict[tuple[int, int], set[str]] = {}
        prev: dict[int, tuple[int, ...]] = {}
        for i, show in enumerate(self.replay.frames):
            for p in show.players:
                if not p.counts:
                    continue
                k = self.index(p.side, p.unum)
                before = prev.get(k)
                if before is not None and i > 0:
                    names = {name for c, name in COUNTERS.items()
                             if c < len(p.counts) and c < len(before) and p.counts[c] > before[c]}
                    if names:
                        out[(i - 1, k)] = names
                prev[k] = p.counts
        return out

    def ball_start(self, f: int, k: int) -> tuple[float, float]:
        """Global ball velocity right after player k's kick in frame f (intended if the rcl tells)."""
        args = self.kick_args.get((f, k))
        if args is None:
            if f + 1 < self.n:
                d = self.ball[f + 1, :2] - self.ball[f, :2]
                return float(d[0]), float(d[1])
            return 0.0, 0.0
        power, direction = args
        t = int(self.type_id[f, k])
        rx, ry = self.ball[f, :2] - self.pos[f, k]
        body = math.radians(self.body[f, k])
        dir_diff = abs(math.radians(_norm(math.degrees(math.atan2(ry, rx) - body))))
        dist_ball = math.hypot(rx, ry) - self._size.get(t, 0.3) - self.replay.ball_size
        power = max(-100.0, min(100.0, power))
        eff = kick_effective_power(power, dir_diff, max(dist_ball, 0.0), self._kpr.get(t, 0.027),
                                   self._margin.get(t, 0.7))
        th = body + math.radians(max(-180.0, min(180.0, direction)))
        ax, ay = eff * math.cos(th), eff * math.sin(th)
        a = math.hypot(ax, ay)
        if a > self.accel_max:
            ax, ay = ax * self.accel_max / a, ay * self.accel_max / a
        vx, vy = self.ball[f, 2] + ax, self.ball[f, 3] + ay
        s = math.hypot(vx, vy)
        if s > self.speed_max:
            vx, vy = vx * self.speed_max / s, vy * self.speed_max / s
        return vx, vy

    def player_step(self, f: int, k: int) -> np.ndarray:
        """How far player k moved from frame f to the next (his velocity in that step)."""
        if f + 1 < self.n and np.isfinite(self.pos[f + 1, k]).all():
            return self.pos[f + 1, k] - self.pos[f, k]
        return self.vel[f, k]

    @staticmethod
    def own(side: str, xy: np.ndarray) -> np.ndarray:
        """Global positions (or velocities) in the frame of `side` (attacking +x)."""
        return xy if side == "l" else -xy


class ObservedLabeller:
    """Labels the cycles of one replay; outcomes and verdicts are cached per (frame, player)."""

    def __init__(self, replay: Replay) -> None:
        self.g = _Game(replay)
        self._outcomes: dict[tuple[int, int], Outcome] = {}
        self._verdicts: dict[tuple[int, int], Verdict] = {}
        self._touch: dict[tuple[int, int], Verdict | None] = {}

    # ------------------------------------------------------------------ following the ball

    def follow(self, f: int, k: int) -> Outcome:
        """Where the ball went after player k's kick (or tackle) in frame f."""
        key = (f, k)
        if key not in self._outcomes:
            self._outcomes[key] = self._follow(f, k)
        return self._outcomes[key]

    def _follow(self, f: int, k: int) -> Outcome:
        g = self.g
        side = side_of(k).char
        left_reach = False
        mode0 = g.playmode[f]
        last = min(f + HORIZON, g.n - 1)
        for t in range(f + 1, last + 1):
            mode = g.playmode[t]
            if mode != mode0 and mode != "play_on":
                return self._mode_outcome(t, mode)
            if g.time[t] > g.time[t - 1] + 1:
                return Outcome("end", t, detail="gap in the log")
            bx, by = g.ball[t, 0], g.ball[t, 1]
            if abs(by) > HALF_WIDTH or (abs(bx) > HALF_LENGTH and abs(by) >= GOAL_HALF_WIDTH):
                return Outcome("out", t, None, None, "touch" if abs(by) > HALF_WIDTH else "goal_line")
            mine = bool(g.kickable[t, k])
            others = [int(j) for j in np.flatnonzero(g.kickable[t]) if j != k]
            if mine and not left_reach:
                if g.touched(t, k) or others:
                    return Outcome("touch", t, *g.who(k))  # still his (perhaps with another player close)
                continue
            if not mine:
                left_reach = True
                if not others:
                    continue
                j = min(others, key=lambda j: g.dist[t, j])
                js, ju = g.who(j)
                return Outcome("mate" if js == side else "opponent", t, js, ju)
            return Outcome("kept", t, *g.who(k))  # his again after it left him (others close or not)
        if f + HORIZON >= g.n:
            return Outcome("end", g.n - 1, detail="log ends")
        return Outcome("horizon", last)

    def _mode_outcome(self, t: int, mode: str) -> Outcome:
        g = self.g
        s = side_letter(mode)
        if mode in ("goal_l", "goal_r"):
            return Outcome("goal", t, s)
        if mode.startswith(OUT_MODES):
            return Outcome("out", t, s, None, "touch" if mode.startswith("kick_in_") else "goal_line")
        if mode.startswith("offside_") and s is not None:
            j = self._nearest_index(t, s)
            return Outcome("offside", t, s, None if j is None else g.who(j)[1])
        if mode.startswith(("free_kick_", "indirect_free_kick_")) and s is not None:
            j = self._nearest_index(t, s)
            if j is not None and g.goalie[t, j] and g.dist[t, j] < 2.0:
                return Outcome("catch", t, s, g.who(j)[1])
        return Outcome("stopped", t, s, None, mode)

    def _nearest_index(self, t: int, side: str) -> int | None:
        ks = range(0, 11) if side == "l" else range(11, 22)
        best = min(ks, key=lambda j: self.g.dist[t, j])
        return best if math.isfinite(self.g.dist[t, best]) else None

    # ------------------------------------------------------------------ one cycle

    def verdict(self, f: int, side: str, unum: int) -> Verdict:
        """The label of player (side, unum) in frame f, or why there is none."""
        k = self.g.index(side, unum)
        key = (f, k)
        if key not in self._verdicts:
            self._verdicts[key] = self._verdict(f, k)
        return self._verdicts[key]

    def _verdict(self, f: int, k: int) -> Verdict:
        g = self.g
        if g.rcl_end is not None and g.time[f] > g.rcl_end:
            return Verdict(None, "after the end of the .rcl (cut off?)")
        cmds = g.commands.get((f, k), set())
        if "catch" in cmds:
            return Verdict(None, "goalie catch")
        v = self.decisive(f, k)
        if v is not None:
            return v
        if g.touched(f, k) and g.contested(f) and (f, k) not in g.kick_args:
            return Verdict(None, "contested kick without rcl")
        return self.keeping(f, k)

    def decisive(self, f: int, k: int) -> Verdict | None:
        """A release kick's or a turn-to-goal's verdict; None for a cycle that keeps the ball."""
        g = self.g
        key = (f, k)
        if key in self._touch:
            return self._touch[key]
        v: Verdict | None = None
        if g.touched(f, k):
            if g.contested(f):
                if (f, k) in g.kick_args and not self._stays(f, k):
                    v = self.release_verdict(f, k, None)
            else:
                out = self.follow(f, k)
                if out.kind != "touch":
                    v = self.release_verdict(f, k, out)
        elif "turn" in g.commands.get((f, k), ()) and self.turn_to_goal(f, k):
            v = Verdict(Action.TURN_TO_OPPONENT_GOAL, "turn toward the opponent goal")
        self._touch[key] = v
        return v

    def keeping(self, f: int, k: int) -> Verdict:
        """A cycle in which the ball stays with him: the action it is part of."""
        g = self.g
        pushed = g.touched(f, k) and self._pushed(f, k)
        for t in range(f + 1, min(f + 1 + PREPARE_WINDOW, g.n)):
            if not g.kickable[t, k] or g.playmode[t] != g.playmode[f]:
                break
            v = self.decisive(t, k)
            if v is not None:
                return Verdict(v.action, "before: " + v.why)
            pushed = pushed or (g.touched(t, k) and self._pushed(t, k))
        if pushed:
            return Verdict(Action.DRIBBLE, "pushing the ball on")
        for t in range(f - 1, max(f - 1 - PREPARE_WINDOW, -1), -1):
            if g.playmode[t] != g.playmode[f] or any(j != k for j in g.ball_commands.get(t, ())):
                break
            if g.touched(t, k):
                v = self.decisive(t, k)
                if v is not None and v.action is not None:
                    return Verdict(v.action, "after: " + v.why)
                break
        if f + 1 < g.n and g.kickable[f + 1, k]:
            return Verdict(Action.HOLD_BALL, "kept the ball within reach")
        return Verdict(None, "lost the ball without a kick")

    def _stays(self, f: int, k: int) -> bool:
        """Would the ball stay within his reach after his kick alone (his step as observed)?"""
        g = self.g
        vx, vy = g.ball_start(f, k)
        nb = g.ball[f, :2] + (vx, vy)
        nme = g.pos[f, k] + g.player_step(f, k)
        return math.hypot(*(nb - nme)) <= g.ka[f, k]

    def _pushed(self, f: int, k: int) -> bool:
        """A dribble touch: the ball moves on along his body faster than he does."""
        g = self.g
        vx, vy = g.ball_start(f, k)
        if math.hypot(vx, vy) < 1e-6:
            return False
        step = g.player_step(f, k)
        b = math.radians(g.body[f, k])
        ux, uy = math.cos(b), math.sin(b)
        rel = (vx - step[0]) * ux + (vy - step[1]) * uy
        off = abs(_norm(math.degrees(math.atan2(vy, vx)) - g.body[f, k]))
        return rel >= TOUCH_SPEED and off <= TOUCH_ANGLE

    def turn_to_goal(self, f: int, k: int) -> bool:
        """A turn from facing the own half toward the opponent goal, with no opponent close."""
        g = self.g
        if f + 1 >= g.n:
            return False
        side = side_of(k).char
        me = g.own(side, g.pos[f, k])
        flip = 0.0 if side == "l" else 180.0
        b0, b1 = g.body[f, k] + flip, g.body[f + 1, k] + flip
        goal = math.degrees(math.atan2(-me[1], HALF_LENGTH - me[0]))
        own_goal = math.degrees(math.atan2(-me[1], -HALF_LENGTH - me[0]))
        faced_own = abs(_norm(own_goal - b0)) < 90.0
        gain = abs(_norm(goal - b0)) - abs(_norm(goal - b1))
        opp = slice(11, 22) if side == "l" else slice(0, 11)
        d_opp = np.hypot(*(g.pos[f, opp] - g.pos[f, k]).T)
        free = not bool((d_opp[np.isfinite(d_opp)] <= TURN_FREE).any())
        return faced_own and gain >= TURN_GAIN and free

    # ------------------------------------------------------------------ a release kick

    def release_verdict(self, f: int, k: int, out: Outcome | None) -> Verdict:
        """The action of a kick that let the ball go; `out` None = judge the intent only (contested)."""
        g = self.g
        side = side_of(k).char
        if out is not None and out.kind == "end":
            return Verdict(None, "log ends before the outcome")
        if out is not None and out.kind == "stopped":
            return Verdict(None, f"play stopped ({out.detail})")
        geo = _KickGeometry.at(g, f, k)
        kind = "contested" if out is None else out.kind
        if out is not None and out.kind == "goal" and out.side == side:
            return Verdict(Action.SHOOT, "goal")
        aimed = geo.aimed_mate()
        if out is not None and out.kind in ("mate", "offside", "catch") and out.side == side \
                and out.unum is not None and g.index(side, out.unum) != k:
            j = g.index(side, out.unum)
            if geo.is_shot() and aimed != j:
                return Verdict(Action.SHOOT, "shot, a team-mate got the ball")
            received = tuple(float(v) for v in g.own(side, g.ball[out.end, :2]))
            if geo.speed >= CLEAR_SPEED and geo.kx < CLEAR_X and geo.arrival_speed(geo.mate_pos(j)) >= CLEAR_ARRIVAL:
                return Verdict(Action.CLEAR_BALL, "full-speed kick from the own third, a team-mate got it")
            if geo.speed <= DRIBBLE_SPEED and aimed != j and geo.kicker_chased(out.end):
                return geo.dribble_verdict("dribble, a team-mate got it")
            return geo.pass_verdict(j, received)
        if out is not None and out.kind == "kept":
            return geo.dribble_verdict("kept")
        # not reached by his team (or only the intent is known)
        if geo.is_shot():
            return Verdict(Action.SHOOT, f"shot ({kind})")
        if geo.speed >= KICK_OUT_SPEED and geo.heads_to_touch() and geo.pressed() and (
                (out is not None and out.kind == "out" and out.detail == "touch") or (out is None and geo.crosses_touch())):
            return Verdict(Action.KICK_OUT, f"kicked out over the touch line ({kind})")
        if aimed is not None:
            return geo.pass_verdict(aimed, None, prefix=f"pass aimed at a team-mate ({kind})")
        if geo.speed >= CLEAR_SPEED and abs(geo.direction) <= 90.0 and geo.kx < CLEAR_X:
            return Verdict(Action.CLEAR_BALL, f"full-speed kick ahead from the own third ({kind})")
        if geo.into_space_behind_line():
            return Verdict(Action.THROUGH_PASS, f"into the space behind the defensive line ({kind})")
        if geo.speed <= DRIBBLE_SPEED:
            return geo.dribble_verdict(f"dribble ({kind})")
        return Verdict(None, "unclassified kick")


@dataclass
class _KickGeometry:
    """A kick in the kicker's own frame: where he, the ball and everyone were, and the ball's start."""

    g: _Game
    f: int
    k: int
    side: str
    kx: float
    ky: float
    bx: float
    by: float
    vx: float
    vy: float
    mates: np.ndarray  # (11, 2) own frame, NaN = absent
    opps: np.ndarray
    opp_goalie: np.ndarray  # (11,) bool

    @classmethod
    def at(cls, g: _Game, f: int, k: int) -> _KickGeometry:
        side = side_of(k).char
        kx, ky = g.own(side, g.pos[f, k])
        bx, by = g.own(side, g.ball[f, :2])
        vx, vy = g.own(side, np.array(g.ball_start(f, k)))
        pos = g.own(side, g.pos[f])
        ours, theirs = (slice(0, 11), slice(11, 22)) if side == "l" else (slice(11, 22), slice(0, 11))
        return cls(g, f, k, side, float(kx), float(ky), float(bx), float(by), float(vx), float(vy),
                   pos[ours], pos[theirs], g.goalie[f, theirs])

    @property
    def unum(self) -> int:
        return unum_of(self.k)

    @property
    def speed(self) -> float:
        return math.hypot(self.vx, self.vy)

    @property
    def direction(self) -> float:
        return math.degrees(math.atan2(self.vy, self.vx))

    def mate_pos(self, j: int) -> np.ndarray:
        return self.mates[j % 11]

    def roll(self) -> float:
        """How far the ball rolls untouched (the decay's geometric series)."""
        return self.speed / (1.0 - self.g.decay)

    def along(self, p) -> tuple[float, float]:
        """(distance along the kick line, signed lateral offset) of point p from the ball."""
        if self.speed < 1e-9:
            return 0.0, math.inf
        ux, uy = self.vx / self.speed, self.vy / self.speed
        dx, dy = float(p[0]) - self.bx, float(p[1]) - self.by
        return dx * ux + dy * uy, -dx * uy + dy * ux

    def point_at(self, s: float) -> tuple[float, float]:
        ux, uy = self.vx / self.speed, self.vy / self.speed
        return self.bx + ux * s, self.by + uy * s

    def arrival_speed(self, p) -> float:
        """Ball speed when it passes the point of the line nearest to p (0 if it stops before)."""
        s, _ = self.along(p)
        return max(self.speed - s * (1.0 - self.g.decay), 0.0)

    def is_shot(self) -> bool:
        if self.speed < SHOT_SPEED or self.vx <= 0.0:
            return False
        dist = (HALF_LENGTH - self.bx) / (self.vx / self.speed)
        y = self.by + self.vy / self.vx * (HALF_LENGTH - self.bx)
        return abs(y) <= GOAL_HALF_WIDTH + SHOT_WIDE and dist <= self.roll()

    def heads_to_touch(self) -> bool:
        if abs(self.vy) < 1e-9:
            return False
        normal = 90.0 if self.vy > 0 else -90.0
        return abs(_norm(self.direction - normal)) <= KICK_OUT_ANGLE

    def pressed(self) -> bool:
        d = np.hypot(self.opps[:, 0] - self.kx, self.opps[:, 1] - self.ky)
        return bool((d[np.isfinite(d)] <= KICK_OUT_PRESSURE).any())

    def crosses_touch(self) -> bool:
        if abs(self.vy) < 1e-9:
            return False
        line = HALF_WIDTH if self.vy > 0 else -HALF_WIDTH
        s = (line - self.by) / (self.vy / self.speed)
        return 0.0 < s <= self.roll()

    def aimed_mate(self) -> int | None:
        """The team-mate (player index) the kick was aimed at: in its corridor, passed at pass speed."""
        best, best_off = None, math.inf
        base = 0 if self.side == "l" else 11
        for u in range(11):
            j = base + u
            p = self.mates[u]
            if j == self.k or not np.isfinite(p).all():
                continue
            s, lat = self.along(p)
            if s < 2.0 or abs(lat) > max(CORRIDOR[0], CORRIDOR[1] * s) or s > self.roll() + 3.0:
                continue
            if not PASS_ARRIVAL[0] <= self.arrival_speed(p) <= PASS_ARRIVAL[1]:
                continue
            if abs(lat) < best_off:
                best, best_off = j, abs(lat)
        return best

    def kicker_chased(self, end: int) -> bool:
        """Did the kicker run after his ball (nearer to where it was picked up than at the kick)?"""
        g = self.g
        b = g.ball[end, :2]
        return math.hypot(*(g.pos[end, self.k] - b)) < math.hypot(*(g.pos[self.f, self.k] - b)) - 1.0

    @cached_property
    def seen_opponents(self) -> tuple[np.ndarray, np.ndarray]:
        """(positions, goalie flags) of the opponents the kicker saw (his view cone, own frame)."""
        side, unum = self.g.who(self.k)
        ego = self.g.replay.ego(self.f, side, unum)
        return ego.opponents.pos, ego.opponents.goalie

    def defensive_line(self) -> float:
        """x of the last field opponent the kicker saw (own frame): the line as his actions judge it."""
        pos, goalie = self.seen_opponents
        field_x = pos[~goalie, 0]
        return float(field_x.max()) if len(field_x) else HALF_LENGTH

    def into_space_behind_line(self) -> bool:
        """Kicked into the space behind the defensive line for a team-mate: along the ball's path
        (its roll, at most THROUGH_REACH) a team-mate can reach a point behind the line no later
        than the ball (running RACE_SPEED, one cycle to start), and no opponent reaches any point
        of the path up to there before the ball (as `tactics.pass_race` judges a through pass)."""
        if self.vx <= 0.0 or self.speed <= DRIBBLE_SPEED:
            return False
        length = min(self.roll(), THROUGH_REACH)
        s = np.arange(1.0, length, 1.0)
        if len(s) == 0:
            return False
        inside = 1.0 - s * (1.0 - self.g.decay) / self.speed
        ball_t = np.where(inside > 0, np.log(np.maximum(inside, 1e-12)) / math.log(self.g.decay), np.inf)
        ux, uy = self.vx / self.speed, self.vy / self.speed
        px, py = self.bx + ux * s, self.by + uy * s
        on_field = (np.abs(px) <= HALF_LENGTH) & (np.abs(py) <= HALF_WIDTH)

        def arrive(players: np.ndarray) -> np.ndarray:
            players = players[np.isfinite(players).all(axis=1)]
            if len(players) == 0:
                return np.full(len(s), np.inf)
            d = np.hypot(players[:, 0, None] - px[None, :], players[:, 1, None] - py[None, :])
            return (np.maximum(d - RACE_REACH, 0.0) / RACE_SPEED + 1.0).min(axis=0)

        mate_t = arrive(np.delete(self.mates, self.k % 11, axis=0))
        opp_t = arrive(self.seen_opponents[0])
        wins = np.flatnonzero((mate_t <= ball_t) & (px > self.defensive_line()) & on_field)
        if len(wins) == 0:
            return False
        j = int(wins[0])
        return bool((opp_t[: j + 1] > np.minimum(ball_t[: j + 1], mate_t[j])).all())

    def pass_verdict(self, j: int, received: tuple[float, float] | None, prefix: str = "pass") -> Verdict:
        """The kind of pass to team-mate j (player index), received at `received` (own frame) if known."""
        mx, my = (float(v) for v in self.mate_pos(j))
        rx, ry = received if received is not None else (mx, my)
        if self.kx >= CROSS_X and abs(self.ky) > LANE_Y and rx > PENALTY_X and abs(ry) < PENALTY_Y:
            return Verdict(Action.CROSS, f"{prefix}: cross from the wing into the penalty area")
        wing = 1.0 if self.ky >= 0 else -1.0
        if ry * wing < -5.0 and abs(ry - self.ky) >= SWITCH_DY:
            return Verdict(Action.SWITCH_WING, f"{prefix}: to the far wing")
        if received is not None:
            gain = self.along(received)[0] - self.along((mx, my))[0]
            if rx > self.defensive_line() and gain >= THROUGH_SPACE:
                return Verdict(Action.THROUGH_PASS, f"{prefix}: received behind the defensive line")
            if gain >= LEAD_RUN:
                return Verdict(Action.LEADING_PASS, f"{prefix}: the receiver ran onto it")
        if mx < self.kx - AHEAD_MARGIN:
            return Verdict(Action.BACK_PASS, f"{prefix}: to a team-mate behind")
        me_type = player_type_of(self.unum, bool(self.g.goalie[self.f, self.k]))
        rt = player_type_of(j % 11 + 1)
        if rt == 3:
            return Verdict(Action.DIRECT_PASS_ATTACK, f"{prefix}: to an attacker")
        if rt == 2 and me_type in (0, 1):
            return Verdict(Action.DIRECT_PASS_BUILDUP, f"{prefix}: defender to a midfielder")
        return Verdict(Action.FORWARD_PASS, f"{prefix}: to a team-mate in front")

    def dribble_verdict(self, why: str) -> Verdict:
        """OUTPLAY_OPPONENT if the ball was played past a close opponent, else DRIBBLE.

        Past him: he stood within OUTPLAY_RANGE of the kicker, within OUTPLAY_ANGLE of the kick's
        direction (seen from the kicker), and the kick was hard enough to roll OUTPLAY_BEHIND beyond
        him and still arrive there at OUTPLAY_END_SPEED (the outplay action's end speed).
        """
        reach = max(self.speed - OUTPLAY_END_SPEED, 0.0) / (1.0 - self.g.decay)
        for p in self.opps:
            d = math.hypot(p[0] - self.kx, p[1] - self.ky)
            if not np.isfinite(d) or d > OUTPLAY_RANGE:
                continue
            ang = abs(_norm(math.degrees(math.atan2(p[1] - self.ky, p[0] - self.kx)) - self.direction))
            if ang <= OUTPLAY_ANGLE and reach >= max(self.along(p)[0], 0.0) + OUTPLAY_BEHIND:
                return Verdict(Action.OUTPLAY_OPPONENT, why + ": played past an opponent")
        return Verdict(Action.DRIBBLE, why)


def label_observed(replay: Replay, situations: Sequence[Situation], *,
                   stats: ObservedStats | None = None) -> list[Example]:
    """Label each situation with the action the player was seen doing (see the module docstring).

    Situations without a determinable outcome are skipped; `stats` (if given) gets the counts per
    label and skip reason, and what became of every kick of the log.
    """
    started = _time.perf_counter()
    lab = ObservedLabeller(replay)
    g = lab.g
    st = ObservedStats()
    out: list[Example] = []
    asked: dict[tuple[int, int], str] = {}
    for s in situations:
        st.situations += 1
        v = lab.verdict(s.frame, s.side, s.unum)
        k = g.index(s.side, s.unum)
        if v.action is None:
            st.skipped[v.why] += 1
            asked[(s.frame, k)] = "skipped"
            continue
        st.labels[v.action.name] += 1
        asked[(s.frame, k)] = "labelled"
        out.append(Example(s.attributes, v.action, replay.name, s.time, s.stoppage, s.side, s.unum, LABELLER))
    for f, ks in g.ball_commands.items():
        for k in ks:
            what = asked.get((f, k))
            if what is None:
                what = ("tackle out of reach" if not g.kickable[f, k] else "goalie kick not asked for"
                        if g.goalie[f, k] else "set-play kick not asked for" if g.playmode[f] != "play_on"
                        else "kick not asked for")
                st.kicks[what] += 1
                continue
            st.kicks[f"in a {what} situation"] += 1
            st.outcomes["contested" if g.contested(f) else lab.follow(f, k).kind] += 1
    st.seconds = _time.perf_counter() - started
    if stats is not None:
        stats.merge(st)
    return out

