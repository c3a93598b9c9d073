"""`base`: seed B's base team. Everything except the ball holder's choice of action.

* Formation (4-3-3) positions that follow the ball ("move to strategic position"); the team-mate
  that reaches the ball first (interception over the predicted ball path) intercepts it; the
  kicker of a DRIBBLE or OUTPLAY_OPPONENT keeps chasing his own ball for a while.
* The goalie stands on the line from the goal centre to the ball, catches balls in his penalty area
  (not after a team-mate's back pass), intercepts balls in his area and distributes caught balls.
* Set plays: kick-off positions and the kick-off taker, kick-in, corner (a cross), goal kick (the
  goalie), free kick: the nearest player takes it with a pass (or clears), never touching the ball
  twice in a row (the referee's free-kick fault); opponents' set plays: keep 9.15 m away.
* An agent that does not see the ball (view-cone matches) searches for it by turning; heads look at
  the ball, the ball holder's head sweeps to see team-mates.

The ball holder (the ball kickable in play_on) builds his egocentric world model, computes the 35
attributes and asks the team's `action_selector(attributes, ego) -> action number (1..15)`, then
executes that meta-level action. This is the hook for other teams: the scheme team passes
`scheme.scheme_selector`, a model team (`model:PATH`, a later issue) a callable that consults a
learned model on the attributes. The base team's own selector (`base_selector`) is a small
hand-written rule on a few attributes.

Team coordination (who intercepts, where the formation is) reads the world model the simulator
gives (full state by default, like the server's fullstate option).
"""

from __future__ import annotations

import math
import time as _time
from collections.abc import Callable

import numpy as np

from soccerdecide.soccer2d.server.agent import Commands, WorldModel
from soccerdecide.soccer2d.team import actions as A
from soccerdecide.soccer2d.team import tactics as T
from soccerdecide.soccer2d.team.actions import Action, Context
from soccerdecide.soccer2d.team.attributes import INDEX, compute_attributes
from soccerdecide.soccer2d.team.geometry import norm_deg
from soccerdecide.soccer2d.team.regions import DEFENCE
from soccerdecide.soccer2d.team.skills import high
from soccerdecide.soccer2d.team.skills.intermediate import move_to
from soccerdecide.soccer2d.team.skills.low import Ball, Me, turn_to
from soccerdecide.soccer2d.team.teams import offence
from soccerdecide.soccer2d.team.worldmodel import EgoWorld

ActionSelector = Callable[[np.ndarray, EgoWorld], int]

# 4-3-3 with the ball at the centre spot (own frame, attacking +x); index = unum - 1
HOME = np.array([(-50.0, 0.0),
                 (-28.0, -18.0), (-30.0, -6.0), (-30.0, 6.0), (-28.0, 18.0),
                 (-12.0, -14.0), (-14.0, 0.0), (-12.0, 14.0),
                 (4.0, -16.0), (6.0, 0.0), (4.0, 16.0)])
KICK_OFF = np.array([(-50.0, 0.0),
                     (-36.0, -18.0), (-38.0, -6.0), (-38.0, 6.0), (-36.0, 18.0),
                     (-20.0, -14.0), (-20.0, 0.0), (-20.0, 14.0),
                     (-10.0, -18.0), (-10.5, 0.0), (-10.0, 18.0)])
KICK_OFF_TAKER = 9  # unum 10
X_RANGE = [(-50.0, -50.0)] + [(-46.0, 20.0)] * 4 + [(-40.0, 38.0)] * 3 + [(-25.0, 46.0)] * 3
# when the opponents have the ball: a compact block that shifts toward the ball, goal-side of it
DEF_HOME = np.array([(-50.0, 0.0),
                     (-37.0, -13.0), (-39.0, -4.5), (-39.0, 4.5), (-37.0, 13.0),
                     (-28.0, -10.0), (-30.0, 0.0), (-28.0, 10.0),
                     (-14.0, -14.0), (-8.0, 0.0), (-14.0, 14.0)])
DEF_X_RANGE = [(-50.0, -50.0)] + [(-47.0, 5.0)] * 4 + [(-42.0, 20.0)] * 3 + [(-32.0, 35.0)] * 3
DEF_FOLLOW_X, DEF_FOLLOW_Y, DEF_NARROW = 0.45, 0.45, 0.8
DEF_LINE_X = -43.0  # the defenders' deepest line while the ball is in front of it
BALL_FOLLOW_X, BALL_FOLLOW_Y = 0.55, 0.3
CHASE_OWN_BALL = 20  # cycles a dribbler keeps chasing the ball he kicked ahead
SET_PLAY_WAIT = 8  # cycles the set-play taker waits (team-mates take positions)
GOALIE_HOLD = 12  # cycles the goalie holds a caught ball before distributing it
CATCH_REACH = 1.15  # m: catch when the ball is this close (catchable_area_l 1.2)
GOAL_HALF = 7.01
GOALIE_STEP = 4.0  # m: the goalie closes shorter gaps with directional dashes, facing the ball
GOALIE_BALL_OFF = 60.0  # deg: the guarding goalie's body this far off the ball's direction (across the shot line)
SET_PLAY_DISTANCE = 9.5  # m kept from the ball at the opponents' set plays
TACKLE_FAIL_MAX = 0.2  # tackle only when the server's failure probability is below this
# ... or below this when an opponent controls the ball this near our goal (a shot comes next)
TACKLE_FAIL_MAX_DANGER, TACKLE_DANGER_DISTANCE = 0.5, 25.0
CHARGE_WIDTH = 0.8  # m: two player sizes (0.3 each) and a margin for the seen positions
BLOCK_GAP = 0.9  # m in front of the opponent's ball, toward our goal, where the presser stands
MARK_BALL_X = 0.0  # defenders and midfielders mark while the ball is in our half
MARK_ZONE_X = -10.0  # opponents deeper than this are marked
MARK_MATCH = 16.0  # m: a marker takes opponents within this distance of his formation place
MARK_GAP = 1.4  # m from the marked opponent, goal-side
MARK_BALL_SIDE = 0.5  # weight of the ball direction in the marking side (goal direction: 1)
MARK_ALL_X = -25.0  # the ball deeper than this: the forwards mark too (scorers took passes 6-13 m from any of ours)


def base_selector(attributes: np.ndarray, ego: EgoWorld) -> int:
    """The base team's own ball-holder rule, on the attributes and the pass lanes.

    Shoot within 20 m of the goal; pressed (an opponent within 4 m, or within 8 m in our defensive
    third): pass forward if a team-mate is free with a safe lane, else clear (defence) or pass
    forward (elsewhere); free: dribble.
    """
    d_goal = attributes[INDEX["MyDistanceToOpponentGoal"]]
    near = attributes[INDEX["MyDistanceToFirstVisibleOpponent"]]
    near = math.inf if math.isnan(near) else near
    region = int(attributes[INDEX["MyCurrentPlayingRegion"]])
    if d_goal < 20.0:
        return int(Action.SHOOT)
    danger = 8.0 if region in DEFENCE else 4.0
    if near < danger:
        if T.least_congested_teammate(ego, "ahead") is not None:
            return int(Action.FORWARD_PASS)
        return int(Action.CLEAR_BALL if region in DEFENCE else Action.FORWARD_PASS)
    return int(Action.DRIBBLE)


class TeamBrain:
    """Per-cycle plan shared by a team's 11 agents, plus a little memory."""

    def __init__(self, own_kicks: bool = True) -> None:
        self.own_kicks = own_kicks  # False: the back-pass memory of the team before #18 (velocity jumps only)
        self.set_play_kicker = -1
        self.last_touch = "none"  # 'our' / 'their': who last had the ball in reach
        self.our_kick_time = -100  # the last cycle a field player of ours sent a kick or tackle
        self.mode = ""
        self.mode_start = 0
        self.decision_seconds: list[float] = []
        self.prev: tuple | None = None
        self._speed_cache: dict[tuple, np.ndarray] = {}

    def _track_touch(self, v) -> None:
        """Who touched the ball last, for the back-pass rule (the goalie does not catch after a
        team-mate's kick). Ours: a field player of ours sent a kick or tackle this or last cycle (the
        team knows its own commands). Theirs: an opponent has the ball within his kickable area, or
        its velocity changed in a way the decay does not explain with an opponent nearest to it.

        Why not the velocity jump alone for our side: on the real server the ball's velocity is seen
        with noise, and jumps given to our nearest defender kept the goalie from catching any shot
        (0 catch commands in a full game against HELIOS-base)."""
        if v.ball_catcher >= 0:
            self.last_touch = "our" if v.ball_catcher < 11 else "their"
        elif self.own_kicks and self.our_kick_time >= v.time - 1:
            self.last_touch = "our"
        else:
            d = np.hypot(v.pos[11:, 0] - v.ball_pos[0], v.pos[11:, 1] - v.ball_pos[1])
            if self.own_kicks and bool((d <= v.kickable_area[11:]).any()):
                self.last_touch = "their"
            elif self.prev is not None and v.time == self.prev[0] + 1:
                _, bpos, bvel, pos = self.prev
                expected = bvel * float(v.sp.ball_decay)
                jump = float(np.hypot(*(v.ball_vel - expected)))
                if jump > 0.2 + 0.05 * float(np.hypot(*bvel)):
                    k = int(np.argmin(np.where(np.isfinite(pos[:, 0]),
                                               np.hypot(pos[:, 0] - bpos[0], pos[:, 1] - bpos[1]), np.inf)))
                    if k >= 11 or (k != 0 and not self.own_kicks):  # our goalie's own contact is no back pass
                        self.last_touch = "their" if k >= 11 else "our"
        self.prev = (v.time, v.ball_pos.copy(), v.ball_vel.copy(), v.pos.copy())

    def _speeds(self, v) -> np.ndarray:
        """The 22 players' `player_speed_max` (by their types), made once per set of types (fixed after
        kick-off, so once a game) instead of once per cycle."""
        key = tuple(v.type_list)
        speed = self._speed_cache.get(key)
        if speed is None:
            types = v.player_types
            speed = self._speed_cache[key] = np.array([types[t].player_speed_max for t in key])
        return speed

    def reach_area(self, v, speed: np.ndarray) -> np.ndarray:
        """How near the ball each player must come to have it, in the intercept race: his kickable area
        (the hook the `wary` team's brain overrides)."""
        return v.kickable_area

    def plan(self, w: WorldModel) -> dict:
        own = w.view
        cached = own.cache.get("base")
        if cached is not None:
            return cached
        truth = own.cache.get("plan_view")  # the oracle's "plan" (a diagnostic, rcss/world.py): the true world
        v = own if truth is None else truth
        if v.playmode != self.mode:
            self.mode, self.mode_start = v.playmode, v.time
            if v.playmode != "play_on":
                self.set_play_kicker = -1
        d_ball = np.hypot(v.ball_pos[0] - v.pos[:, 0], v.ball_pos[1] - v.pos[:, 1])
        kickable = d_ball <= v.kickable_area
        if kickable.any():
            k = int(np.argmin(np.where(kickable, d_ball, np.inf)))
            if self.set_play_kicker >= 0 and k != self.set_play_kicker and v.playmode == "play_on":
                self.set_play_kicker = -1
        self._track_touch(v)
        path = high.ball_path(*v.ball_pos, *v.ball_vel, float(v.sp.ball_decay))
        speed = self._speeds(v)
        cycles, idx = high.intercept_cycles(v.pos, v.body, speed, self.reach_area(v, speed), path)
        # the 22 cycles as floats (whole numbers or inf, never NaN): the minima and their first places
        # as with numpy (`min` of all-inf lists is inf, `list.index` the first minimum like argmin)
        cycle_list = cycles.tolist()
        ours = cycle_list[:11]
        if self.set_play_kicker >= 0:
            ours[self.set_play_kicker] = math.inf
        point0 = path[min(int(idx[0]), len(path) - 1)]
        if not (point0[0] < -36.0 and abs(point0[1]) < 20.0):
            ours[0] = math.inf  # the goalie intercepts only in his penalty area
        our_first = min(ours)
        chaser = ours.index(our_first) if our_first < math.inf else int(np.argmin(d_ball[:11]))
        opp_first = min(cycle_list[11:])
        kick_list = kickable.tolist()
        ours_kickable = any(kick_list[:11])
        opp_control = any(kick_list[11:]) and not ours_kickable
        defending = opp_control or (opp_first < our_first and not ours_kickable)
        field = np.array(ours)
        field[0] = math.inf
        ranked = np.argsort(field)
        order = ranked[np.isfinite(field[ranked])].tolist()  # the finite ones, nearest first
        plan = {"kickable": kickable, "ours_kickable": ours_kickable,  # one of ours has the ball in reach
                "cycles": cycles, "idx": idx, "path": path, "chaser": chaser,
                "d_ball": d_ball, "mode_age": v.time - self.mode_start, "opp_first": opp_first,
                "opp_control": opp_control, "defending": defending, "pressers": order[:2]}
        own.cache["base"] = plan
        return plan


def strategic_position(index: int, bx: float, by: float, defending: bool = False) -> tuple[float, float]:
    """The formation position of player `index` for the ball at (bx, by); `defending` (the opponents
    have the ball) gives a compact block goal-side of the ball instead of the 4-3-3 that follows it."""
    if defending:
        hx, hy = _DEF_HOME[index]
        lo, hi = DEF_X_RANGE[index]
        x = _clip(hx + DEF_FOLLOW_X * (bx + 10.0), lo, hi)
        if 1 <= index <= 7:
            x = min(x, bx - 3.0) if bx > -44.0 else x
            x = max(x, lo)
        if 1 <= index <= 4:  # the back line holds at the line DEF_LINE_X unless the ball is deeper
            x = max(x, min(DEF_LINE_X, bx))
        y = _clip(hy * DEF_NARROW + DEF_FOLLOW_Y * by, -31.0, 31.0)
        return x, y
    hx, hy = _HOME[index]
    lo, hi = X_RANGE[index]
    x = _clip(hx + BALL_FOLLOW_X * bx, lo, hi)
    y = _clip(hy + BALL_FOLLOW_Y * by, -31.0, 31.0)
    return x, y


def _clip(value: float, lo: float, hi: float) -> float:
    """`float(np.clip(value, lo, hi))` for one float (NaN stays NaN), without numpy's per-call cost."""
    return min(max(value, lo), hi)


# the formation tables as Python floats: `strategic_position` runs ~40 times per cycle
_HOME = [tuple(map(float, p)) for p in HOME]
_DEF_HOME = [tuple(map(float, p)) for p in DEF_HOME]


def we_kick_off(w: WorldModel) -> bool:
    """Before a kick-off: first half the left team, second half the right; after a goal, the other."""
    if w.mode_base == "goal":
        return w.mode_side == "their"
    half = w.params.half_time_cycles
    first = (w.time // half) % 2 == 0 if half > 0 else True
    return (w.our_side == "l") == first


def set_play_kick(ctx: Context, c: Commands, corner: bool = False, w: WorldModel | None = None) -> str:
    """A set-play kick: a cross from a corner, else (with `w`: the offence planner's best safe pass)
    a pass to the least congested team-mate, else clear."""
    if corner:
        return A.cross(ctx, c)
    if w is not None and offence.set_play_pass(w, ctx.me, ctx.ball, c):
        return "kicked"
    r = T.least_congested_teammate(ctx.ego, "ahead") or T.least_congested_teammate(ctx.ego, "any")
    if r is not None:
        return high.pass_ball(ctx.me, ctx.ball, r.x, r.y, c)
    return A.clear_ball(ctx, c)


class BaseAgent:
    def __init__(self, index: int, brain: TeamBrain, selector: ActionSelector, defend: bool = True,
                 offence: bool = False) -> None:
        self.index = index
        self.brain = brain
        self.selector = selector
        self.defend = defend
        self.offence = offence
        self.held, self.held_time = 0, -100  # cycles the ball has been held in a row (offence)
        self.chase_until = -1
        self.last_catch = -100
        self.last_tackle = -100
        self.last_action: int | None = None

    # ------------------------------------------------------------------ helpers

    def home(self, index: int, bx: float, by: float, defending: bool) -> tuple[float, float]:
        """Player `index`'s formation place for the ball at (bx, by) (the hook the `formation` team's
        agent overrides): here `strategic_position`."""
        return strategic_position(index, bx, by, defending)

    def goes_for_ball(self, plan: dict) -> bool:
        """Does this field player intercept the ball (no team-mate has it, he does not press)? Here: he
        is the team's chaser in his own plan (the hook the `eager` team's agent overrides)."""
        return plan["chaser"] == self.index

    def _decide_on(self, w: WorldModel, part: str) -> WorldModel:
        """The world decision `part` ("hold", "defend") is made on: the oracle's world with the true ball
        and opponents when the player has one for it (a diagnostic, rcss/world.py), else `w`."""
        oracle = w.view.cache.get("oracle_view")
        if oracle is None or part not in w.view.cache["oracle_decisions"]:
            return w
        oracle.cache = w.view.cache  # the cycle's plan and per-cycle results stay shared
        return WorldModel(oracle, w.index)

    def _ctx(self, w: WorldModel) -> Context:
        """The action context; the team without the defending behaviour clears as before #18."""
        ctx = Context.from_world(w)
        ctx.safe_clear = self.defend
        return ctx

    def look(self, w: WorldModel, c: Commands, holder: bool) -> None:
        """Head: look at the ball, or sweep (-90, 0, 90) when holding it to see team-mates."""
        v, i = w.view, self.index
        if holder:
            target = (-90.0, 0.0, 90.0)[w.time % 3]
        else:
            (bx, by), (px, py) = v.ball_tuple[:2], v.pos_list[i]
            target = norm_deg(math.degrees(math.atan2(by - py, bx - px)) - v.body_list[i])
        target = max(-90.0, min(90.0, target))
        delta = target - float(v.neck[i])
        if abs(delta) > 1.0:
            c.turn_neck(delta)

    def search_ball(self, w: WorldModel, c: Commands) -> None:
        """The ball is not known. With a last estimate (the real server's world model keeps one), keep
        the formation place for it and sweep the head (-90 / +90 every third cycle: a wide view sees
        the whole circle in two looks); without one, turn the body to find it."""
        v, i = w.view, self.index
        last = v.cache.get("last_ball")
        if last is None or not np.isfinite(last).all() or w.playmode == "before_kick_off":
            c.turn(60.0)
            return
        me = Me.from_world(w)
        tx, ty = strategic_position(i, float(last[0]), float(last[1]))
        if i == 0:
            tx, ty = -50.0, 0.0
        move_to(me, tx, ty, c, tolerance=1.5)
        if not c.queue:
            c.turn(60.0)
        target = (-90.0, 90.0)[(w.time // 3) % 2]
        delta = target - float(v.neck[i])
        if abs(delta) > 1.0:
            c.turn_neck(delta)

    def position(self, w: WorldModel, c: Commands, me: Me, keep_away: bool = False,
                 defending: bool = False, attacking: bool = False) -> None:
        v = w.view
        bx, by = float(v.ball_pos[0]), float(v.ball_pos[1])
        tx, ty = self.home(self.index, bx, by, defending)
        if attacking and self.offence and self.index > 0:
            tx, ty = offence.support_position(w, self.index, tx, ty, X_RANGE[self.index][1])
        if keep_away:
            d = math.hypot(tx - bx, ty - by)
            if d < SET_PLAY_DISTANCE:
                ux, uy = ((tx - bx) / d, (ty - by) / d) if d > 0 else (-1.0, 0.0)
                tx, ty = bx + ux * SET_PLAY_DISTANCE, by + uy * SET_PLAY_DISTANCE
        power = 80.0 if me.stamina > 4000 else 40.0
        move_to(me, tx, ty, c, power=power, tolerance=1.5, face=(bx, by), omni=self.defend)

    def play_ball(self, w: WorldModel, ctx: Context, c: Commands, held: int) -> tuple[offence.Option, str]:
        """The holder's kick for the team with the planner (`offence.play_ball`; the hook the `keeper`
        team's agent overrides)."""
        return offence.play_ball(w, ctx, c, held)

    def hold_ball(self, w: WorldModel, c: Commands) -> None:
        started = _time.perf_counter()
        ctx = self._ctx(w)
        if self.offence:
            self.held = self.held + 1 if self.held_time == w.time - 1 else 0
            self.held_time = w.time
            opt, status = self.play_ball(w, ctx, c, self.held)
            if opt.kind != "hold":
                self.held_time = -100
            self.brain.decision_seconds.append(_time.perf_counter() - started)
            self.last_action = None
            self.chase_until = w.time + CHASE_OWN_BALL if opt.kind == "dribble" and status == "kicked" else -1
            return
        attrs = compute_attributes(ctx.ego)
        action = int(self.selector(attrs, ctx.ego))
        self.brain.decision_seconds.append(_time.perf_counter() - started)
        self.last_action = action
        status = A.execute(action, ctx, c)
        if action in (Action.DRIBBLE, Action.OUTPLAY_OPPONENT) and status == "kicked":
            self.chase_until = w.time + CHASE_OWN_BALL
        else:
            self.chase_until = -1

    # ------------------------------------------------------------------ the cycle

    def act(self, w: WorldModel, c: Commands) -> None:
        self._act(w, c)
        if self.index != 0:
            for q in c.queue:  # a kick or tackle sent (a loop: cheaper than `any` over a generator)
                if isinstance(q, tuple) and q[0] in ("kick", "tackle"):
                    self.brain.our_kick_time = max(self.brain.our_kick_time, w.time)
                    break

    def _act(self, w: WorldModel, c: Commands) -> None:
        pm = w.playmode
        if pm == "time_over":
            return
        i = self.index
        me = Me.from_world(w)
        if pm == "before_kick_off" or w.mode_base == "goal":
            self.kick_off_position(w, c, me)
            return
        if math.isnan(w.ball[0]):
            self.search_ball(w, c)
            return
        plan = self.brain.plan(w)
        if 0 <= w.time - self.last_tackle < int(w.params.tackle_cycles):
            self.look(w, c, False)  # a tackle freezes the body for tackle_cycles: body commands are ignored
            return
        if i == 0:
            self.goalie(w, c, me, plan)
            self.look(w, c, False)
            return
        kickable = bool(plan["kickable"][i])
        if pm != "play_on":
            self.set_play(w, c, me, plan, kickable)
            self.look(w, c, False)
            return
        if kickable and self.brain.set_play_kicker != i:
            self.hold_ball(self._decide_on(w, "hold"), c)
            self.look(w, c, True)
            return
        mate_has_ball = plan["ours_kickable"] and not kickable
        wd = self._decide_on(w, "defend")
        if self.defend and not mate_has_ball and self.tackle(wd, c, me, plan):
            return
        chasing = self.chase_until >= w.time and not mate_has_ball
        pressers = plan["pressers"]
        defending = self.defend and plan["defending"]
        if defending and i in pressers and not chasing:
            self.press(wd, c, me, plan, block=i == pressers[0])
        elif (self.goes_for_ball(plan) and not mate_has_ball) or chasing:
            high.intercept(me, Ball.from_world(w), c, omni=self.defend)
        elif not (self.defend and not mate_has_ball and self.mark(wd, c, me, plan)):
            self.chase_until = -1
            self.position(w, c, me, defending=defending, attacking=plan["ours_kickable"])
        self.look(w, c, False)

    def tackle(self, w: WorldModel, c: Commands, me: Me, plan: dict) -> bool:
        """Tackle the ball away when an opponent has (or gets first) the ball and the server's failure
        probability `(x/tackle_dist)^e + (|y|/tackle_width)^e` (ball in my body frame) is small.
        The tackle drives the ball forward (power falls with the angle off the body)."""
        v, i = w.view, self.index
        if not (plan["opp_control"] or plan["opp_first"] <= 1):
            return False
        sp = w.params
        rx, ry = v.ball_pos[0] - me.x, v.ball_pos[1] - me.y
        a = math.radians(me.body)
        bx, by = rx * math.cos(a) + ry * math.sin(a), -rx * math.sin(a) + ry * math.cos(a)
        if bx <= 0.0 or plan["kickable"][i]:
            return False
        e = float(sp.tackle_exponent)
        fail = (bx / float(sp.tackle_dist)) ** e + (abs(by) / float(sp.tackle_width)) ** e
        danger = math.hypot(float(v.ball_pos[0]) + 52.5, float(v.ball_pos[1])) < TACKLE_DANGER_DISTANCE
        if fail > (TACKLE_FAIL_MAX_DANGER if danger and plan["opp_control"] else TACKLE_FAIL_MAX):
            return False
        if self.defend and _charges(v, i, me):
            return False
        # away from our goal (and forward), never more than 90 deg off the body (no back tackle power)
        gx, gy = float(v.ball_pos[0]) + 52.5, float(v.ball_pos[1])
        gd = max(math.hypot(gx, gy), 1e-6)
        best, best_score = 0.0, -math.inf
        for rel in range(-90, 91, 15):
            th = math.radians(me.body + rel)
            power = 1.0 - abs(rel) / 180.0
            score = (math.cos(th) * gx / gd + math.sin(th) * gy / gd + 0.5 * math.cos(th)) * power
            if score > best_score:
                best, best_score = float(rel), score
        c.tackle(best)
        self.last_tackle = w.time
        return True

    def mark(self, w: WorldModel, c: Commands, me: Me, plan: dict) -> bool:
        """The ball in our half and not ours: the defenders and midfielders not pressing or chasing each take one opponent in
        our half (a greedy matching on the distance from their formation place that every player
        computes the same way, the opponents nearest our goal first) and stand `MARK_GAP` from him
        goal-side and a little ball-side, where a pass to him or his run at our goal passes by.

        Why: read from real games against HELIOS-base, its forwards took passes and shot unchallenged
        12-20 m out while our back line stood 5 m deeper than them (goals from 10-20 m, 27 shots a game).
        """
        v, i = w.view, self.index
        bx, by = float(v.ball_pos[0]), float(v.ball_pos[1])
        last = 10 if bx < MARK_ALL_X else 7
        if bx > MARK_BALL_X or not 1 <= i <= last:
            return False
        # the places and the matching are the same for every marker of the team this cycle: made once,
        # kept in the view
        key = ("mark", tuple(plan["pressers"]))
        cached = v.cache.get(key)
        if cached is None:
            homes = {k: self.home(k, bx, by, True) for k in range(1, last + 1) if k not in plan["pressers"]}
            cached = v.cache[key] = (homes, _mark_targets(v, bx, by, homes))
        homes, targets = cached
        if i not in homes:
            return False
        target = targets.get(i)
        if target is None:
            return False
        tx, ty = mark_point(float(v.pos[target, 0]), float(v.pos[target, 1]), bx, by)
        move_to(me, tx, ty, c, tolerance=0.7, face=(bx, by), omni=True)
        return True

    def press(self, w: WorldModel, c: Commands, me: Me, plan: dict, block: bool = True) -> None:
        """The opponents have the ball: the first presser stands in the ball's way toward our goal
        (`BLOCK_GAP` in front of it), the second goes at the ball; both face it, ready to tackle."""
        v = w.view
        bx, by = float(v.ball_pos[0]), float(v.ball_pos[1])
        d_opp = np.where(np.isfinite(plan["d_ball"][11:]), plan["d_ball"][11:], np.inf)
        owner = int(np.argmin(d_opp)) + 11
        ox, oy = (float(v.vel[owner, 0]), float(v.vel[owner, 1])) if np.isfinite(d_opp).any() else (0.0, 0.0)
        if not plan["opp_control"]:
            ox, oy = float(v.ball_vel[0]), float(v.ball_vel[1])
        gx, gy = -52.5, 0.0
        d = math.hypot(gx - bx, gy - by)
        ux, uy = ((gx - bx) / d, (gy - by) / d) if d > 1e-6 else (-1.0, 0.0)
        lead = min(4.0, math.hypot(bx - me.x, by - me.y) / max(me.ptype.player_speed_max, 0.1))
        gap = BLOCK_GAP if block else 0.0
        tx, ty = bx + ux * gap + ox * lead, by + uy * gap + oy * lead
        if math.hypot(tx - me.x, ty - me.y) < 0.6:
            rel = me.angle_to(bx, by)
            if abs(rel) > 15.0:
                turn_to(me, me.body + rel, c)
            return
        move_to(me, tx, ty, c, tolerance=0.5, omni=True)

    def kick_off_position(self, w: WorldModel, c: Commands, me: Me) -> None:
        v, i = w.view, self.index
        tx, ty = KICK_OFF[i]
        if i == KICK_OFF_TAKER and we_kick_off(w):
            tx, ty = -0.6, 0.0
        if math.hypot(me.x - tx, me.y - ty) > 0.3:
            c.move(float(tx), float(ty))
        else:
            rel = me.angle_to(float(v.ball_pos[0]), float(v.ball_pos[1]))
            if abs(rel) > 5.0:
                turn_to(me, me.body + rel, c)

    def set_play(self, w: WorldModel, c: Commands, me: Me, plan: dict, kickable: bool) -> None:
        v, i = w.view, self.index
        base = w.mode_base
        if w.mode_side != "our":  # their set play: mark in our half, else the defensive block (#18)
            if self.defend and float(v.ball_pos[0]) < MARK_BALL_X and self.mark(w, c, me, plan):
                return
            self.position(w, c, me, keep_away=True, defending=self.defend)
            return
        if base == "goal_kick" or v.ball_catcher >= 0:
            self.position(w, c, me)  # the goalie takes these
            return
        d = plan["d_ball"][1:11]
        taker = KICK_OFF_TAKER if base == "kick_off" else int(np.argmin(d)) + 1
        if i != taker or self.brain.set_play_kicker >= 0:
            self.position(w, c, me)
            return
        if not kickable:
            move_to(me, float(v.ball_pos[0]), float(v.ball_pos[1]), c, tolerance=0.7 * me.kickable_area)
            return
        if plan["mode_age"] < (2 if base == "kick_off" else SET_PLAY_WAIT):
            rel = me.angle_to(52.5, 0.0)
            if abs(rel) > 10.0:
                turn_to(me, me.body + rel, c)
            return
        ctx = self._ctx(w)
        set_play_kick(ctx, c, corner=base == "corner_kick", w=w if self.offence else None)
        self.brain.set_play_kicker = i

    def goalie(self, w: WorldModel, c: Commands, me: Me, plan: dict) -> None:
        v = w.view
        pm = w.playmode
        bx, by = float(v.ball_pos[0]), float(v.ball_pos[1])
        ball = Ball.from_world(w)
        if w.ball_caught_by_me:
            if plan["mode_age"] >= GOALIE_HOLD:
                set_play_kick(self._ctx(w), c, w=w if self.offence else None)
                self.brain.set_play_kicker = 0
            return
        own_set_play = pm != "play_on" and w.mode_side == "our"
        kickable = bool(plan["kickable"][0])
        if own_set_play and (w.mode_base == "goal_kick" or plan["d_ball"][0] <= min(plan["d_ball"][1:11])):
            if self.brain.set_play_kicker == 0:
                self.guard_goal(w, c, me)
            elif not kickable:
                move_to(me, bx, by, c, tolerance=0.7 * me.kickable_area)
            elif plan["mode_age"] >= SET_PLAY_WAIT:
                set_play_kick(self._ctx(w), c, w=w if self.offence else None)
                self.brain.set_play_kicker = 0
            return
        if pm != "play_on":
            self.guard_goal(w, c, me)
            return
        d = math.hypot(bx - me.x, by - me.y)
        in_area = bx < -36.0 and abs(by) < 20.0
        if in_area and d <= CATCH_REACH and self.brain.last_touch != "our" \
                and w.time - self.last_catch > int(w.params.catch_ban_cycle):
            rel = me.angle_to(bx, by)
            if abs(rel) > float(w.params.max_catch_angle):  # behind him: turn first, catch next cycle
                turn_to(me, me.body + rel, c)
                return
            self.last_catch = w.time
            c.catch(rel)
            return
        if kickable and self.brain.set_play_kicker != 0:
            ctx = self._ctx(w)
            if T.least_congested_teammate(ctx.ego, "ahead", min_free=T.VERY_FREE_RADIUS) is not None:
                A.forward_pass(ctx, c)
            else:
                A.clear_ball(ctx, c)
            return
        if self.save_shot(w, c, me, ball):
            return
        if plan["chaser"] == 0:
            high.intercept(me, ball, c, omni=self.defend)
            return
        self.guard_goal(w, c, me)

    def save_shot(self, w: WorldModel, c: Commands, me: Me, ball: Ball) -> bool:
        """A ball on its way into our goal: go to the first point of its path I can reach within catch
        reach, dashing in that direction at once (v19's dash takes a direction: sideways at
        `side_dash_rate`) or turning first when that is sooner."""
        sp = w.params
        decay = float(sp.ball_decay)
        x, y, vx, vy = ball.x, ball.y, ball.vx, ball.vy
        if vx >= -0.3:
            return False
        path = []
        for _ in range(25):
            x, y = x + vx, y + vy
            vx, vy = vx * decay, vy * decay
            path.append((x, y))
            if x < -52.5:
                break
        if path[-1][0] >= -52.5 or abs(path[-1][1]) > GOAL_HALF + 1.5:
            return False
        reach = CATCH_REACH * 0.95
        best = None
        nearest, short_min = None, math.inf  # the point he gets nearest to, when none is in reach
        for k, (px, py) in enumerate(path, start=1):
            if px < -52.5 - 0.3:
                break
            dist = math.hypot(px - me.x, py - me.y) - reach
            if dist <= 0.0:
                best = (k, px, py, False)
                break
            rel = me.angle_to(px, py)
            run_now = _run_distance(me, k, rel, turn_first=False)
            if run_now >= dist:
                best = (k, px, py, False)
                break
            run_turn = _run_distance(me, k, rel, turn_first=True)
            if run_turn >= dist:
                best = (k, px, py, True)
                break
            short = dist - max(run_now, run_turn)
            if self.defend and short < short_min:
                nearest, short_min = (k, px, py, run_turn > run_now), short
        if best is None and nearest is not None:
            # out of reach: the point of the path he gets nearest to (a ball in the catch area's corner
            # or off his body still goes out), not back to the line, which widened the angle (#18)
            best = nearest
        if best is None:  # out of reach: at least go for the point where it crosses the line
            px, py = path[-1]
            best = (len(path), -52.0, max(-GOAL_HALF, min(GOAL_HALF, py)), False)
        _, px, py, turn_first = best
        rel = me.angle_to(px, py)
        if math.hypot(px - me.x, py - me.y) <= reach:
            return False  # the catch rule above takes it next
        if turn_first and abs(rel) > 20.0:
            turn_to(me, me.body + rel, c)
        else:
            c.dash(100.0, float(round(rel)))
        return True

    def guard_depth(self, w: WorldModel, bx: float, by: float, d: float) -> float:
        """How far out (m) the guarding goalie stands on the bisector, the ball `d` from where it meets
        the goal line: farther as the ball comes closer (the hook the `cutback` team's agent overrides)."""
        return _clip(0.1 * d + 1.0, 1.0, 4.5)

    def guard_goal(self, w: WorldModel, c: Commands, me: Me) -> None:
        """Stand on the bisector of the angle the ball sees our goal under, farther out as the ball
        comes closer (the angle to cover narrows)."""
        v = w.view
        bx, by = float(v.ball_pos[0]), float(v.ball_pos[1])
        gx = -52.5
        a1 = math.atan2(GOAL_HALF - by, gx - bx)
        a2 = math.atan2(-GOAL_HALF - by, gx - bx)
        mid = math.atan2(math.sin(a1) + math.sin(a2), math.cos(a1) + math.cos(a2))
        # where the bisector meets the goal line
        t = (gx - bx) / math.cos(mid) if abs(math.cos(mid)) > 1e-6 else 0.0
        cy = max(-GOAL_HALF, min(GOAL_HALF, by + t * math.sin(mid)))
        d = math.hypot(bx - gx, by - cy)
        r = self.guard_depth(w, bx, by, d)
        tx, ty = gx + r * (bx - gx) / max(d, 1e-6), cy + r * (by - cy) / max(d, 1e-6)
        gap = math.hypot(tx - me.x, ty - me.y)
        if not self.defend:
            move_to(me, tx, ty, c, tolerance=0.5, face=(bx, by))
            return
        body = goalie_body(me, bx, by)
        if 0.5 < gap < GOALIE_STEP and abs(me.angle_to(bx, by)) < GOALIE_BALL_OFF + 20.0:
            # a short step: dash toward it in its direction (v19), keeping the body across the shot line
            c.dash(100.0 if gap > 1.0 else 60.0, float(round(me.angle_to(tx, ty))))
            return
        fx, fy = me.x + 10.0 * math.cos(math.radians(body)), me.y + 10.0 * math.sin(math.radians(body))
        move_to(me, tx, ty, c, tolerance=0.5, face=(fx, fy))


def goalie_body(me: Me, bx: float, by: float) -> float:
    """The goalie's body direction while he guards the goal: `GOALIE_BALL_OFF` degrees off the
    direction of the ball (the side nearer his body now), not at the ball.

    Why: read from real games against HELIOS-base, 9 of 17 shots a game went in, most from 13-18 m
    in the middle while the goalie faced the ball and could reach the shot's path only with side
    dashes (v19 `side_dash_rate` 0.4: about 0.4 m/cycle) or after a turn. Across the shot line (as
    librcsc's goalies stand, body along the goal line) a forward or backward dash moves him sideways
    at the full or back-dash rate at once, and the ball stays within `max_catch_angle`."""
    ball_dir = me.body + me.angle_to(bx, by)
    a, b = norm_deg(ball_dir + GOALIE_BALL_OFF), norm_deg(ball_dir - GOALIE_BALL_OFF)
    return a if abs(norm_deg(a - me.body)) <= abs(norm_deg(b - me.body)) else b


def mark_point(ox: float, oy: float, bx: float, by: float, ball_side: float = MARK_BALL_SIDE) -> tuple[float, float]:
    """Where the marker of the opponent at (ox, oy) stands: `MARK_GAP` from him toward our goal centre
    and, weighted `ball_side` (the goal's weight is 1), toward the ball."""
    gx, gy = -52.5 - ox, 0.0 - oy
    gd = max(math.hypot(gx, gy), 1e-6)
    ux, uy = bx - ox, by - oy
    ud = max(math.hypot(ux, uy), 1e-6)
    dx, dy = gx / gd + ball_side * ux / ud, gy / gd + ball_side * uy / ud
    dd = max(math.hypot(dx, dy), 1e-6)
    return ox + MARK_GAP * dx / dd, oy + MARK_GAP * dy / dd


def zone_opponents(pos: list, goalie, bx: float, by: float) -> list[int]:
    """The opponents to mark: seen, in our zone (x < `MARK_ZONE_X`), not on the ball (3 m), not the goalie."""
    return [k for k in range(11, 22) if math.isfinite(pos[k][0]) and math.isfinite(pos[k][1])
            and pos[k][0] < MARK_ZONE_X and math.hypot(pos[k][0] - bx, pos[k][1] - by) > 3.0 and not goalie[k]]


def match_to_homes(pos: list, opps: list[int], homes: dict[int, tuple[float, float]],
                   targets: dict[int, int]) -> dict[int, int]:
    """Greedy matching into `targets` (marker -> opponent): the opponents `opps`, the nearest to our goal
    first (the most dangerous), each to the free marker whose formation place in `homes` is nearest to
    him (within `MARK_MATCH`)."""
    for o in sorted(opps, key=lambda o: math.hypot(pos[o][0] + 52.5, pos[o][1])):
        ox, oy = pos[o]
        free = [(math.hypot(ox - hx, oy - hy), k) for k, (hx, hy) in homes.items() if k not in targets]
        free = [(d, k) for d, k in free if d <= MARK_MATCH]
        if not free:
            continue
        _, k = min(free)
        targets[k] = o
    return targets


def _mark_targets(v, bx: float, by: float, homes: dict[int, tuple[float, float]]) -> dict[int, int]:
    """`BaseAgent.mark`'s greedy matching, marker -> opponent (`zone_opponents`, `match_to_homes`)."""
    pos = v.pos_list
    return match_to_homes(pos, zone_opponents(pos, v.goalie, bx, by), homes, {})


def _charges(v, i: int, me: Me) -> bool:
    """Would a tackle now be a charge? The server calls a foul (with `foul_detect_probability`, a free
    kick, in our penalty area an indirect one) when an opponent who has the ball in his kickable
    area stands between the tackler and the ball, within the two players' widths of the line to it
    (`Referee::checkFoul`; his dash and body angle also count there, which our world model does not
    know well: any such opponent counts). Real games against HELIOS-base gave two goals a game so."""
    bx, by = float(v.ball_pos[0]) - me.x, float(v.ball_pos[1]) - me.y
    ball_d = math.hypot(bx, by)
    if ball_d < 1e-6:
        return False
    ux, uy = bx / ball_d, by / ball_d
    for k in range(11, 22):
        ox, oy = float(v.pos[k, 0]), float(v.pos[k, 1])
        if not (math.isfinite(ox) and math.isfinite(oy)):
            continue
        if math.hypot(ox - float(v.ball_pos[0]), oy - float(v.ball_pos[1])) > float(v.kickable_area[k]):
            continue
        rx, ry = ox - me.x, oy - me.y
        along, across = rx * ux + ry * uy, -rx * uy + ry * ux
        if along >= 0.0 and rx * rx + ry * ry <= ball_d * ball_d and abs(across) <= CHARGE_WIDTH:
            return True
    return False


def _run_distance(me: Me, cycles: int, rel: float, turn_first: bool) -> float:
    """How far a player gets in `cycles` dashing at full power toward a direction `rel` degrees off
    his body: at once with the server's direction rate, or after one turn cycle at the full rate."""
    from soccerdecide.soccer2d.server.physics import dash_dir_rate

    sp = me.sp
    n = cycles - (1 if turn_first and abs(rel) > 20.0 else 0)
    rate = 1.0 if turn_first else dash_dir_rate(abs(rel), float(sp.side_dash_rate), float(sp.back_dash_rate))
    accel = float(sp.maxpower) * me.ptype.dash_power_rate * me.effort * rate
    v = dist = 0.0
    for _ in range(max(n, 0)):
        v = min(v + accel, me.ptype.player_speed_max)
        dist += v
        v *= me.ptype.player_decay
    return dist


class BaseTeam:
    """A team of `BaseAgent`s; `action_selector(attributes, ego) -> 1..15` chooses the holder's action.

    `defend=False` plays without the defending behaviour (no compact block, pressing, tackles,
    marking or goalie side steps: the formation follows the ball and the fastest player intercepts), as the team played
    before issue #18; the observed labeller's validation uses it (decisions there run to their
    outcome instead of being cut short by a tackle)."""

    def __init__(self, name: str = "base", action_selector: ActionSelector | None = None,
                 defend: bool = True, offence: bool | None = None) -> None:
        self.name = name
        self.offence = (action_selector is None and defend) if offence is None else offence
        self.action_selector = action_selector or base_selector
        self.defend = defend
        self.brains: list[TeamBrain] = []

    agent_class: type[BaseAgent] = BaseAgent  # a variant team's agents (`keeper`), made with the same arguments
    brain_class: type[TeamBrain] = TeamBrain  # a variant team's plan (`wary`)

    def create_agents(self, side: str) -> list[BaseAgent]:
        brain = self.brain_class(own_kicks=self.defend)
        self.brains.append(brain)
        return [self.agent_class(k, brain, self.action_selector, self.defend, self.offence) for k in range(11)]

    @property
    def decision_seconds(self) -> list[float]:
        return [s for b in self.brains for s in b.decision_seconds]
