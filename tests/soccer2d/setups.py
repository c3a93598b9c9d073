"""Controlled set-ups for the 2D team's actions: our chosen players run the base team's agents with a
fixed ball-holder action, everybody else stands off the pitch; the opponents stand still."""

from __future__ import annotations

import math

from soccerdecide.soccer2d.server.match import Match
from soccerdecide.soccer2d.team.teams.base import BaseAgent, TeamBrain

from .helpers import Idle, IdleTeam

OFF_PITCH_Y = 45.0


class ActionTeam:
    """Agents `active` play the base team with `action` as the ball holder's choice; others idle."""

    def __init__(self, action: int, active: set[int], name: str = "ours") -> None:
        self.name = name
        self.action = int(action)
        self.active = active
        self.agents: list = []

    def create_agents(self, side: str) -> list:
        brain = TeamBrain()
        self.agents = [BaseAgent(k, brain, lambda attrs, ego: self.action) if k in self.active else Idle()
                       for k in range(11)]
        return self.agents


def setup(action: int, seed: int, ours: dict[int, tuple[float, float, float]],
          theirs: dict[int, tuple[float, float, float]] | None = None, ball: tuple[float, float] = (0.0, 0.0),
          noise: bool = True) -> Match:
    """A match in play_on with our players `ours` {index: (x, y, body)} and opponents `theirs`
    (indices 0..10 of the right team, given in the left team's frame); the ball at rest at `ball`."""
    m = Match(ActionTeam(action, set(ours)), IdleTeam("opp"), seed=seed, noise=noise, kick_off_wait=1)
    m.cycle()
    m.ref.change_play_mode("play_on")
    phys = m.phys
    theirs = theirs or {}
    for k in range(11):
        x, y, b = ours.get(k, (-50.0 + 4.0 * k, -OFF_PITCH_Y, 0.0))
        phys.place_player(k, x, y, b)
        x, y, b = theirs.get(k, (6.0 + 4.0 * k, OFF_PITCH_Y, 180.0))
        phys.place_player(11 + k, x, y, b)
        phys.neck[k] = phys.neck_next[k] = 0.0
    phys.place_ball(*ball)
    return m


def run_until(m: Match, cond, cycles: int) -> bool:
    for _ in range(cycles):
        m.cycle()
        if cond(m):
            return True
    return False


def kickable_by(m: Match, i: int) -> bool:
    return bool(m.phys.ball_kickable(i))


def ball_distance_to(m: Match, x: float, y: float) -> float:
    return math.hypot(m.phys.ball_pos[0] - x, m.phys.ball_pos[1] - y)
