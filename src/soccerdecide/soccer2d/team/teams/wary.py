"""`wary`: the base team whose plan counts on opponents it has not seen lately being nearer the ball (opt-in,
#18's thirteenth round).

What the games and the replays said (docs/rcss2d.md, "The thirteenth round"): against HELIOS-base the
base team concedes about three goals a game fewer when its plan (who has the ball, who reaches it
first, the chaser and the pressers) is made on the server's true world (`--oracle plan`). Replaying
recorded sessions against the server's fullstate, the plan's worst number was the opponents' intercept
cycles: on our players' own world they came out later than the truth (1.4 cycles on average, more the
longer an opponent had not been seen), and our team then believed it won races it lost (it was not
`defending` in 13 % of the cycles where the truth said it should). The errors came from the opponents'
places, not the ball's: the ball with true opponents gave the right cycles, the true ball with our
opponents did not.

An opponent last seen `count` cycles ago has had `count` cycles to run at the ball since. librcsc's
intercept predictor (`intercept_simulator_player.cpp`, `get_bonus_step`) gives such a player up to
three cycles of "bonus" steps; this team does the same in its plan's race (`BONUS_CAP`, librcsc's
number, not tuned here): the opponent's reach grows by `min(count, 3)` cycles of his top speed. The
team-mates get none (on the replays a bonus for them made the plan worse). Everything else is base's.
In an embedded game the world has no counts, so this team plays exactly as `base` there.

Measured (docs/rcss2d.md): on the replays its plan agrees with the truth's about `defending` in 85.7 %
of the cycles against base's 82.9 %; in 12 paired full games against HELIOS-base it conceded 6.92 a game
against base's 7.75 (+0.83, paired t p = 0.43): not measurably better, so it stays opt-in.
"""

from __future__ import annotations

import numpy as np

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.team.skills.high import REACH_SHARE
from soccerdecide.soccer2d.team.teams.base import BaseTeam, TeamBrain

BONUS_CAP = 3  # librcsc `get_bonus_step`: min(3, cycles since the player was seen)


class WaryBrain(TeamBrain):
    """The base plan with the unseen opponents' bonus steps in the intercept race."""

    def reach_area(self, v, speed: np.ndarray) -> np.ndarray:
        counts = v.cache.get("counts")
        if counts is None:
            return v.kickable_area
        bonus = np.minimum(BONUS_CAP, counts[11:]).astype(float)
        area = v.kickable_area.copy()
        area[11:] += bonus * speed[11:] / REACH_SHARE
        return area


class WaryTeam(BaseTeam):
    brain_class = WaryBrain


def make(name: str, arg: str | None) -> WaryTeam:
    if arg:
        raise SoccerdecideError(f"team 'wary' takes no argument (got 'wary:{arg}')")
    return WaryTeam(name)
