"""`cutback`: the base team with a cut-back guard and a goalie who keeps his line (opt-in; `base` is unchanged).

Read from real games against HELIOS-base (docs/rcss2d.md, rounds four to eight of issue #18): most of
HELIOS's goals come from its wide forward reaching our byline at the corner of the penalty area and
cutting the ball back to a free team-mate at the goal area's side or the penalty spot, who shoots from
8-14 m; nobody of ours stood in the pass's lane or marked its receiver, and our goalie, coming out for a
ball HELIOS reached first, was beaten from 3-5 m. With the ball in the *cut-back zone* (deep and wide:
`in_cutback_zone`) and the opponents on it, this team changes three things, each a part that can be
chosen alone (`cutback:guard`, `cutback:goalie`; `cutback` is both):

* guard: one field player (the nearest to the place) stands `GUARD_GAP` from the ball on the cut-back
  lane (the two pressers and the chaser are then the fastest of the others: a guard three metres from
  the ball would otherwise soon be one of the two fastest and leave the lane to press), the mean direction from the ball to our penalty spot and to the
  near goal-area corner (`lane_point`): the two targets lie within a few degrees of each other as seen
  from the byline, so one player near the ball covers both;
* guard: the marking covers the receivers first (there, and whenever the opponents have the ball
  deeper than `RECEIVERS_FIRST_X`): the opponents in the receiving zone (in front of our goal,
  `in_receiving_zone`) are matched before the others, each to the nearest free marker by where he
  stands now (the block has collapsed into the area, and the formation-place matching had left the
  receiver to a marker 7-16 m away), and marked on the ball's side (in the cut-back's path), goal-side;
* goalie: he stays within `GOALIE_LINE_DEPTH` of the goal line on the bisector while the ball is in the
  zone, and (everywhere) leaves his goal for a ball only when he gets there `GOALIE_RACE_MARGIN` cycles
  before the first opponent, else he guards the goal and the fastest field player goes.

Every player computes the roles from his own world model (separate programs on the real server): the
nearest-player choices are the ones two world models agree on most often.

Measured (docs/rcss2d.md, the ninth round): the parts do what they are built for (the lane held about
twice as often as by `base`, the goalie on his line), but over four full games against HELIOS-base the
goal difference was 2 goals a game worse than the base team's on the same seeds, with more shots
against; so this stays an opt-in kind.
"""

from __future__ import annotations

import math

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.server.agent import Commands, WorldModel
from soccerdecide.soccer2d.team.skills.intermediate import move_to
from soccerdecide.soccer2d.team.skills.low import Me
from soccerdecide.soccer2d.team.teams import base as B

PENALTY_SPOT = (-41.5, 0.0)
GOAL_AREA_CORNER = (-47.0, 9.16)  # y mirrored to the ball's side
CUTBACK_X = -36.0  # the ball deeper than this ...
CUTBACK_Y = 9.0  # ... and wider than this (|y|) is in the cut-back zone
GUARD_GAP = 3.0  # m from the ball along the cut-back lane
RECEIVE_X, RECEIVE_Y = -36.0, 12.0  # opponents deeper than this and within |y| of this receive cut-backs
RECEIVER_BALL_SIDE = 1.5  # weight of the ball's direction in a receiver's marking side (the goal's: 1)
RECEIVER_MATCH = 20.0  # m: a receiver's marker comes from at most this far (where he stands now)
# the receivers-first marking also while the opponents have the ball deeper than this (not only in the
# cut-back zone): in a development game 3 of 5 goals came from passes from x = -36 ... -28 out wide to a
# receiver in front of our goal with none of ours within 3 m
RECEIVERS_FIRST_X = -25.0
GOALIE_LINE_DEPTH = 1.5  # m: the goalie's farthest from the goal line while the ball is in the zone
GOALIE_RACE_MARGIN = 1.0  # cycles: the goalie goes for a ball only this much before the first opponent
PARTS = {"guard", "goalie"}


def in_cutback_zone(bx: float, by: float) -> bool:
    """The ball deep and wide in our half: where HELIOS's cut-backs began."""
    return bx < CUTBACK_X and abs(by) > CUTBACK_Y


def in_receiving_zone(x: float, y: float) -> bool:
    """In front of our goal, where a cut-back's receiver shoots from (penalty spot, goal area's sides)."""
    return x < RECEIVE_X and abs(y) < RECEIVE_Y


def lane_point(bx: float, by: float) -> tuple[float, float]:
    """The cut-back guard's place: `GUARD_GAP` from the ball along the mean of the directions to our
    penalty spot and to the near goal-area corner."""
    ux = uy = 0.0
    for tx, ty in (PENALTY_SPOT, (GOAL_AREA_CORNER[0], math.copysign(GOAL_AREA_CORNER[1], by))):
        d = math.hypot(tx - bx, ty - by)
        if d > 1e-6:
            ux, uy = ux + (tx - bx) / d, uy + (ty - by) / d
    n = math.hypot(ux, uy)
    if n < 1e-6:
        return bx, by
    return bx + GUARD_GAP * ux / n, by + GUARD_GAP * uy / n


def guard_index(pos: list, bx: float, by: float, exclude: set[int]) -> int:
    """The field player (1..10, not in `exclude`, position known) nearest to the lane point, or -1."""
    px, py = lane_point(bx, by)
    best, best_d = -1, math.inf
    for k in range(1, 11):
        x, y = pos[k]
        if k in exclude or not (math.isfinite(x) and math.isfinite(y)):
            continue
        d = math.hypot(x - px, y - py)
        if d < best_d:
            best, best_d = k, d
    return best


def receiver_targets(pos: list, goalie: list, bx: float, by: float, markers: list[int],
                     homes: dict[int, tuple[float, float]]) -> dict[int, int]:
    """Marker -> opponent: the opponents in the receiving zone first (nearest the ball's lane first),
    each to the nearest free marker by where he stands (within `RECEIVER_MATCH`); then the other
    opponents of the base team's zone as `base._mark_targets` matches them (formation places)."""
    opps = B.zone_opponents(pos, goalie, bx, by)
    lx, ly = lane_point(bx, by)
    receivers = sorted((o for o in opps if in_receiving_zone(*pos[o])),
                       key=lambda o: math.hypot(pos[o][0] - lx, pos[o][1] - ly))
    targets: dict[int, int] = {}
    for o in receivers:
        ox, oy = pos[o]
        free = [(math.hypot(ox - pos[k][0], oy - pos[k][1]), k) for k in markers
                if k not in targets and math.isfinite(pos[k][0]) and math.isfinite(pos[k][1])]
        free = [(d, k) for d, k in free if d <= RECEIVER_MATCH]
        if free:
            targets[min(free)[1]] = o
    return B.match_to_homes(pos, [o for o in opps if o not in receivers], homes, targets)


def in_situation(w: WorldModel, plan: dict) -> bool:
    """In play, the opponents on the ball (or first to it), the ball in the cut-back zone."""
    v = w.view
    return w.playmode == "play_on" and plan["defending"] and in_cutback_zone(float(v.ball_pos[0]),
                                                                             float(v.ball_pos[1]))


class CutbackBrain(B.TeamBrain):
    """The base team's plan, and on top: with the guard part, in the cut-back situation the guard
    (`plan["guard"]`, -1 outside it) and the two pressers and the chaser among the others; with the
    goalie part, the goalie is the chaser only for a ball he wins."""

    def __init__(self, guard: bool, goalie_race: bool) -> None:
        super().__init__(own_kicks=True)
        self.guard = guard
        self.goalie_race = goalie_race

    def plan(self, w: WorldModel) -> dict:
        fresh = w.view.cache.get("base") is None
        plan = super().plan(w)
        if not fresh:
            return plan
        cycles = plan["cycles"].tolist()
        field = cycles[1:11]
        if self.set_play_kicker >= 1:
            field[self.set_play_kicker - 1] = math.inf  # no second touch of his own set-play kick
        if self.goalie_race and plan["chaser"] == 0 and cycles[0] + GOALIE_RACE_MARGIN > plan["opp_first"]:
            best = min(field)
            if best < math.inf:  # the fastest field player goes instead; the goalie guards the goal
                plan["chaser"] = field.index(best) + 1
        plan["guard"] = -1
        if self.guard and in_situation(w, plan):
            v = w.view
            guard = guard_index(v.pos_list, float(v.ball_pos[0]), float(v.ball_pos[1]), set())
            order = sorted((k for k in range(1, 11) if field[k - 1] < math.inf and k != guard),
                           key=lambda k: (field[k - 1], k))
            plan["guard"], plan["pressers"] = guard, order[:2]
            if plan["chaser"] == guard and order:
                plan["chaser"] = order[0]
        return plan


class CutbackAgent(B.BaseAgent):
    """A base agent with the cut-back guard and/or the goalie who keeps his line (`CutbackTeam`)."""

    def __init__(self, index: int, brain: B.TeamBrain, guard: bool, goalie_line: bool) -> None:
        super().__init__(index, brain, B.base_selector, defend=True, offence=True)
        self.guard = guard
        self.goalie_line = goalie_line

    def mark(self, w: WorldModel, c: Commands, me: Me, plan: dict) -> bool:
        """In the cut-back situation the guard goes to the lane point; there and whenever the opponents
        have the ball deeper than `RECEIVERS_FIRST_X` the others mark the receivers first
        (`receiver_targets`), on the ball's side; elsewhere the base team's marking."""
        guard = plan.get("guard", -1)
        v, i = w.view, self.index
        bx, by = float(v.ball_pos[0]), float(v.ball_pos[1])
        if not self.guard or not (guard >= 0 or (w.playmode == "play_on" and plan["defending"]
                                                 and bx < RECEIVERS_FIRST_X)):
            return super().mark(w, c, me, plan)
        if i == guard:
            tx, ty = lane_point(bx, by)
            move_to(me, tx, ty, c, tolerance=0.5, face=(bx, by), omni=True)
            return True
        key = ("cutback", tuple(plan["pressers"]), plan["chaser"], guard)
        targets = v.cache.get(key)
        if targets is None:
            busy = set(plan["pressers"]) | {plan["chaser"], guard}
            markers = [k for k in range(1, 11) if k not in busy]
            homes = {k: self.home(k, bx, by, True) for k in markers}
            targets = v.cache[key] = receiver_targets(v.pos_list, list(v.goalie), bx, by, markers, homes)
        target = targets.get(i)
        if target is None:
            return False
        ox, oy = v.pos_list[target]
        side = RECEIVER_BALL_SIDE if in_receiving_zone(ox, oy) else B.MARK_BALL_SIDE
        tx, ty = B.mark_point(ox, oy, bx, by, side)
        move_to(me, tx, ty, c, tolerance=0.7, face=(bx, by), omni=True)
        return True

    def guard_depth(self, w: WorldModel, bx: float, by: float, d: float) -> float:
        depth = super().guard_depth(w, bx, by, d)
        if self.goalie_line and w.playmode == "play_on" and in_cutback_zone(bx, by):
            return min(depth, GOALIE_LINE_DEPTH)
        return depth


class CutbackTeam(B.BaseTeam):
    """The base team with the cut-back parts `parts` (`guard`, `goalie`)."""

    def __init__(self, name: str = "cutback", parts: frozenset[str] = frozenset(PARTS)) -> None:
        super().__init__(name)
        self.parts = parts

    def create_agents(self, side: str) -> list[B.BaseAgent]:
        brain = CutbackBrain(guard="guard" in self.parts, goalie_race="goalie" in self.parts)
        self.brains.append(brain)
        return [CutbackAgent(k, brain, "guard" in self.parts, "goalie" in self.parts) for k in range(11)]


def make(name: str, arg: str | None) -> CutbackTeam:
    """The registry's factory: `cutback` (both parts), `cutback:guard` or `cutback:goalie`."""
    if arg is None:
        return CutbackTeam(name)
    if arg not in PARTS:
        raise SoccerdecideError(f"team 'cutback' takes no argument, 'guard' or 'goalie' (got 'cutback:{arg}')")
    return CutbackTeam(name, frozenset({arg}))
