"""The view width a player asks for, cycle by cycle (synch-see mode: `see` every 1 / 2 / 3 cycles at
narrow 60 / normal 120 / wide 180 degrees).

Near the ball a player needs a fresh, precise view every cycle (narrow): interception, kicks and
dribbles are decided on positions of the current cycle. Farther away the normal width sees more of
the pitch every second cycle, for positioning and for the team-mates and opponents around. A
player that has lost the ball looks wide (180 degrees every third cycle) to find it again. The
goalie looks narrow while the ball is within `GOALIE_NARROW_BALL_DISTANCE`: a shot from 15-25 m
reaches the goal in 6-10 cycles, and a `see` every second cycle showed it a cycle late (#18).
"""

from __future__ import annotations

import math

from soccerdecide.soccer2d.server.agent import WorldModel

NARROW_BALL_DISTANCE = 12.0  # m: the ball this near (or reachable this soon) asks for narrow
GOALIE_NARROW_BALL_DISTANCE = 30.0  # m: the goalie (unum 1, index 0) sees a shot the cycle it is kicked
LOST_BALL_COUNT = 4  # cycles without the ball before looking wide


def wanted_view_width(world, wm: WorldModel) -> str:
    """'narrow', 'normal' or 'wide' for the next cycles (see the module docstring)."""
    v = wm.view
    me = v.pos[wm.index]
    if math.isnan(me[0]) or wm.playmode == "before_kick_off":
        return "normal"
    if math.isnan(v.ball_pos[0]) or getattr(world, "ball_count", 0) >= LOST_BALL_COUNT:
        return "wide"
    d = math.hypot(v.ball_pos[0] - me[0], v.ball_pos[1] - me[1])
    if d <= (GOALIE_NARROW_BALL_DISTANCE if wm.index == 0 else NARROW_BALL_DISTANCE):
        return "narrow"
    return "normal"


def choose_view_width(world, wm: WorldModel, sent_text: str) -> str | None:
    """The width to ask for now, or None when the current one is right (no command needed)."""
    want = wanted_view_width(world, wm)
    return None if want == getattr(world, "view_width_name", "normal") else want
