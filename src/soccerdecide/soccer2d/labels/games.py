"""Play seeded games between registered teams and report what the team checks need.

`play_game` returns the score, for every kick-off how many cycles the ball took to leave the centre
circle (a stuck team never gets it out), the wall time and the ball holders' decision times
(attributes + action choice, for teams built on `teams.base`).
"""

from __future__ import annotations

import math
import time as _time
from dataclasses import dataclass, field

from soccerdecide.soccer2d.server.match import Match
from soccerdecide.soccer2d.server.params import KICK_OFF_CLEAR_DISTANCE
from soccerdecide.soccer2d.team.teams import make_teams

STUCK_LIMIT = 100  # cycles: the ball must leave the centre circle this soon after a kick-off


@dataclass
class GameReport:
    left: str
    right: str
    seed: int
    score: tuple[int, int]
    cycles: int
    wall_seconds: float
    kick_off_escape: list[int] = field(default_factory=list)  # cycles per kick-off (inf: never)
    decision_seconds: dict[str, list[float]] = field(default_factory=dict)  # per team name
    agent_errors: int = 0

    @property
    def stuck_kick_offs(self) -> int:
        return sum(1 for c in self.kick_off_escape if c > STUCK_LIMIT)


def play_game(left: str, right: str, seed: int, cycles: int | None = None, noise: bool = True,
              view_cone: bool = False) -> GameReport:
    """One game (full length unless `cycles`) between team specs `left` and `right`."""
    lt, rt = make_teams(left, right)
    m = Match(lt, rt, seed=seed, noise=noise, view_cone=view_cone)
    limit = cycles if cycles is not None else m.sp.half_time_cycles * int(m.sp.nr_normal_halfs)
    started = _time.perf_counter()
    escapes: list[int] = []
    kick_off_at: int | None = None
    while not m.over and m.time < limit:
        m.cycle()
        pm = m.playmode
        if pm.startswith("kick_off_") and kick_off_at is None:
            kick_off_at = m.time
        if kick_off_at is not None and math.hypot(*m.phys.ball_pos) > KICK_OFF_CLEAR_DISTANCE:
            escapes.append(m.time - kick_off_at)
            kick_off_at = None
    if kick_off_at is not None and m.time - kick_off_at > STUCK_LIMIT:
        escapes.append(m.time - kick_off_at)
    wall = _time.perf_counter() - started
    decisions = {t.name: list(getattr(t, "decision_seconds", [])) for t in (lt, rt)}
    return GameReport(lt.name, rt.name, seed, m.score, m.time, wall, escapes, decisions, m.agent_errors)


def scheme_vs_base(seed: int, cycles: int | None = None) -> GameReport:
    """Scheme team against base team; the scheme team plays left for odd seeds, right for even ones."""
    left, right = ("scheme", "base") if seed % 2 else ("base", "scheme")
    return play_game(left, right, seed=seed, cycles=cycles)
