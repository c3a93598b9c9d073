"""Where the referees put the ball: the pitch's areas and the moves out of them (rcssserver's static
`Referee` helpers: `truncateToPitch`, `moveOutOfPenalty`, `moveOutOfGoalArea`, `inPenaltyArea`)."""

from __future__ import annotations

from soccerdecide.soccer2d.server.params import (
    GOAL_AREA_LENGTH,
    GOAL_AREA_WIDTH,
    PENALTY_AREA_LENGTH,
    PENALTY_AREA_WIDTH,
    PITCH_LENGTH,
    PITCH_WIDTH,
)
from soccerdecide.soccer2d.server.sides import Side

LEFT, RIGHT, NEUTRAL = Side.LEFT, Side.RIGHT, Side.NEUTRAL
EPS = 1.0e-10


def truncate_to_pitch(x: float, y: float) -> tuple[float, float]:
    return (min(max(x, -PITCH_LENGTH * 0.5), PITCH_LENGTH * 0.5),
            min(max(y, -PITCH_WIDTH * 0.5), PITCH_WIDTH * 0.5))


def move_out_of_penalty(side: int, x: float, y: float) -> tuple[float, float]:
    """Out of the penalty area of `side` (NEUTRAL: both), as `Referee::moveOutOfPenalty`."""
    for s in (LEFT, RIGHT):
        if side == -s:
            continue
        inside = (x <= -PITCH_LENGTH * 0.5 + PENALTY_AREA_LENGTH if s == LEFT
                  else x >= PITCH_LENGTH * 0.5 - PENALTY_AREA_LENGTH)
        if inside and abs(y) <= PENALTY_AREA_WIDTH * 0.5:
            x = -s * (PITCH_LENGTH * 0.5 - PENALTY_AREA_LENGTH - EPS)
            y = PENALTY_AREA_WIDTH * 0.5 + EPS if y > 0 else -PENALTY_AREA_WIDTH * 0.5 - EPS
    return x, y


def move_out_of_goal_area(side: int, x: float, y: float) -> tuple[float, float]:
    """Out of the goal area of `side` (NEUTRAL: both), as `Referee::moveOutOfGoalArea`."""
    for s in (LEFT, RIGHT):
        if side == -s:
            continue
        inside = (x <= -PITCH_LENGTH * 0.5 + GOAL_AREA_LENGTH if s == LEFT
                  else x >= PITCH_LENGTH * 0.5 - GOAL_AREA_LENGTH)
        if inside and abs(y) <= GOAL_AREA_WIDTH * 0.5:
            x = -s * (PITCH_LENGTH * 0.5 - GOAL_AREA_LENGTH - EPS)
    return x, y


def in_penalty_area(side: int, x: float, y: float, ball_size: float) -> bool:
    """Ball at least partly inside the penalty area of `side` (NEUTRAL: either)."""
    half_w = PENALTY_AREA_WIDTH * 0.5 + ball_size
    if abs(y) > half_w:
        return False
    if side != RIGHT and -PITCH_LENGTH * 0.5 - ball_size <= x <= -PITCH_LENGTH * 0.5 + PENALTY_AREA_LENGTH + ball_size:
        return True
    return side != LEFT and PITCH_LENGTH * 0.5 - PENALTY_AREA_LENGTH - ball_size <= x <= PITCH_LENGTH * 0.5 + ball_size
