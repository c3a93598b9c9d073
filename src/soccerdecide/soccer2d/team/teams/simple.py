"""`simple`: a plain hand-written team that plays full games with the server's commands.

Behaviour (everything in the team's own frame, attacking +x):
* before kick-off and after goals: `move` to a 4-4-2 kick-off formation (the kick-off taker next to
  the ball when the kick-off is ours), then face the ball;
* the team-mate who reaches the ball first (a vectorised interception estimate over the next 40
  cycles) chases it; when the ball is kickable: shoot at the goal side away from the keeper when
  within 27 m of goal, pass to a free team-mate ahead when pressed, otherwise dribble forward;
* set plays of ours: the nearest player takes them with a pass or a long kick (never touching the
  ball twice in a row, which the referee punishes as a free kick fault);
* everyone else holds a formation position that shifts with the ball;
* the goalie stays between ball and goal, catches balls in his penalty area and kicks them long.

It is deliberately simple: the base team with the paper's skills and actions is a later issue.
"""

from __future__ import annotations

import math

import numpy as np

from soccerdecide.angles import wrap_deg as norm_deg
from soccerdecide.soccer2d.server.agent import Commands, WorldModel

HOME = np.array([(-50.0, 0.0), (-36.0, -14.0), (-37.0, -5.0), (-37.0, 5.0), (-36.0, 14.0),
                 (-20.0, -20.0), (-22.0, -6.0), (-22.0, 6.0), (-20.0, 20.0), (-6.0, -8.0), (-6.0, 8.0)])
ATTACK_SHIFT = np.array([0.0, 0.55, 0.6, 0.6, 0.55, 0.75, 0.7, 0.7, 0.75, 0.8, 0.8])
GOAL_X = 52.5
# the same numbers as Python floats, for the per-agent reads (a list item is ~10x cheaper than an array's)
_HOME = HOME.tolist()
_ATTACK_SHIFT = ATTACK_SHIFT.tolist()
_K = np.arange(1, 41)  # the cycles ahead of the interception estimate
_K_FLOAT = _K.astype(float)


class TeamBrain:
    """Per-cycle computations shared by the 11 agents of one team (cached in the team view)."""

    def __init__(self) -> None:
        self.set_play_kicker = -1  # our last set-play kicker, barred until another player touched
        self._factor: tuple[float, np.ndarray] | None = None  # (ball decay, its 40 path factors)

    def _path_factor(self, decay: float) -> np.ndarray:
        """(1 - decay^k) / (1 - decay) for k = 1..40: where the ball is after k cycles, per unit of speed."""
        if self._factor is None or self._factor[0] != decay:
            self._factor = (decay, (1.0 - decay ** _K) / (1.0 - decay))
        return self._factor[1]

    def plan(self, world: WorldModel) -> dict:
        v = world.view
        plan = v.cache.get("simple")
        if plan is not None:
            return plan
        # ball path for the next 40 cycles
        factor = self._path_factor(float(v.sp.ball_decay))
        path = v.ball_pos[None, :] + v.ball_vel[None, :] * factor[:, None]
        pos = v.pos[:11]  # our players: only they chase (the opponents' estimates were never read)
        # (11, 40): each player's distance to each point of the path (x and y apart: (40,) against (11, 1))
        dist = np.hypot(path[:, 0] - pos[:, 0:1], path[:, 1] - pos[:, 1:2])
        # cycles to reach (1 m a cycle, x / 1.0 == x) plus 2, within k cycles
        ok = np.maximum(dist - v.kickable_area[:11, None], 0.0) + 2.0 <= _K_FLOAT
        ok[:, 39] = True  # none in time: the last point (the first True of each row, as argmax finds it)
        first = ok.argmax(axis=1)
        intercept = path[first]
        ours = first.tolist()  # the cycles as Python numbers (argmin below: the first smallest, as np.argmin)
        kickable_now = np.hypot(*(v.ball_pos - pos).T) <= v.kickable_area[:11]
        if self.set_play_kicker >= 0:
            others = np.hypot(*(v.ball_pos - v.pos).T) <= v.kickable_area
            others[self.set_play_kicker] = False
            if others.any() or world.playmode != "play_on" and world.mode_side != "our":
                self.set_play_kicker = -1
            else:
                ours[self.set_play_kicker] = 99.0
        bx, by = v.ball_tuple[:2]
        ours[0] += 0.0 if abs(by) < 20 and bx < -36 else 99.0
        chaser = ours.index(min(ours))
        plan = {"chaser": chaser, "intercept": intercept, "first": first, "kickable_now": kickable_now,
                "kickable_list": kickable_now.tolist(), "taker": None}
        v.cache["simple"] = plan
        return plan


class SimpleAgent:
    def __init__(self, index: int, brain: TeamBrain) -> None:
        self.index = index
        self.brain = brain

    # ---- low-level helpers
    def go_to(self, w: WorldModel, c: Commands, tx: float, ty: float, power: float = 100.0,
              tol: float = 1.0) -> None:
        v = w.view
        i = self.index
        x, y = v.pos_list[i]  # the state as floats (the same numbers as the arrays', read cheaply)
        dist = math.hypot(tx - x, ty - y)
        if dist < tol:
            self.face_ball(w, c)
            return
        ang = (math.degrees(math.atan2(ty - y, tx - x)) - v.body_list[i] + 180.0) % 360.0 - 180.0  # norm_deg
        limit = max(12.0, math.degrees(math.atan2(tol, dist)))
        if abs(ang) > limit:
            speed = math.hypot(*v.vel_list[i])
            c.turn(max(-180.0, min(180.0, ang * (1.0 + w.my_type.inertia_moment * speed))))
            return
        stamina = v.stamina_list[i]
        if stamina < 3000.0:
            power = min(power, 40.0)
        c.dash(power)

    def face_ball(self, w: WorldModel, c: Commands) -> None:
        v = w.view
        i = self.index
        (bx, by), (px, py) = v.ball_tuple[:2], v.pos_list[i]
        ang = (math.degrees(math.atan2(by - py, bx - px)) - v.body_list[i] + 180.0) % 360.0 - 180.0  # norm_deg
        if abs(ang) > 10.0:
            c.turn(ang)

    def kick_to(self, w: WorldModel, c: Commands, tx: float, ty: float, speed: float) -> None:
        """Kick so the ball leaves toward (tx, ty) at `speed` (power capped at 100)."""
        v = w.view
        i = self.index
        t = w.my_type
        bx, by = v.ball_pos
        d = math.hypot(tx - bx, ty - by) or 1.0
        ax = (tx - bx) / d * speed - v.ball_vel[0]
        ay = (ty - by) / d * speed - v.ball_vel[1]
        rel = v.ball_pos - v.pos[i]
        dir_diff = abs(norm_deg(math.degrees(math.atan2(rel[1], rel[0])) - v.body[i]))
        dist = math.hypot(*rel) - t.player_size - float(v.sp.ball_size)
        rate = t.kick_power_rate * (1.0 - 0.25 * dir_diff / 180.0 - 0.25 * dist / t.kickable_margin)
        power = min(100.0, math.hypot(ax, ay) / max(rate, 1e-6))
        c.kick(power, norm_deg(math.degrees(math.atan2(ay, ax)) - v.body[i]))

    # ---- decisions
    def kick_decision(self, w: WorldModel, c: Commands, set_play: bool) -> None:
        v = w.view
        i = self.index
        x, y = v.pos[i]
        opp = v.pos[11:]
        goalie = opp[np.argmax(v.goalie[11:])] if v.goalie[11:].any() else np.array([GOAL_X, 0.0])
        to_goal = math.hypot(GOAL_X - x, y)
        if to_goal < 27.0:
            gy = -5.5 if goalie[1] > 0.0 else 5.5
            self.kick_to(w, c, GOAL_X, gy, 3.0)
            return
        near = np.hypot(opp[:, 0] - x, opp[:, 1] - y).min()
        if set_play or near < 5.0:
            mates = v.pos[1:11]
            ahead = mates[:, 0] > x - 5.0
            best, best_score = None, -1e9
            for k in np.flatnonzero(ahead):
                mx, my = mates[k]
                if k + 1 == i:
                    continue
                dist = math.hypot(mx - x, my - y)
                if dist < 5.0 or dist > 35.0:
                    continue
                free = np.hypot(opp[:, 0] - mx, opp[:, 1] - my).min()
                score = free * 2.0 + mx * 0.3 - dist * 0.1
                if score > best_score:
                    best, best_score = (mx, my, dist), score
            if best is not None:
                mx, my, dist = best
                self.kick_to(w, c, mx, my, min(3.0, 0.9 + dist * 0.06))
                return
            self.kick_to(w, c, GOAL_X, -y * 0.3, 3.0)
            return
        # dribble toward goal, a little away from the nearest opponent
        self.kick_to(w, c, x + 6.0, y * 0.85, 0.9)

    def act(self, w: WorldModel, c: Commands) -> None:
        v = w.view
        i = self.index
        pm = v.playmode
        base = v.mode_base
        ours = v.mode_side == "our"
        if pm == "before_kick_off" or base == "goal":
            kickoff_ours = (pm == "before_kick_off" and self._we_kick_off(w)) or (base == "goal" and not ours)
            tx, ty = _HOME[i]
            tx = min(tx * 0.95, -1.0)
            if kickoff_ours and i == 10:
                tx, ty = -0.6, 0.0
            px, py = v.pos_list[i]
            if math.hypot(px - tx, py - ty) > 0.5:
                c.move(tx, ty)
            else:
                self.face_ball(w, c)
            return
        if pm == "time_over":
            return
        plan = self.brain.plan(w)
        if i == 0:
            self.goalie(w, c, plan)
            return
        kickable = plan["kickable_list"][i]
        set_play = pm != "play_on"
        if set_play and ours and base != "goal_kick":
            taker = plan["taker"]
            if taker is None:  # the same for the team's 10 field players: once per cycle
                taker = plan["taker"] = int(np.argmin(np.hypot(*(v.ball_pos - v.pos[1:11]).T))) + 1
            if i == taker:
                if kickable:
                    self.brain.set_play_kicker = i
                    self.kick_decision(w, c, set_play=True)
                else:
                    self.go_to(w, c, *v.ball_pos, tol=0.6)
                return
        if not set_play and plan["chaser"] == i:
            if kickable:
                self.kick_decision(w, c, set_play=False)
            else:
                tx, ty = plan["intercept"][i]
                self.go_to(w, c, tx, ty, tol=0.5)
            return
        bx, by = v.ball_tuple[:2]
        hx, hy = _HOME[i]
        tx = hx + _ATTACK_SHIFT[i] * (bx + 10.0)
        ty = hy * 0.8 + 0.25 * by
        tx = min(tx, 45.0) if i >= 5 else min(tx, 10.0)
        power = 60.0 if v.stamina_list[i] > 5000 else 30.0
        self.go_to(w, c, min(max(tx, -48.0), 48.0), min(max(ty, -32.0), 32.0), power, tol=2.0)

    def _we_kick_off(self, w: WorldModel) -> bool:
        # first half: left kicks off; second half (time >= half time): right
        half = w.params.half_time_cycles
        first = (w.time // half) % 2 == 0 if half > 0 else True
        return (w.our_side == "l") == first

    def goalie(self, w: WorldModel, c: Commands, plan: dict) -> None:
        v = w.view
        pm = w.playmode
        bx, by = v.ball_pos
        x, y = v.pos[0]
        if w.ball_caught_by_me:
            self.kick_to(w, c, 0.0, 25.0 if y < 0 else -25.0, 3.0)
            return
        if pm in ("goal_kick_l", "goal_kick_r") and w.mode_side == "our":
            if plan["kickable_now"][0]:
                self.brain.set_play_kicker = 0
                self.kick_to(w, c, -10.0, 28.0 if by > 0 else -28.0, 3.0)
            else:
                self.go_to(w, c, bx, by, tol=0.6)
            return
        in_area = bx < -36.0 and abs(by) < 20.0
        dist = math.hypot(bx - x, by - y)
        if pm == "play_on" and in_area and dist < 1.8:
            ang = norm_deg(math.degrees(math.atan2(by - y, bx - x)) - v.body[0])
            if abs(ang) <= 90.0:  # the catch direction is bounded to [-90, 90] around the body
                c.catch(ang)
            else:
                c.turn(ang)
            return
        if plan["kickable_now"][0]:
            self.kick_to(w, c, 0.0, 30.0 if y < 0 else -30.0, 3.0)
            return
        if pm == "play_on" and plan["chaser"] == 0:
            tx, ty = plan["intercept"][0]
            self.go_to(w, c, tx, ty, tol=0.5)
            return
        ty = min(max(float(by) * 0.2, -5.0), 5.0)
        self.go_to(w, c, -50.5, ty, 100.0, tol=0.7)


class SimpleTeam:
    """The `simple` team (see module docstring)."""

    def __init__(self, name: str = "simple") -> None:
        self.name = name

    def create_agents(self, side: str) -> list[SimpleAgent]:
        brain = TeamBrain()
        return [SimpleAgent(k, brain) for k in range(11)]
