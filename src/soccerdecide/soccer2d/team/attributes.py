"""The 35 attributes of the ball holder (seed B, section 3.2 and Figure 4), from an `EgoWorld`.

Names follow the paper's Figure 4. Distances in metres; angles in degrees relative to the player's
body direction, in (-180, 180]. "Visible" players are those in the player's view cone (see
`worldmodel`); team-mates and opponents are sorted by distance, and the ones missing (fewer than
three visible, or the goalie not seen) are unknown values (NaN), which C4.5 handles as unknowns.

Definitions where the paper leaves a detail open (also in docs/team2d.md):
* MyPlayerType: 0 goalie, 1 defender (unum 2-5), 2 midfielder (6-8), 3 attacker (9-11): the base
  team's 4-3-3 (midfielder = 2, as `MyPlayerType = 2` in the paper's midfielder tree).
* AmIClosestToBall (0/1), ClosestTeamToBall (0 none: ball unknown; 1 ours; 2 theirs) and
  BallPossessingTeam (0 none, 1 ours, 2 theirs; the closer team when both can kick) consider the
  player and the visible players only.
* Goals are the centres of the goal lines, (-52.5, 0) ours and (52.5, 0) theirs.
* OpponentGoalieGoal{Left,Right}Corner{Distance,Angle}: distance from the opponent goalie to the
  left / right post of his goal (left as seen attacking, y = -7.01), and the direction of that
  vector (goalie -> post) relative to my body. Unknown when the goalie is not visible.
"""

from __future__ import annotations

import math

import numpy as np

from soccerdecide.data import Feature
from soccerdecide.soccer2d.server._defaults import SERVER_DEFAULTS
from soccerdecide.soccer2d.server.params import PITCH_LENGTH
from soccerdecide.soccer2d.team.regions import region_of
from soccerdecide.soccer2d.team.worldmodel import EgoWorld

GOAL_X = PITCH_LENGTH / 2.0
GOAL_POST_Y = float(SERVER_DEFAULTS["goal_width"]) / 2.0
PLAYER_TYPES = ("goalie", "defender", "midfielder", "attacker")
TEAM_VALUES = ("none", "ours", "theirs")
_ORD = ("First", "Second", "Third")

ATTRIBUTE_NAMES: tuple[str, ...] = (
    "MyPlayerType", "MyCurrentPlayingRegion", "AmIClosestToBall", "ClosestTeamToBall", "BallPossessingTeam",
    "MyDistanceToBall", "MyAngleToBall", "MyDistanceToOurGoal", "MyAngleToOurGoal",
    "MyDistanceToOpponentGoal", "MyAngleToOpponentGoal", "MyDistanceToOpponentGoalie",
    "MyAngleToOpponentGoalie",
    *[f"My{q}To{o}Visible{who}" for who in ("Teammate",) for o in _ORD for q in ("Distance", "Angle")],
    *[f"My{q}To{o}Visible{who}" for who in ("Opponent",) for o in _ORD for q in ("Distance", "Angle")],
    "BallDistanceToOurGoal", "BallAngleToOurGoal", "BallDistanceToOpponentGoal", "BallAngleToOpponentGoal",
    "OpponentGoalieGoalLeftCornerDistance", "OpponentGoalieGoalLeftCornerAngle",
    "OpponentGoalieGoalRightCornerDistance", "OpponentGoalieGoalRightCornerAngle",
    "NumberOfVisibleTeammates", "NumberOfVisibleOpponents",
)
INDEX = {name: k for k, name in enumerate(ATTRIBUTE_NAMES)}
assert len(ATTRIBUTE_NAMES) == 35


def player_type_of(unum: int, goalie: bool = False) -> int:
    """0 goalie, 1 defender (2-5), 2 midfielder (6-8), 3 attacker (9-11)."""
    if goalie or unum == 1:
        return 0
    return 1 if unum <= 5 else (2 if unum <= 8 else 3)


def _features() -> tuple[Feature, ...]:
    out = []
    discrete = {
        "MyPlayerType": PLAYER_TYPES,
        "MyCurrentPlayingRegion": tuple(str(k) for k in range(12)),
        "AmIClosestToBall": ("no", "yes"),
        "ClosestTeamToBall": TEAM_VALUES,
        "BallPossessingTeam": TEAM_VALUES,
    }
    for name in ATTRIBUTE_NAMES:
        if name in discrete:
            desc = "region 1..11 (0 unused)" if name == "MyCurrentPlayingRegion" else ""
            out.append(Feature(name, "", desc, "discrete", discrete[name]))
        elif name.startswith("NumberOf"):
            out.append(Feature(name, "count", "players in the view cone"))
        elif "Angle" in name:
            out.append(Feature(name, "deg", "relative to my body direction, (-180, 180]"))
        else:
            out.append(Feature(name, "m"))
    return tuple(out)


FEATURES: tuple[Feature, ...] = _features()


def _closest_team(ego: EgoWorld) -> tuple[int, int]:
    """(AmIClosestToBall, ClosestTeamToBall) among me and the visible players."""
    if not ego.ball_known:
        return 0, 0
    me = math.hypot(ego.ball_x - ego.x, ego.ball_y - ego.y)
    dm = np.hypot(ego.mates.pos[:, 0] - ego.ball_x, ego.mates.pos[:, 1] - ego.ball_y)
    do = np.hypot(ego.opponents.pos[:, 0] - ego.ball_x, ego.opponents.pos[:, 1] - ego.ball_y)
    best_mate = min(me, float(dm.min()) if len(dm) else math.inf)
    best_opp = float(do.min()) if len(do) else math.inf
    am_i = int(me <= best_mate and me <= best_opp)
    return am_i, (1 if best_mate <= best_opp else 2)


def _possession(ego: EgoWorld) -> int:
    if not ego.ball_known:
        return 0
    bx, by = ego.ball_x, ego.ball_y
    dm = np.hypot(ego.mates.pos[:, 0] - bx, ego.mates.pos[:, 1] - by)
    do = np.hypot(ego.opponents.pos[:, 0] - bx, ego.opponents.pos[:, 1] - by)
    me = math.hypot(bx - ego.x, by - ego.y)
    ours = [d for d, ka in zip(np.r_[me, dm], np.r_[ego.kickable_area, ego.mates.kickable_area], strict=True)
            if d <= ka]
    theirs = [d for d, ka in zip(do, ego.opponents.kickable_area, strict=True) if d <= ka]
    if ours and theirs:
        return 1 if min(ours) <= min(theirs) else 2
    return 1 if ours else (2 if theirs else 0)


def compute_attributes(ego: EgoWorld) -> np.ndarray:
    """The 35 attribute values (float64, NaN = unknown) in the order of `ATTRIBUTE_NAMES`."""
    a = np.full(35, math.nan)
    a[0] = player_type_of(ego.unum, ego.goalie)
    a[1] = region_of(ego.x, ego.y)
    a[2], a[3] = _closest_team(ego)
    a[4] = _possession(ego)
    a[5] = ego.distance_to(ego.ball_x, ego.ball_y)
    a[6] = ego.angle_to(ego.ball_x, ego.ball_y)
    a[7] = ego.distance_to(-GOAL_X, 0.0)
    a[8] = ego.angle_to(-GOAL_X, 0.0)
    a[9] = ego.distance_to(GOAL_X, 0.0)
    a[10] = ego.angle_to(GOAL_X, 0.0)
    goalie = ego.opponent_goalie
    if goalie is not None:
        a[11] = ego.distance_to(*goalie)
        a[12] = ego.angle_to(*goalie)
    for base, seen in ((13, ego.mates), (19, ego.opponents)):
        for k in range(min(3, len(seen))):
            a[base + 2 * k] = seen.dist[k]
            a[base + 2 * k + 1] = ego.angle_to(*seen.pos[k])
    if ego.ball_known:
        bx, by = ego.ball_x, ego.ball_y
        a[25] = math.hypot(-GOAL_X - bx, by)
        a[26] = ego.relative_angle(math.degrees(math.atan2(-by, -GOAL_X - bx)))
        a[27] = math.hypot(GOAL_X - bx, by)
        a[28] = ego.relative_angle(math.degrees(math.atan2(-by, GOAL_X - bx)))
    if goalie is not None:
        gx, gy = float(goalie[0]), float(goalie[1])
        for base, post_y in ((29, -GOAL_POST_Y), (31, GOAL_POST_Y)):
            a[base] = math.hypot(GOAL_X - gx, post_y - gy)
            a[base + 1] = ego.relative_angle(math.degrees(math.atan2(post_y - gy, GOAL_X - gx)))
    a[33] = len(ego.mates)
    a[34] = len(ego.opponents)
    return a


def as_dict(values: np.ndarray) -> dict[str, float]:
    return {name: float(v) for name, v in zip(ATTRIBUTE_NAMES, values, strict=True)}


UNSEEN_DISTANCE = 150.0  # m, imputed for a player not seen (beyond any distance on the field)


def impute_unknowns(X: np.ndarray, feature_names) -> np.ndarray:
    """For learners that take no unknown values (FRBCS, the MLP; C4.5 does): a player or goalie not
    seen gets the distance UNSEEN_DISTANCE and the angle 0; any other unknown value becomes 0. The
    experiment trains them this way and the `model:PATH` team consults them this way."""
    Z = np.array(X, dtype=np.float64, copy=True)
    for j, name in enumerate(feature_names):
        col = Z[..., j]
        col[np.isnan(col)] = UNSEEN_DISTANCE if "Distance" in name else 0.0
    return Z
