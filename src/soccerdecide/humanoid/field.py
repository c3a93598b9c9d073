"""Field geometry: the SimSpark 2012-2014 field of seed A (default) and rcsssmj's 7 v 7 field.

Frame: metres, origin at the centre spot, +x towards the opponent goal, +y to the left, angles
counter-clockwise from +x. The opponent goal centre is at (+length/2, 0).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from soccerdecide.errors import SoccerdecideError


@dataclass(frozen=True)
class Field:
    """A rectangular soccer field.

    `border` is the strip outside the lines where a robot may still stand (the ball is kept inside
    the lines, robots inside lines + border).
    """

    name: str
    length: float  # x extent, m
    width: float  # y extent, m
    goal_width: float  # m
    border: float = 1.0  # m

    @property
    def half_length(self) -> float:
        return self.length / 2.0

    @property
    def half_width(self) -> float:
        return self.width / 2.0

    @property
    def opp_goal(self) -> tuple[float, float]:
        """Centre of the opponent goal line, (+length/2, 0)."""
        return (self.half_length, 0.0)

    @property
    def own_goal(self) -> tuple[float, float]:
        return (-self.half_length, 0.0)

    def contains(self, x: float, y: float, margin: float = 0.0) -> bool:
        """True if (x, y) lies inside the lines, at least `margin` m from them (negative: outside allowed)."""
        return abs(x) <= self.half_length - margin and abs(y) <= self.half_width - margin

    def diagonal(self) -> float:
        return math.hypot(self.length, self.width)


#: The paper's era: SimSpark 2012-2014, 30 x 20 m, goal 2.1 m.
SIMSPARK_2012 = Field(name="simspark", length=30.0, width=20.0, goal_width=2.1, border=1.0)
#: rcsssmj's 7 v 7 field, 55 x 36 m, goal 3.66 m.
RCSSSMJ_7V7 = Field(name="rcsssmj", length=55.0, width=36.0, goal_width=3.66, border=1.5)

FIELDS: dict[str, Field] = {SIMSPARK_2012.name: SIMSPARK_2012, RCSSSMJ_7V7.name: RCSSSMJ_7V7}
DEFAULT_FIELD = SIMSPARK_2012


def get_field(name: str | Field) -> Field:
    """A field by name (`simspark` or `rcsssmj`); one-line error for anything else."""
    if isinstance(name, Field):
        return name
    try:
        return FIELDS[str(name).lower()]
    except KeyError:
        raise SoccerdecideError(f"unknown field '{name}' (expected one of: {', '.join(FIELDS)})") from None
