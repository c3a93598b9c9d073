"""Zone defence near our goal for the base team (issue #18, seventh round).

Read from main's five full games on the real rcssserver against HELIOS-base (docs/rcss2d.md, the
sixth round): 42 of 44 goals came from within 16 m, most after a HELIOS forward reached our byline at
the corner of the penalty area and cut the ball back to the penalty spot while our block had dropped
to x = -46 ... -50; in 16 of 44 goals none of ours was goal-side of the ball within 8 m of its line.
Man marking by an optimal assignment made it worse (our markers followed the forwards out of the
block), so this is a zone: places that depend on the ball, not on the opponents.

* `LINE_FLOOR_X`: our markers hold at the 6 m box's edge instead of following a forward onto the goal
  line (the formation's block already stops there).
* `zone_roles`: with the ball in the cut-back zone (deep and wide: `in_cutback_zone`) and the
  opponents on it, one field player (the nearest, not a presser) takes the cut-back lane between the
  ball and the penalty spot, another the near post.
* `block_direction`: the first presser stands in front of the ball toward the penalty spot (the
  cut-back angle) when the ball is in that zone, toward the goal centre elsewhere.

Every player computes the roles from his own world model (separate programs on the real server);
the nearest-player choice is what two world models agree on most often.
"""

from __future__ import annotations

import math

GOAL_X = -52.5
PENALTY_SPOT = (-41.5, 0.0)
LINE_FLOOR_X = -47.0  # the 6 m (goal-area) box's edge: the block's deepest line
CUTBACK_X = -36.0  # the ball deeper than this ...
CUTBACK_Y = 6.0  # ... and wider than this (|y|) is in the cut-back zone
CUTBACK_FRACTION = 0.5  # the cut-back guard stands this far along the ball -> penalty spot segment ...
CUTBACK_MIN_GAP = 3.0  # ... and at least this far (m) from the ball
NEAR_POST = (-50.5, 4.5)  # the near-post guard's place (y mirrored to the ball's side)
SCREEN_RANGE = 24.0  # m from our goal centre: an opponent's ball nearer than this (not in the cut-back zone) ...
SCREEN_GAP = 3.0  # ... gets a screen this far in front of it on its line to the goal centre


def in_cutback_zone(bx: float, by: float) -> bool:
    """The ball deep and wide in our half: where HELIOS's cut-backs to the penalty spot began."""
    return bx < CUTBACK_X and abs(by) > CUTBACK_Y


def block_direction(bx: float, by: float) -> tuple[float, float]:
    """Unit vector from the ball to where the first presser blocks: the penalty spot in the cut-back
    zone, else the goal centre."""
    tx, ty = PENALTY_SPOT if in_cutback_zone(bx, by) else (GOAL_X, 0.0)
    d = math.hypot(tx - bx, ty - by)
    return ((tx - bx) / d, (ty - by) / d) if d > 1e-6 else (-1.0, 0.0)


def in_screen_zone(bx: float, by: float) -> bool:
    """The ball within shooting range in front of our goal (and not in the cut-back zone)."""
    return not in_cutback_zone(bx, by) and math.hypot(bx - GOAL_X, by) < SCREEN_RANGE


def zone_points(bx: float, by: float) -> list[tuple[float, float]]:
    """The zone places for the ball at (bx, by): in the cut-back zone the cut-back guard's and the
    near-post guard's, in the screen zone the screen's (between the ball and the goal centre), else none."""
    if in_screen_zone(bx, by):
        d = math.hypot(GOAL_X - bx, by)
        g = min(SCREEN_GAP, 0.5 * d)
        return [(bx + g * (GOAL_X - bx) / d, by - g * by / d)] if d > 1e-6 else []
    if not in_cutback_zone(bx, by):
        return []
    sx, sy = PENALTY_SPOT
    d = math.hypot(sx - bx, sy - by)
    f = max(CUTBACK_FRACTION, min(1.0, CUTBACK_MIN_GAP / max(d, 1e-6)))
    cut = (bx + f * (sx - bx), by + f * (sy - by))
    post = (NEAR_POST[0], math.copysign(NEAR_POST[1], by))
    return [cut, post]


def zone_roles(pos: list, bx: float, by: float, exclude: set[int]) -> dict[int, tuple[float, float]]:
    """Player index -> zone place: for each place in `zone_points` order, the nearest field player
    (1..10, not in `exclude`, position known) not yet given one. Empty outside the zones."""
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
