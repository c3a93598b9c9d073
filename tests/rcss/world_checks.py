"""Shared checks of the world model against the server's fullstate (recorded or live sessions)."""

from __future__ import annotations

import math

import numpy as np

from soccerdecide.soccer2d.team.rcss.session import CycleError


def q(values, p: float) -> float:
    v = [x for x in values if not math.isnan(x)]
    assert v, "no values"
    return float(np.percentile(v, p))


def check_pose_holds(errors: list[CycleError]) -> None:
    """The own pose is right on every cycle, with or without a see; the ball near the player too."""
    play = [e for e in errors if e.playmode == "play_on"]
    seen = [e for e in play if e.saw]
    unseen = [e for e in play if not e.saw]
    assert len(seen) >= 50 and len(unseen) >= 30, (len(seen), len(unseen))
    for group in (seen, unseen):
        assert q([e.pos for e in group], 50) < 0.1 and q([e.pos for e in group], 95) < 0.4
        assert q([e.neck for e in group], 100) <= 1.0  # sense_body says the neck (whole degrees)
    assert q([e.body for e in seen], 50) < 1.5 and q([e.body for e in seen], 95) < 4.0
    # between sees the body comes from the turns sent (the server adds up to 10 % noise to a turn)
    assert q([e.body for e in unseen], 50) < 2.0 and q([e.body for e in unseen], 95) < 15.0
    near = [e.ball_pos for e in play if e.ball_dist < 5.0]
    if len(near) >= 10:
        assert q(near, 50) < 0.3, q(near, 50)
    assert q([e.ball_pos for e in play], 50) < 1.5
    assert q([e.players for e in play], 50) < 1.5
