"""The base team's ball holder and support play (issue #18, third round): keep the ball, pass it
forward to a team-mate who wins the race for it, shoot when the goal is open.

Read from five full games on the real rcssserver against HELIOS-base (`base` as before this round):
we had the ball in 125 spells a game against HELIOS's 400, a spell lasted 1.7 cycles on average and
ended with an opponent's touch 40-50 times a game against 20-25 passes to a team-mate; 91 % of the
spells began in our half, and we shot 0.2 times a game. Seed B's hand rule behind it
(`base.base_selector`) looks only at the team-mates inside the holder's view cone (60 deg near the
ball on the real server), clears whenever an opponent is within 8 m in our third, and passes to the
least congested team-mate ahead whatever the race for the ball.

`play_ball` instead evaluates, every cycle the ball is kickable, a set of kicks on what the player's
world model holds (every player known, not only those in the view cone), in the manner of
HELIOS-base's action chain (pass, dribble and shot generators scored by its sample field evaluator;
written here in our own terms, one step deep):

* **shots** at 9 points of the goal mouth at the fastest speed one kick gives (two kicks with
  nobody within 4 m): taken when no opponent reaches the ball's path, cycle by cycle, before it (the
  goalie with his catch reach and a reaction cycle), within `SHOT_RANGE`; always preferred;
* **passes** to every known team-mate (onside, seen within `STALE` cycles), at his place and at
  points 3-6 m ahead of him, each with three end speeds: he takes the ball at the first point of
  its path he reaches no later than it; the margin is by how many cycles every opponent is later
  than the ball up to there (and later than him there); `PASS_MARGIN` is safe, down to `RISKY` a
  pass costs `RISK_COST` per missing cycle (in our third only safe passes);
* **dribbles** in 7 directions around the goal direction (a turn costs, against dithering): the
  margin by which every opponent is behind me on the way, judged as the passes;
* **hold** (shield the ball away from the nearest known opponent, losing `HOLD_PATIENCE` per cycle
  held) and, in our third with an opponent within `OWN_THIRD_PRESS`, **clear** instead of holding.

Each kick is worth the field value of where the ball ends (`field_value`: x plus up to 40 for
nearness to the goal, as HELIOS-base's sample evaluator) less the risk terms; the best is played.
The kicks themselves are `low.accelerate_ball`'s: one kick, or a preparing kick and the kick.

Support (`support_position`): while a team-mate has the ball, the forwards off the ball move up
(their formation places shifted forward) but stay onside, and one near the ball steps to the nearby
spot farthest from opponents from which a pass lane is open.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from soccerdecide.soccer2d.server.agent import Commands, WorldModel
from soccerdecide.soccer2d.team import actions as A
from soccerdecide.soccer2d.team.skills import high
from soccerdecide.soccer2d.team.skills.low import Ball, Me, _reachable_speed, accelerate_ball, kick_rate

HALF_LENGTH, HALF_WIDTH = 52.5, 34.0
GOAL_HALF = 7.01
PLAYER_SPEED = 1.0  # m/cycle, a player at full dash
OPP_REACH = 1.0  # m, an opponent's kickable area (a little more than the default 1.085 less noise)
MATE_REACH = 0.7  # m, where our receiver must be to control the ball
GOALIE_REACH = 1.8  # m, catchable area (1.2, stretch 1.3) and a step
GOALIE_REACTION = 1.0  # cycles
OPP_START = 0.3  # cycles an opponent needs to turn and start (HELIOS-base's players face the play)
PASS_MARGIN = 1.0  # cycles every opponent must be later than the ball (than the receiver where he takes it)
DRIBBLE_MARGIN = 1.0  # cycles
RISKY = 0.0  # cycles: a pass or dribble with a margin below the safe one but above this is risky: worth less
RISK_COST = 4.0  # value per cycle of margin short of the safe one
HOLD_PATIENCE = 1.5  # value a held ball loses per cycle held (the holder must do something)
OWN_THIRD_X = -25.0  # from deeper than this: no risky pass or dribble, no holding near an opponent
OWN_THIRD_PRESS = 8.0  # m: ... an opponent this near
SHOT_RANGE = 26.0  # m
SHOT_MARGIN = 0.5
PASS_END_SPEEDS = (0.9, 1.5, 2.0)
PASS_MIN, PASS_MAX = 3.0, 40.0
PASS_LEADS = (0.0, 3.0, 6.0)
DRIBBLE_STEP = 6.0  # m: where the dribble takes the ball in about 6-8 cycles
DRIBBLE_DIRS = (0, -30, 30, -60, 60, -90, 90)
_DRIBBLE_STEPS = np.array([1.5, 3.0, 4.5, DRIBBLE_STEP])  # m along a dribble: the points raced for
PRESSED = 3.0  # m: an opponent this near the holder presses him
STALE = 8  # cycles: players not seen for longer are not trusted as receivers


def field_value(x: float, y: float) -> float:
    """What a ball at (x, y) is worth to us: HELIOS-base's sample field evaluator (x, plus up to 40
    for nearness to the opponent goal)."""
    return x + max(0.0, 40.0 - math.hypot(HALF_LENGTH - x, y))


@dataclass
class Option:
    kind: str  # shoot, pass, dribble, hold, clear
    value: float
    tx: float = 0.0
    ty: float = 0.0
    speed: float = 0.0  # first speed of the ball (pass, shoot); dribble: direction in degrees
    several: bool = False  # two kicks (the first prepares the ball)


def _players(w: WorldModel, ours: bool) -> np.ndarray:
    """Positions (n, 2) of the players the world model knows, not stale (the holder excluded)."""
    v = w.view
    ks = range(0, 11) if ours else range(11, 22)
    counts = v.cache.get("counts")
    out = []
    for k in ks:
        if k == w.index or not np.isfinite(v.pos[k]).all():
            continue
        if ours and counts is not None and int(counts[k]) > STALE:
            continue
        out.append(k)
    return np.array(out, dtype=int)


def _ball_path(sx: float, sy: float, ux: float, uy: float, speed: float, decay: float, length: float,
               delay: int) -> tuple[np.ndarray, np.ndarray]:
    """Ball positions (n, 2) cycle by cycle until it has rolled `length` m, and their cycles."""
    ds = []  # the distance rolled after each cycle (at most `length`: `min(travelled, length)`)
    append = ds.append
    travelled, s, n = 0.0, speed, 0
    limit = 60 - delay  # cycles t = delay + 1 .. 60
    while travelled < length and s > 0.05 and n < limit:
        travelled += s
        s *= decay
        n += 1
        append(length if length < travelled else travelled)
    if not ds:
        return np.array([(sx + ux * length, sy + uy * length)]), np.array([float(delay + 1)])
    # the points, made from the distances at once (the same products and sums as point by point)
    d = np.array(ds)
    pts = np.empty((len(ds), 2))
    pts[:, 0] = sx + ux * d
    pts[:, 1] = sy + uy * d
    return pts, np.arange(delay + 1, delay + 1 + len(ds), dtype=float)


def _reach_times(players: np.ndarray, pts: np.ndarray, reach: np.ndarray | float,
                 speed: np.ndarray | float = PLAYER_SPEED, turn: float = 1.0) -> np.ndarray:
    """(n players, m points): cycles for each to get within `reach` of each point (`turn` cycles to
    turn and start)."""
    if len(players) == 0:
        return np.full((0, len(pts)), np.inf)
    d = np.hypot(players[:, None, 0] - pts[None, :, 0], players[:, None, 1] - pts[None, :, 1])
    r = np.asarray(reach, dtype=float).reshape(-1, 1) if np.ndim(reach) else reach
    sp = np.asarray(speed, dtype=float).reshape(-1, 1) if np.ndim(speed) else speed
    return np.maximum(d - r, 0.0) / sp + turn


def receive_point(pts: np.ndarray, ts: np.ndarray, mx: float, my: float,
                  speed: float) -> tuple[int, np.ndarray] | None:
    """Where the team-mate at (mx, my) receives a pass along `pts` (reached at cycles `ts`): the first
    point he reaches no later than the ball, or the end point when he is at most a cycle late there.
    (its index j, the cycles by which an opponent must be there: the ball's up to j, at j the later of
    the ball and the receiver); None when he cannot receive it. The planner's `_race` and the turnover
    diagnostic (`benchmarks/diagnose_turnovers.py`) both judge passes by it."""
    d = np.hypot(pts[:, 0] - mx, pts[:, 1] - my)
    mate_t = np.maximum(d - MATE_REACH, 0.0) / speed + (d > MATE_REACH)  # + 1 cycle to start (True: 1.0)
    wins = mate_t <= ts
    if wins.any():
        j = int(wins.argmax())
    elif mate_t[-1] <= ts[-1] + 1.0:
        j = len(ts) - 1
    else:
        return None
    first = ts[: j + 1].copy()
    first[-1] = max(first[-1], mate_t[j])
    return j, first


class Planner:
    """One cycle's choice for the player who can kick (module docstring)."""

    def __init__(self, w: WorldModel, me: Me, ball: Ball, held: int = 0) -> None:
        v = w.view
        self.held = held  # cycles this player has held the ball already
        # a ball lost in our third is a shot against us: only safe kicks there
        self.risky = PASS_MARGIN if ball.x < OWN_THIRD_X else RISKY
        self.w, self.me, self.ball = w, me, ball
        self.decay = float(v.sp.ball_decay)
        self.mates = _players(w, True)
        self.opps = _players(w, False)
        self.opp_pos = v.pos[self.opps] if len(self.opps) else np.zeros((0, 2))
        goalie = v.goalie[self.opps] if len(self.opps) else np.zeros(0, dtype=bool)
        self.opp_reach = np.where(goalie, GOALIE_REACH, OPP_REACH)
        self.opp_delay = np.where(goalie, GOALIE_REACTION, 0.0)
        self.opp_goalie = goalie
        speeds = [v.player_types[int(v.type_id[k])].player_speed_max for k in self.opps]
        self.opp_speed = np.array(speeds, dtype=float) if speeds else np.zeros(0)
        # the same numbers as columns, made once per kick for the races (`_reach_times` per call)
        self._opp_x, self._opp_y = self.opp_pos[:, 0:1], self.opp_pos[:, 1:2]
        self._opp_reach_col = self.opp_reach.reshape(-1, 1)
        self._opp_speed_col = self.opp_speed.reshape(-1, 1)
        self._opp_delay_col = self.opp_delay[:, None]
        self.rate = kick_rate(me, ball)
        self.max_accel = min(self.rate * float(v.sp.maxpower), float(v.sp.ball_accel_max))
        # the acceleration one kick gives after a preparing kick (the ball placed ahead, kick rate high)
        self.prepared_accel = min(me.ptype.kick_power_rate * 0.9 * float(v.sp.maxpower), float(v.sp.ball_accel_max))
        d_opp = np.hypot(self.opp_pos[:, 0] - ball.x, self.opp_pos[:, 1] - ball.y) if len(self.opps) else np.zeros(0)
        self.nearest_opp = float(d_opp.min()) if len(d_opp) else math.inf

    # ---------------------------------------------------------------- evaluation helpers

    def _speed_now(self, ux: float, uy: float) -> float:
        s = _reachable_speed(ux, uy, self.ball.vx, self.ball.vy, self.max_accel)
        return min(max(s, 0.0), float(self.me.sp.ball_speed_max))

    def _first_speed(self, ux: float, uy: float, wanted: float) -> tuple[float, bool] | None:
        """(speed, two kicks) for a kick of `wanted` first speed in direction u, or None."""
        now = self._speed_now(ux, uy)
        if now >= wanted - 0.05:
            return wanted, False
        if self.nearest_opp > 4.0 and self.prepared_accel >= wanted:
            return wanted, True
        if now >= 0.75 * wanted:
            return now, False
        return None

    def _opp_times(self, px: np.ndarray, py: np.ndarray) -> np.ndarray:
        """(opponents, points): `_reach_times(opp_pos, pts, opp_reach, opp_speed, OPP_START) +
        opp_delay`, on the columns made once per kick (the same arithmetic, element by element)."""
        d = np.hypot(self._opp_x - px, self._opp_y - py)
        return np.maximum(d - self._opp_reach_col, 0.0) / self._opp_speed_col + OPP_START + self._opp_delay_col

    def _path_margin(self, pts: np.ndarray, ts: np.ndarray) -> float:
        """Smallest (opponent cycles - ball cycles) over the path; +inf with nobody to reach it."""
        if len(self.opps) == 0:
            return math.inf
        return float((self._opp_times(pts[:, 0], pts[:, 1]) - ts).min())

    def _path_margins(self, paths: list[tuple[np.ndarray, np.ndarray]]) -> list[float]:
        """`[self._path_margin(pts, ts) for pts, ts in paths]`, for all the paths at once (laid end
        to end, the same arithmetic element by element, each path's own minimum)."""
        if not paths or len(self.opps) == 0:
            return [math.inf] * len(paths)
        pts = np.concatenate([p for p, _ in paths])
        ts = np.concatenate([t for _, t in paths])
        starts = np.cumsum([0] + [len(t) for _, t in paths[:-1]])
        return np.minimum.reduceat((self._opp_times(pts[:, 0], pts[:, 1]) - ts).min(axis=0), starts).tolist()

    def _race(self, pts: np.ndarray, ts: np.ndarray, mx: float, my: float, speed: float) -> float:
        """A pass along `pts` (reached at cycles `ts`) to the team-mate at (mx, my): he receives at the
        first point he reaches no later than the ball (the end point at the latest, where he may be a
        cycle late); the margin by which every opponent is later than the ball up to there, and
        later than the receiver at that point. -inf when he cannot receive it."""
        received = receive_point(pts, ts, mx, my, speed)
        if received is None:
            return -math.inf
        if len(self.opps) == 0:
            return math.inf
        j, first = received
        return float((self._opp_times(pts[: j + 1, 0], pts[: j + 1, 1]) - first).min())

    def _races(self, races: list[tuple[np.ndarray, np.ndarray, float, float, float]]) -> list[float]:
        """`[self._race(*r) for r in races]`, computed for all the races at once: the paths laid end
        to end, the same arithmetic element by element, each race's minimum taken over its own
        points (a minimum does not depend on the order it is taken in)."""
        if not races:
            return []
        sizes = [len(r[1]) for r in races]
        starts = np.cumsum([0] + sizes[:-1])
        pts = np.concatenate([r[0] for r in races])
        ts = np.concatenate([r[1] for r in races])
        d = np.hypot(pts[:, 0] - np.repeat([r[2] for r in races], sizes),
                     pts[:, 1] - np.repeat([r[3] for r in races], sizes))
        mate_t = np.maximum(d - MATE_REACH, 0.0) / np.repeat([r[4] for r in races], sizes) + (d > MATE_REACH)
        wins = np.flatnonzero(mate_t <= ts)
        first_win = np.searchsorted(wins, starts).tolist()
        wins_l, mate_l, ts_l = wins.tolist(), mate_t.tolist(), ts.tolist()
        out: list[float] = []
        ends: list[int] = []  # the receiving point's index (in `pts`) of each race he can receive
        for start, size, w in zip(starts.tolist(), sizes, first_win, strict=True):
            last = start + size - 1
            if w < len(wins_l) and wins_l[w] <= last:
                ends.append(wins_l[w])
            elif mate_l[last] <= ts_l[last] + 1.0:
                ends.append(last)
            else:
                out.append(-math.inf)
                continue
            out.append(math.inf)  # with nobody to reach it; else set below
        if not ends or len(self.opps) == 0:
            return out
        received = [k for k, m in enumerate(out) if m == math.inf]
        keep = np.zeros(len(ts), dtype=bool)
        for k, end in zip(received, ends, strict=True):
            keep[int(starts[k]):end + 1] = True
        first = ts[keep]  # a copy
        seg = np.cumsum([0] + [end + 1 - int(starts[k]) for k, end in zip(received, ends, strict=True)])
        at = seg[1:] - 1  # each race's receiving point in `first`
        first[at] = np.maximum(first[at], mate_t[ends])
        t = self._opp_times(pts[keep, 0], pts[keep, 1]) - first
        margins = np.minimum.reduceat(t.min(axis=0), seg[:-1]).tolist()
        for k, m in zip(received, margins, strict=True):
            out[k] = m
        return out

    # ---------------------------------------------------------------- options

    def shots(self) -> list[Option]:
        bx, by = self.ball.x, self.ball.y
        d_goal = math.hypot(HALF_LENGTH - bx, by)
        if d_goal > SHOT_RANGE:
            return []
        out = []
        shots: list[tuple[float, float, bool, float, np.ndarray, np.ndarray]] = []  # (ty, speed, several, L, path)
        for ty in np.linspace(-GOAL_HALF + 0.9, GOAL_HALF - 0.9, 9):
            dx, dy = HALF_LENGTH - bx, float(ty) - by
            L = math.hypot(dx, dy)
            ux, uy = dx / L, dy / L
            fs = self._first_speed(ux, uy, float(self.me.sp.ball_speed_max))
            if fs is None:
                continue
            speed, several = fs
            pts, ts = _ball_path(bx, by, ux, uy, speed, self.decay, L + 0.5, 1 if several else 0)
            if pts.shape[0] and math.hypot(pts[-1, 0] - bx, pts[-1, 1] - by) < L - 0.1:
                continue  # it stops short
            shots.append((float(ty), speed, several, L, pts, ts))
        # every shot's margin at once (`_path_margins`), then the shots in order
        margins = self._path_margins([(pts, ts) for *_, pts, ts in shots])
        for (ty, speed, several, L, _, _), margin in zip(shots, margins, strict=True):
            if margin >= SHOT_MARGIN:
                value = 1000.0 + min(margin, 5.0) - 0.1 * L
                out.append(Option("shoot", value, HALF_LENGTH, ty, speed, several))
        return out

    def pass_kicks(self, min_margin: float | None = None) -> list[tuple[float, float, float, float, bool]]:
        """(tx, ty, margin, first speed, two kicks) of every pass target (a team-mate's place and the
        points ahead of him) with its best kick: the one whose margin (`_races`) is largest, at least
        `min_margin` (default `self.risky`)."""
        least = self.risky if min_margin is None else min_margin
        v = self.w.view
        bx, by = self.ball.x, self.ball.y
        targets: list[tuple[float, float, list[tuple[float, bool, int]]]] = []  # (tx, ty, its kicks)
        races: list[tuple[np.ndarray, np.ndarray, float, float, float]] = []  # `_race`'s arguments
        offside = self._offside_x()
        for k in self.mates:
            if v.goalie[k]:
                continue
            mx, my = float(v.pos[k, 0]), float(v.pos[k, 1])
            if mx > offside + 0.5:
                continue  # he is offside: a pass to him is a free kick for them
            ptype = v.player_types[int(v.type_id[k])]
            run = math.atan2(-my * 0.3, HALF_LENGTH - mx)  # his way forward, a little inward
            for lead in PASS_LEADS:
                tx, ty = mx + lead * math.cos(run), my + lead * math.sin(run)
                if abs(tx) > HALF_LENGTH - 1.5 or abs(ty) > HALF_WIDTH - 1.5:
                    continue
                dx, dy = tx - bx, ty - by
                L = math.hypot(dx, dy)
                if not PASS_MIN <= L <= PASS_MAX:
                    continue
                ux, uy = dx / L, dy / L
                kicks = []
                for end in PASS_END_SPEEDS:
                    wanted = min(end + L * (1.0 - self.decay), float(self.me.sp.ball_speed_max))
                    fs = self._first_speed(ux, uy, wanted)
                    if fs is None:
                        continue
                    speed, several = fs
                    pts, ts = _ball_path(bx, by, ux, uy, speed, self.decay, L, 1 if several else 0)
                    if math.hypot(pts[-1, 0] - bx, pts[-1, 1] - by) < L - 1.0:
                        continue  # stops short
                    kicks.append((speed, several, len(races)))
                    races.append((pts, ts, mx, my, ptype.player_speed_max))
                targets.append((tx, ty, kicks))
        # every race of this kick at once (`_races`), then each target's best kick, in order
        margins = self._races(races)
        out = []
        for tx, ty, kicks in targets:
            best = None
            for speed, several, r in kicks:
                margin = margins[r]
                if margin < least:
                    continue
                if best is None or margin > best[0]:
                    best = (margin, speed, several)
            if best is not None:
                out.append((tx, ty, *best))
        return out

    def passes(self) -> list[Option]:
        """The pass options (`pass_kicks`), each worth the field value where it ends less its risks."""
        out = []
        for tx, ty, margin, speed, several in self.pass_kicks():
            # a receiver under pressure loses it: the nearest opponent to the receiving point
            free = float(np.hypot(self.opp_pos[:, 0] - tx, self.opp_pos[:, 1] - ty).min()) \
                if len(self.opps) else 20.0
            value = field_value(tx, ty) - 3.0 * max(0.0, 4.0 - free) - 1.0 * max(0.0, 3.0 - margin) \
                - (1.0 if several else 0.0) - RISK_COST * max(0.0, PASS_MARGIN - margin)
            out.append(Option("pass", value, tx, ty, speed, several))
        return out

    def dribbles(self) -> list[Option]:
        me = self.me
        goal = math.degrees(math.atan2(-me.y, HALF_LENGTH - me.x))
        out = []
        steps = _DRIBBLE_STEPS
        ways = []  # (direction, tx, ty, turn, ux, uy) of the directions that stay on the field
        for off in DRIBBLE_DIRS:
            direction = goal + off
            rad = math.radians(direction)
            ux, uy = math.cos(rad), math.sin(rad)
            tx, ty = me.x + DRIBBLE_STEP * ux, me.y + DRIBBLE_STEP * uy
            if abs(tx) > HALF_LENGTH - 2.0 or abs(ty) > HALF_WIDTH - 2.0:
                continue
            rel = abs(((direction - me.body) + 180.0) % 360.0 - 180.0)
            turn = 1.0 if rel > 20.0 else 0.0  # a turn cycle (and, in the value, a cost against dithering)
            ways.append((direction, tx, ty, turn, ux, uy))
        if ways and len(self.opps):
            # every direction's 4 points at once (`_reach_times`'s arithmetic, element by element), each
            # direction's own minimum
            ux_a = np.repeat([w[4] for w in ways], len(steps))
            uy_a = np.repeat([w[5] for w in ways], len(steps))
            step_a = np.tile(steps, len(ways))
            my_t = step_a / 0.9 + np.repeat([w[3] for w in ways], len(steps))
            d = np.hypot(self._opp_x - (me.x + step_a * ux_a), self._opp_y - (me.y + step_a * uy_a))
            t = np.maximum(d - OPP_REACH, 0.0) / self._opp_speed_col + OPP_START
            margins = np.minimum.reduceat((t - my_t).min(axis=0), np.arange(0, len(step_a), len(steps))).tolist()
        else:
            margins = [math.inf] * len(ways)
        for (direction, tx, ty, turn, _, _), margin in zip(ways, margins, strict=True):
            if margin < (DRIBBLE_MARGIN if self.ball.x < OWN_THIRD_X else RISKY):
                continue
            value = field_value(tx, ty) - 1.0 - 0.5 * max(0.0, 4.0 - margin) - 3.0 * turn \
                - RISK_COST * max(0.0, DRIBBLE_MARGIN - margin)
            out.append(Option("dribble", value, tx, ty, float(direction)))
        return out

    def _offside_x(self) -> float:
        """The offside line: the second-last opponent's x, at least the ball's and the half line."""
        xs = sorted((float(x) for x in self.opp_pos[:, 0]), reverse=True) if len(self.opps) else []
        line = xs[1] if len(xs) >= 2 else HALF_LENGTH
        return max(line, self.ball.x, 0.0)

    def choose(self) -> Option:
        me = self.me
        options = self.shots() + self.passes() + self.dribbles()
        here = field_value(me.x, me.y)
        pressed = self.nearest_opp < PRESSED
        own_third = self.ball.x < OWN_THIRD_X
        if not (own_third and self.nearest_opp < OWN_THIRD_PRESS):
            options.append(Option("hold", here - (8.0 if pressed else 4.0) - HOLD_PATIENCE * self.held))
        if own_third and self.nearest_opp < OWN_THIRD_PRESS:
            options.append(Option("clear", here - 6.0))
        if not options:
            options.append(Option("hold", here - 8.0))
        return max(options, key=lambda o: o.value)


def play_ball(w: WorldModel, ctx: A.Context, c: Commands, held: int = 0,
              planner: type[Planner] = Planner) -> tuple[Option, str]:
    """Choose and play one kick (or dribble step, hold, clear) for the player who has the ball
    (`held`: the cycles he has held it so far; `planner`: the class that chooses, `Planner` or a
    subclass such as the `keeper` team's)."""
    me, ball = ctx.me, ctx.ball
    pl = planner(w, me, ball, held)
    opt = pl.choose()
    if opt.kind in ("pass", "shoot"):
        dx, dy = opt.tx - ball.x, opt.ty - ball.y
        L = max(math.hypot(dx, dy), 1e-6)
        status = accelerate_ball(me, ball, dx / L * opt.speed, dy / L * opt.speed, c, several=opt.several)
    elif opt.kind == "dribble":
        status = high.dribble(me, ball, opt.speed, high.DRIBBLE_FAST if ctx.me.stamina > 3000 else high.DRIBBLE_SLOW, c)
    elif opt.kind == "clear":
        status = A.clear_ball(ctx, c)
    else:
        status = _hold(pl, c)
    return opt, status


def set_play_pass(w: WorldModel, me: Me, ball: Ball, c: Commands) -> bool:
    """A set-play kick (free kick, kick-in, goal kick, the goalie's caught ball): the best safe pass
    of one kick (a second touch would be the free-kick fault), if there is one. Read from a real game:
    a goal kick to the least congested team-mate stopped where HELIOS's forward took it first."""
    pl = Planner(w, me, ball)
    pl.risky = PASS_MARGIN
    pl.nearest_opp = 0.0  # no preparing kick
    options = [o for o in pl.passes() if not o.several]
    if not options:
        return False
    o = max(options, key=lambda q: q.value)
    dx, dy = o.tx - ball.x, o.ty - ball.y
    L = max(math.hypot(dx, dy), 1e-6)
    accelerate_ball(me, ball, dx / L * o.speed, dy / L * o.speed, c, several=False)
    return True


def _hold(pl: Planner, c: Commands) -> str:
    """Shield the ball: keep it next to me on the side away from the nearest opponent the world model
    knows (seed B's HOLD_BALL looks only at the opponents in the view cone), as still as it can be."""
    me, ball = pl.me, pl.ball
    if len(pl.opps) == 0:
        return accelerate_ball(me, ball, me.vx, me.vy, c, several=False)
    k = int(np.argmin(np.hypot(pl.opp_pos[:, 0] - me.x, pl.opp_pos[:, 1] - me.y)))
    ox, oy = (float(q) for q in pl.opp_pos[k])
    away = math.atan2(me.y - oy, me.x - ox)
    r = me.ptype.player_size + float(me.sp.ball_size) + 0.3
    tx, ty = me.x + me.vx + r * math.cos(away), me.y + me.vy + r * math.sin(away)
    return accelerate_ball(me, ball, tx - ball.x, ty - ball.y, c, several=False)


# ---------------------------------------------------------------------- support off the ball

FORWARD_PUSH = 10.0  # m: a forward's place moves up this much
SUPPORT_FROM = 8  # index: only the forwards make support runs (with the midfield and the back line
# moving up too, three full games against HELIOS-base lost 0-12 each: the ball lost, the team was out of shape)
SUPPORT_NEAR = 25.0  # m: players this near the ball look for an open spot around their place
SUPPORT_RADII = (2.5, 5.0)
ONSIDE_GAP = 1.0  # m behind the offside line


def offside_line(w: WorldModel) -> float:
    """The x beyond which a team-mate of ours would be offside: the second-last opponent's x, at
    least the ball's and the half-way line."""
    v = w.view
    xs = sorted((float(v.pos[k, 0]) for k in range(11, 22) if np.isfinite(v.pos[k]).all()), reverse=True)
    line = xs[1] if len(xs) >= 2 else HALF_LENGTH
    return max(line, float(v.ball_pos[0]), 0.0)


def _lane_clearance(opps: np.ndarray, ax: float, ay: float, bx: float, by: float) -> float:
    """Distance of the nearest opponent to the segment a-b (its middle part: the kick and the
    reception ends are the passer's and the receiver's business)."""
    if len(opps) == 0:
        return 20.0
    dx, dy = bx - ax, by - ay
    L2 = max(dx * dx + dy * dy, 1e-6)
    t = np.clip(((opps[:, 0] - ax) * dx + (opps[:, 1] - ay) * dy) / L2, 0.1, 0.9)
    return float(np.hypot(opps[:, 0] - (ax + t * dx), opps[:, 1] - (ay + t * dy)).min())


def support_position(w: WorldModel, index: int, tx: float, ty: float, x_max: float) -> tuple[float, float]:
    """Where a field player off the ball goes while a team-mate has it: his formation place (tx, ty)
    moved up by `FORWARD_PUSH`, onside, and near the ball the spot around it (within 5 m) that is
    farthest from the opponents and has an open lane from the ball. Only the forwards
    (`SUPPORT_FROM`): the others keep the formation's places."""
    v = w.view
    bx, by = float(v.ball_pos[0]), float(v.ball_pos[1])
    if index < SUPPORT_FROM:
        return tx, ty  # defenders and midfielders keep the formation's shape
    # the offside line and the known opponents are the same for every supporter of the team this
    # cycle: made once, kept in the view
    cached = v.cache.get("offence_support")
    if cached is None:
        ks = [k for k in range(11, 22) if np.isfinite(v.pos[k]).all()]
        cached = v.cache["offence_support"] = (offside_line(w), v.pos[ks] if ks else np.zeros((0, 2)))
    line, opps = cached
    line -= ONSIDE_GAP
    tx = min(tx + FORWARD_PUSH, x_max, max(line, 0.0) if tx + FORWARD_PUSH > 0.0 else HALF_LENGTH)
    if math.hypot(tx - bx, ty - by) > SUPPORT_NEAR:
        return tx, ty
    cands = [(tx, ty)] + [(tx + r * cos_a, ty + r * sin_a) for r in SUPPORT_RADII for cos_a, sin_a in _SUPPORT_DIRS]
    cands = [(cx, cy) for cx, cy in cands
             if not (abs(cx) > HALF_LENGTH - 3.0 or abs(cy) > HALF_WIDTH - 3.0 or (cx > 0.0 and cx > line))
             and not math.hypot(cx - bx, cy - by) < 5.0]
    if not cands:
        return tx, ty
    # every candidate's nearest opponent and lane clearance at once (`_lane_clearance`'s arithmetic,
    # element by element)
    if len(opps):
        c = np.array(cands)
        cx_col, cy_col = c[:, 0:1], c[:, 1:2]
        frees = np.hypot(opps[:, 0] - cx_col, opps[:, 1] - cy_col).min(axis=1).tolist()
        dx, dy = cx_col - bx, cy_col - by
        l2 = np.maximum(dx * dx + dy * dy, 1e-6)
        t = np.clip(((opps[:, 0] - bx) * dx + (opps[:, 1] - by) * dy) / l2, 0.1, 0.9)
        lanes = np.hypot(opps[:, 0] - (bx + t * dx), opps[:, 1] - (by + t * dy)).min(axis=1).tolist()
    else:
        frees = lanes = [20.0] * len(cands)
    best, best_score = (tx, ty), -math.inf
    for (cx, cy), free, lane in zip(cands, frees, lanes, strict=True):
        score = min(free, 8.0) + 0.7 * min(lane, 5.0) - 0.3 * math.hypot(cx - tx, cy - ty) + 0.05 * cx
        if score > best_score:
            best, best_score = (cx, cy), score
    return best


#: (cos, sin) of the 8 directions `support_position` tries around a place
_SUPPORT_DIRS = [(math.cos(a), math.sin(a)) for a in np.radians(np.arange(0, 360, 45))]


