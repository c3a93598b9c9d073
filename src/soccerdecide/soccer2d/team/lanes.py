"""The `seedb+lanes` attribute set: seed B's 35 attributes plus how free the team-mates are and which
pass and shot lanes are open (an extension beyond seed B, issue 19).

Why: the tree over seed B's 35 attributes cannot learn the supervision scheme's pass, clearance and
outplay rules (docs/experiment2d.md, "Why the tree team is worse than its teacher"): those rules test
a team-mate's freedom and the emptiness of a lane, and the 35 give only distances and angles from *me*.
These quantities are computed from the same egocentric world model (`EgoWorld`: the visible players,
nearest first, in the team's own frame, attacking +x) the 35 use, so the player could compute them
on-line; nothing comes from server-side truth the player does not see. They are raw measurements,
not the scheme's yes/no tests (no threshold of the scheme is in them).

Candidate columns (`LANE_ATTRIBUTE_NAMES`, in this order; k = First, Second, Third visible team-mate,
as in seed B's `My...To<k>VisibleTeammate`; unknown (NaN) when that team-mate is not visible):

* `<k>VisibleTeammateFreedom` (m): distance from that team-mate to the visible opponent nearest to
  *him*, at most `FREEDOM_CAP` (also the value when no opponent is visible);
* `<k>VisibleTeammateAhead` (m): how far ahead of me he stands, his x minus mine (+ toward the
  opponent goal);
* `<k>VisibleTeammatePassLane` (cycles): the lane margin of a direct pass from the ball to him
  (`tactics.lane_margin` at the pass speed `tactics.pass_speed`: the fewest cycles by which any visible
  opponent reaches a point of the ball's path later than the ball; negative = intercepted), clipped to
  +-`MARGIN_CAP` (+cap with no opponent visible);
* `OpponentsTowardGoal` (count): visible opponents within `TOWARD_GOAL` = (20 m, 20 deg) of the
  direction from me to the centre of the opponent goal;
* `OpponentsWithin6m` (count): visible opponents within 6 m of me;
* `ShotLaneMargin` (cycles): the lane margin of a full-speed shot from the ball at the point of the
  goal line farthest from the visible goalie (`tactics.shot_margin`), clipped to +-`MARGIN_CAP`.

Which of them the `seedb+lanes` tree uses (`GROUPS`: `free` = freedom + ahead + the two counts, the 8
quantities of the diagnosis; `lanes` = the 4 lane margins) and its pruning CF are chosen on the
experiment's training games only (`experiments.soccer2d_lanes`). A model file says which columns it
uses by its feature names, so `model:PATH` computes exactly those (`attribute_names_of`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from soccerdecide.errors import ModelFileError
from soccerdecide.soccer2d.team import tactics
from soccerdecide.soccer2d.team.attributes import ATTRIBUTE_NAMES, compute_attributes
from soccerdecide.soccer2d.team.worldmodel import EgoWorld

SEEDB, SEEDB_LANES = "seedb", "seedb+lanes"
ATTRIBUTE_SETS: tuple[str, ...] = (SEEDB, SEEDB_LANES)
FREEDOM_CAP = 50.0  # m
MARGIN_CAP = 20.0  # cycles
TOWARD_GOAL = (20.0, 20.0)  # m, deg
NEAR_ME = 6.0  # m
_ORD = ("First", "Second", "Third")

FREEDOM = tuple(f"{o}VisibleTeammateFreedom" for o in _ORD)
AHEAD = tuple(f"{o}VisibleTeammateAhead" for o in _ORD)
PASS_LANE = tuple(f"{o}VisibleTeammatePassLane" for o in _ORD)
LANE_ATTRIBUTE_NAMES: tuple[str, ...] = (*FREEDOM, *AHEAD, *PASS_LANE, "OpponentsTowardGoal",
                                         "OpponentsWithin6m", "ShotLaneMargin")
#: candidate column groups of the extension (chosen on training games)
GROUPS: dict[str, tuple[str, ...]] = {
    "free": (*FREEDOM, *AHEAD, "OpponentsTowardGoal", "OpponentsWithin6m"),
    "lanes": (*PASS_LANE, "ShotLaneMargin"),
}
UNITS = {**{n: "m" for n in FREEDOM + AHEAD}, **{n: "cycles" for n in PASS_LANE}, "OpponentsTowardGoal": "count",
         "OpponentsWithin6m": "count", "ShotLaneMargin": "cycles"}
LANE_INDEX = {name: k for k, name in enumerate(LANE_ATTRIBUTE_NAMES)}


def _clip(margin: float) -> float:
    return float(min(max(margin, -MARGIN_CAP), MARGIN_CAP))


def compute_lane_attributes(ego: EgoWorld) -> np.ndarray:
    """All 12 candidate values (float64, NaN = team-mate not visible) in `LANE_ATTRIBUTE_NAMES` order."""
    a = np.full(len(LANE_ATTRIBUTE_NAMES), math.nan)
    ball_known = ego.ball_known
    sx, sy = (ego.ball_x, ego.ball_y) if ball_known else (ego.x, ego.y)
    for k in range(min(3, len(ego.mates))):
        mx, my = float(ego.mates.pos[k, 0]), float(ego.mates.pos[k, 1])
        a[k] = min(tactics.nearest_opponent_distance(ego, mx, my), FREEDOM_CAP)
        a[3 + k] = mx - ego.x
        d = math.hypot(mx - sx, my - sy)
        a[6 + k] = _clip(tactics.lane_margin(ego, sx, sy, mx, my, tactics.pass_speed(d)))
    opp = ego.opponents.pos
    if len(opp):
        rel = opp - (ego.x, ego.y)
        dist = np.hypot(rel[:, 0], rel[:, 1])
        off = np.abs((np.degrees(np.arctan2(rel[:, 1], rel[:, 0])) - tactics.direction_to_goal(ego) + 180.0)
                     % 360.0 - 180.0)
        a[9] = float(((dist <= TOWARD_GOAL[0]) & (off <= TOWARD_GOAL[1])).sum())
        a[10] = float((dist <= NEAR_ME).sum())
    else:
        a[9] = a[10] = 0.0
    if ball_known:
        a[11] = _clip(tactics.shot_margin(ego))
    return a


def extension_names(groups: Sequence[str]) -> tuple[str, ...]:
    """The extra columns of the chosen groups, in `LANE_ATTRIBUTE_NAMES` order."""
    unknown = [g for g in groups if g not in GROUPS]
    if unknown:
        raise ValueError(f"unknown lane attribute group '{unknown[0]}' (choose from {', '.join(GROUPS)})")
    chosen = {n for g in groups for n in GROUPS[g]}
    return tuple(n for n in LANE_ATTRIBUTE_NAMES if n in chosen)


def attribute_names_of(feature_names: Sequence[str], source: str) -> tuple[str, ...]:
    """The extra lane columns a model file's features name after seed B's 35 (() for seed B's set);
    a clear error for an extra feature that is not a lane attribute. (The caller checks the 35.)"""
    extra = list(feature_names)[len(ATTRIBUTE_NAMES):]
    bad = [n for n in extra if n not in LANE_INDEX]
    if bad:
        raise ModelFileError(f"{source}: model feature '{bad[0]}' is not one of the {SEEDB_LANES} attributes "
                             f"({', '.join(LANE_ATTRIBUTE_NAMES)})")
    return tuple(extra)


def columns(extra: Sequence[str]) -> np.ndarray:
    """Indices into `compute_lane_attributes`'s output of the columns `extra`."""
    return np.array([LANE_INDEX[n] for n in extra], dtype=np.int64)


def full_row(ego: EgoWorld, lane_columns: np.ndarray, attributes: np.ndarray | None = None) -> np.ndarray:
    """Seed B's 35 attributes (given or computed) followed by the lane columns `lane_columns`
    (`columns(extra)`, made once by the caller: this runs at every decision)."""
    base = compute_attributes(ego) if attributes is None else np.asarray(attributes, dtype=np.float64)
    if not len(lane_columns):
        return base
    return np.concatenate([base, compute_lane_attributes(ego)[lane_columns]])
