"""The 11 playing regions of seed B (Figure 3): thirds along the pitch x three lanes, plus the two
penalty areas as regions of their own.

Coordinates are the team's own frame (attacking toward +x, y grows toward the bottom touch line,
so facing the opponent goal the left wing is y < 0). Numbering:

    defence third (x < -17.5):      1 left wing   2 centre   3 right wing
    midfield third (|x| <= 17.5):   4 left wing   5 centre   6 right wing
    attack third (x > 17.5):        7 left wing   8 centre   9 right wing
    10 our penalty area, 11 the opponent's penalty area (they take precedence over the thirds).

Lanes split the width in three (|y| <= 68/6 is the centre). Positions off the pitch count as the
nearest region on it.
"""

from __future__ import annotations

from soccerdecide.soccer2d.server.params import (
    PENALTY_AREA_LENGTH,
    PENALTY_AREA_WIDTH,
    PITCH_LENGTH,
    PITCH_WIDTH,
)

HALF_LENGTH = PITCH_LENGTH / 2.0
HALF_WIDTH = PITCH_WIDTH / 2.0
THIRD_X = PITCH_LENGTH / 6.0  # the midfield third is |x| <= 17.5
LANE_Y = PITCH_WIDTH / 6.0  # the centre lane is |y| <= 11.33
PENALTY_X = HALF_LENGTH - PENALTY_AREA_LENGTH  # 36.0
PENALTY_Y = PENALTY_AREA_WIDTH / 2.0  # 20.16

OUR_PENALTY_AREA = 10
THEIR_PENALTY_AREA = 11
DEFENCE = frozenset({1, 2, 3, OUR_PENALTY_AREA})
MIDFIELD = frozenset({4, 5, 6})
ATTACK = frozenset({7, 8, 9, THEIR_PENALTY_AREA})
WINGS = frozenset({1, 3, 4, 6, 7, 9})
REGION_NAMES = {
    1: "defence left wing", 2: "defence centre", 3: "defence right wing",
    4: "midfield left wing", 5: "midfield centre", 6: "midfield right wing",
    7: "attack left wing", 8: "attack centre", 9: "attack right wing",
    10: "our penalty area", 11: "opponent penalty area",
}


def region_of(x: float, y: float) -> int:
    """Region number 1..11 of a point in the team's own frame (see the module docstring)."""
    x = min(max(x, -HALF_LENGTH), HALF_LENGTH)
    y = min(max(y, -HALF_WIDTH), HALF_WIDTH)
    if abs(y) <= PENALTY_Y:
        if x <= -PENALTY_X:
            return OUR_PENALTY_AREA
        if x >= PENALTY_X:
            return THEIR_PENALTY_AREA
    third = 0 if x < -THIRD_X else (1 if x <= THIRD_X else 2)
    lane = 0 if y < -LANE_Y else (1 if y <= LANE_Y else 2)
    return 3 * third + lane + 1


def lane_of(region: int) -> str:
    """'left', 'centre' or 'right' ('centre' for the penalty areas)."""
    if region in (OUR_PENALTY_AREA, THEIR_PENALTY_AREA):
        return "centre"
    return ("left", "centre", "right")[(region - 1) % 3]
