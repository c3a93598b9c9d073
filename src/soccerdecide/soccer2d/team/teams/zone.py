"""A zone place in front of our goal for the base team (issue #18, seventh round): the screen.

Read from main's five full games on the real rcssserver against HELIOS-base (docs/rcss2d.md, the
sixth round): 42 of 44 goals came from within 16 m, and in 16 of them none of ours was goal-side of
the ball within 8 m of its line; in half games on other seeds (this round) the shots came from 10-18 m
in the middle, and at the shot at most one of ours (mostly none) stood on the line from the ball
to the goal. Man marking by an optimal assignment had made it worse (our markers followed the forwards
out of the block), so this is a zone place: it depends on the ball, not on the opponents.

`zone_roles`: with the opponents on the ball within `SCREEN_RANGE` of our goal centre (not deep and
wide, where the ball sees little of the goal), the nearest
field player who is neither pressing nor intercepting stands `SCREEN_GAP` in front of the ball on its
line to the goal centre (`zone_points`), facing the ball: the shot has to pass him, the goalie covers
the rest. Every player computes the roles from his own world model (separate programs on the real
server); the nearest-player choice is what two world models agree on most often.

Tried this round and not kept (half games on paired seeds, docs/rcss2d.md): a cut-back guard between
the ball and the penalty spot and a near-post guard with the ball deep and wide, markers held at the
6 m box, the first presser blocking the cut-back angle instead of the goal.
"""

from __future__ import annotations

import math

GOAL_X = -52.5
SCREEN_RANGE = 24.0  # m from our goal centre: an opponent's ball nearer than this gets a screen ...
SCREEN_GAP = 3.0  # ... this far (m) in front of it on its line to the goal centre
# ... except deep and wide (x below CORNER_X, |y| above CORNER_Y): there the block and the goalie's
# near-post position stand, and the screen would be drawn onto the goal line
CORNER_X, CORNER_Y = -36.0, 6.0


def in_screen_zone(bx: float, by: float) -> bool:
    """The ball within shooting range of our goal, not deep and wide at the corner of the area."""
    return math.hypot(bx - GOAL_X, by) < SCREEN_RANGE and not (bx < CORNER_X and abs(by) > CORNER_Y)


def zone_points(bx: float, by: float) -> list[tuple[float, float]]:
    """The zone places for the ball at (bx, by): the screen's (between the ball and the goal centre,
    `SCREEN_GAP` from the ball, at most half way) in the screen zone, else none."""
    d = math.hypot(GOAL_X - bx, by)
    if not in_screen_zone(bx, by) or d < 1e-6:
        return []
    g = min(SCREEN_GAP, 0.5 * d)
    return [(bx + g * (GOAL_X - bx) / d, by - g * by / d)]


def zone_roles(pos: list, bx: float, by: float, exclude: set[int]) -> dict[int, tuple[float, float]]:
    """Player index -> zone place: for each place in `zone_points` order, the nearest field player
    (1..10, not in `exclude`, position known) not yet given one. Empty outside the zone."""
    roles: dict[int, tuple[float, float]] = {}
    for px, py in zone_points(bx, by):
        best, best_d = -1, math.inf
        for k in range(1, 11):
            if k in exclude or k in roles:
                continue
            x, y = pos[k]
            if not (math.isfinite(x) and math.isfinite(y)):
                continue
            d = math.hypot(x - px, y - py)
            if d < best_d:
                best, best_d = k, d
        if best >= 0:
            roles[best] = (px, py)
    return roles
