"""Seed B's supervision scheme (section 3.3) as code: a prioritised rule list per region and player
type, whose qualitative tests are the numeric ones of `tactics` (thresholds in docs/team2d.md).

`decide(ego)` returns a `Decision` (the action, and the rule that fired, e.g. "D2 very free team-mate
ahead"); `scheme_selector(attributes, ego)` is the ball-holder policy of the scheme team. The rules
start with the paper's published excerpt:

    if scoring prob. is very high then goalshot
    else if agent in defensive region close to our goal then
      if no opponent close and agent faces our goal then turn to opponent goal
      else if there is a very free teammate ahead then pass ball directly to this teammate
      else if trajectory to opponent goal is fairly free then dribble forward
      else clear ball

and continue in the same style for the midfield, the wings close to the opponent goal, and the
attack centre / opponent penalty area (the paper's "...").

The defensive block is the paper's, rule for rule and in its order (D1-D4), over the whole defence
third and our penalty area: read as "the defensive regions, close to our goal", as "wings close to
opponent goalie" names the attack wings. "Pass ball directly to this teammate" becomes the direct
pass the paper's categories name for it (`direct_pass_kind`). Everything else is our choice where
the paper says "...", and docs/team2d.md says why, rule by rule.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from soccerdecide.soccer2d.team import tactics as T
from soccerdecide.soccer2d.team.actions import Action, leading_pass_target, through_pass_target
from soccerdecide.soccer2d.team.attributes import player_type_of
from soccerdecide.soccer2d.team.regions import DEFENCE, MIDFIELD, THEIR_PENALTY_AREA, region_of
from soccerdecide.soccer2d.team.worldmodel import EgoWorld

CROSS_X = 30.0  # m: on a wing this close to the goal line, a cross is on (with a team-mate in the box)
SHOOT_IN_AREA = 18.0  # m: in the opponent penalty area this close to the goal, shoot before dribbling
CROWDED = 3  # opponents within CROWDED_RADIUS of me: my wing is blocked (switch wing)
CROWDED_RADIUS = 15.0
DEFENDER, MIDFIELDER, ATTACKER = 1, 2, 3


@dataclass(frozen=True)
class Decision:
    action: Action
    rule: str


def direct_pass_kind(me_type: int, receiver_unum: int, ahead: bool = True) -> Action:
    """Which of seed B's direct passes a pass from a player of `me_type` to `receiver_unum` is.

    The paper distinguishes "direct passes of an attacker and between a defensive player and a
    midfielder", and "a pass action for back passes and passes in front of the player". "Of an
    attacker" can be read as by or to one; we read it as *to* an attacker, because that is what the
    DIRECT_PASS_ATTACK action does when it is played (a pass to the least congested attacker, whoever
    passes) and how the observed labeller names such a pass: the label must mean what the action does
    (the paper: the supervisor must have "the semantics of the respective meta-level action in mind").
    So: to an attacker DIRECT_PASS_ATTACK, defender (or goalie) to midfielder DIRECT_PASS_BUILDUP, any
    other pass in front FORWARD_PASS, a pass to a team-mate behind BACK_PASS.
    """
    if not ahead:
        return Action.BACK_PASS
    rt = player_type_of(receiver_unum)
    if rt == ATTACKER:
        return Action.DIRECT_PASS_ATTACK
    if me_type in (0, DEFENDER) and rt == MIDFIELDER:
        return Action.DIRECT_PASS_BUILDUP
    return Action.FORWARD_PASS


def _far_wing_free(ego: EgoWorld) -> bool:
    side = 1.0 if ego.y >= 0 else -1.0
    return T.least_congested_teammate(ego, "any", keep=lambda x, y: y * side < -5.0 and abs(y - ego.y) >= 15.0,
                                      max_length=45.0) is not None


def decide(ego: EgoWorld) -> Decision:
    """The scheme's action for the ball holder seen through `ego`."""
    me_type = player_type_of(ego.unum, ego.goalie)
    region = region_of(ego.x, ego.y)
    if T.scoring_probability_very_high(ego):
        return Decision(Action.SHOOT, "S1 scoring probability very high")
    if region in DEFENCE:  # the paper's printed block, rule for rule
        if T.no_opponent_close(ego) and T.faces_our_goal(ego):
            return Decision(Action.TURN_TO_OPPONENT_GOAL, "D1 no opponent close and agent faces our goal")
        r = T.very_free_teammate_ahead(ego)
        if r is not None:
            return Decision(direct_pass_kind(me_type, r.unum), "D2 very free team-mate ahead")
        if T.path_to_goal_fairly_free(ego):
            return Decision(Action.DRIBBLE, "D3 path toward goal fairly free")
        return Decision(Action.CLEAR_BALL, "D4 otherwise clear ball")
    if region in MIDFIELD:
        if T.no_opponent_close(ego) and T.faces_our_goal(ego):
            return Decision(Action.TURN_TO_OPPONENT_GOAL, "M1 no opponent close and agent faces our goal")
        if T.path_to_goal_free(ego):
            return Decision(Action.DRIBBLE, "M2 path toward goal free")
        if me_type in (MIDFIELDER, ATTACKER) and through_pass_target(ego) is not None:
            return Decision(Action.THROUGH_PASS, "M3 free space behind the defensive line")
        r = T.very_free_teammate_ahead(ego)
        if r is not None:
            return Decision(direct_pass_kind(me_type, r.unum), "M4 very free team-mate ahead")
        if region != 5 and _crowded(ego) and _far_wing_free(ego):
            return Decision(Action.SWITCH_WING, "M5 own wing crowded, far wing free")
        if T.opponent_very_close(ego):
            r = T.least_congested_teammate(ego, "ahead", min_free=T.FREE_RADIUS)
            if r is not None:
                return Decision(direct_pass_kind(me_type, r.unum), "M6 opponent very close, free team-mate ahead")
            if T.path_to_goal_fairly_free(ego):
                return Decision(Action.DRIBBLE, "M7 opponent very close, path toward goal fairly free")
            if T.least_congested_teammate(ego, "behind", min_free=T.VERY_FREE_RADIUS) is not None:
                return Decision(Action.BACK_PASS, "M8 opponent very close, very free team-mate behind")
        if T.path_to_goal_fairly_free(ego):
            return Decision(Action.DRIBBLE, "M9 path toward goal fairly free")
        return Decision(Action.OUTPLAY_OPPONENT, "M10 otherwise outplay the opponent")
    # the wings of the attack third (7, 9)
    if region in (7, 9):
        if ego.x >= CROSS_X and _mate_in_box(ego):
            return Decision(Action.CROSS, "W1 wing close to the opponent goal line, team-mate in the box")
        if T.path_to_goal_free(ego):
            return Decision(Action.DRIBBLE, "W2 path toward goal free")
        if leading_pass_target(ego) is not None:
            return Decision(Action.LEADING_PASS, "W3 team-mate can run onto a leading pass")
        r = T.very_free_teammate_ahead(ego)
        if r is not None:
            return Decision(direct_pass_kind(me_type, r.unum), "W4 very free team-mate ahead")
        if T.opponent_very_close(ego):
            return Decision(Action.HOLD_BALL, "W5 opponent very close")
        return Decision(Action.DRIBBLE, "W6 otherwise dribble")
    # attack centre (8) and the opponent penalty area (11)
    if T.scoring_probability_high(ego):
        return Decision(Action.SHOOT, "A1 scoring probability high")
    if region == THEIR_PENALTY_AREA and T.distance_to_goal(ego) <= SHOOT_IN_AREA:
        return Decision(Action.SHOOT, "A2 in the penalty area close to the goal")
    if T.path_to_goal_fairly_free(ego):
        return Decision(Action.DRIBBLE, "A3 path toward goal fairly free")
    r = T.very_free_teammate_ahead(ego)
    if r is not None:
        return Decision(direct_pass_kind(me_type, r.unum), "A4 very free team-mate ahead")
    if through_pass_target(ego) is not None:
        return Decision(Action.THROUGH_PASS, "A5 free space behind the defensive line")
    if region == THEIR_PENALTY_AREA:
        return Decision(Action.SHOOT, "A6 in the penalty area: shoot")
    return Decision(Action.OUTPLAY_OPPONENT, "A7 otherwise outplay the opponent")


def _mate_in_box(ego: EgoWorld) -> bool:
    p = ego.mates.pos
    return bool(((p[:, 0] > 36.0) & (abs(p[:, 1]) < 20.16)).any()) if len(p) else False


def _crowded(ego: EgoWorld) -> bool:
    return T.opponents_near(ego, ego.x, ego.y, CROWDED_RADIUS) >= CROWDED


def scheme_selector(attributes: np.ndarray, ego: EgoWorld) -> int:
    """Ball-holder policy `(attributes, ego) -> action number` that follows the scheme."""
    return int(decide(ego).action)
