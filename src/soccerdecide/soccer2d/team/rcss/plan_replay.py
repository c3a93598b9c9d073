"""The team's plan on a player's own world against the plan on the server's true world, per cycle of a
recorded session (#18: what the `--oracle plan` games said is worth about three goals a game).

`replay_plan(path, "wary")` replays a session recorded with the server's fullstate on
(`soccer2d play --record DIR --ignore-fullstate`, or `ours(record=True, use_fullstate=False)`) and, at
every play_on decision cycle in which the player's own world knows the ball, makes the plan twice:
with the named team's brain on the world the player built from see, sense_body and hear, and with the
base brain on the true world. `PlanError` keeps what the plan decides with: who has the ball
(`opp_control`, `ours_kickable`), whether we are `defending`, the first intercept cycles of each side,
and whether the player is the chaser. `summarise` turns the rows into the agreement numbers the docs
quote (docs/rcss2d.md, "The thirteenth round").
"""

from __future__ import annotations

import math
import statistics
from dataclasses import dataclass
from pathlib import Path

from soccerdecide.soccer2d.team.rcss.session import replay_pairs
from soccerdecide.soccer2d.team.teams import make_team
from soccerdecide.soccer2d.team.teams.base import TeamBrain

CYCLE_CAP = 30.0  # intercept cycles above this (or none) count as this in the errors


@dataclass(frozen=True)
class PlanError:
    time: int
    saw: bool  # a see came this cycle
    ball_dist: float  # m, the player's true distance to the ball
    opp_control: tuple[bool, bool]  # (truth, built) for each of these pairs
    ours_kickable: tuple[bool, bool]
    defending: tuple[bool, bool]
    opp_first: tuple[float, float]  # cycles, capped at CYCLE_CAP
    our_first: tuple[float, float]
    chaser: tuple[bool, bool]  # the player is his plan's chaser


def _brain(team: str) -> TeamBrain:
    """A fresh plan of team kind `team` (its agents' shared brain)."""
    agents = make_team(team).create_agents("l")
    brain = getattr(agents[0], "brain", None)
    if not isinstance(brain, TeamBrain):
        raise ValueError(f"team {team!r} has no plan to replay (not a base-team kind)")
    return brain


def replay_plan(path: str | Path, team: str = "base") -> list[PlanError]:
    """Per play_on decision cycle of a recorded session: team `team`'s plan on the player's own world
    against the base plan on the true world (cycles whose own world has lost the ball are left out:
    the player then searches for it and makes no plan)."""
    built, true = _brain(team), TeamBrain()
    out: list[PlanError] = []
    for model, truth, saw in replay_pairs(path):
        if truth.playmode != "play_on" or math.isnan(model.ball_pos[0]):
            continue
        me = truth.me
        pt, pm = true.plan(truth.world_model()), built.plan(model.world_model())
        first = (min(float(pt["opp_first"]), CYCLE_CAP), min(float(pm["opp_first"]), CYCLE_CAP))
        ours = (min(float(min(pt["cycles"][:11])), CYCLE_CAP), min(float(min(pm["cycles"][:11])), CYCLE_CAP))
        out.append(PlanError(
            truth.time, saw, math.hypot(*(truth.ball_pos - truth.pos[me])),
            (bool(pt["opp_control"]), bool(pm["opp_control"])),
            (bool(pt["ours_kickable"]), bool(pm["ours_kickable"])),
            (bool(pt["defending"]), bool(pm["defending"])), first, ours,
            (pt["chaser"] == me, pm["chaser"] == me)))
    return out


def summarise(rows: list[PlanError]) -> dict[str, float]:
    """Agreement shares and the opponents' first-cycle bias (built - true, cycles) over the rows."""
    if not rows:
        raise ValueError("no play_on cycle with fullstate in the sessions")

    def share(pairs: list[tuple[bool, bool]]) -> float:
        return sum(a == b for a, b in pairs) / len(pairs)

    free = [r for r in rows if not r.opp_control[0] and not r.ours_kickable[0]]
    return {
        "cycles": float(len(rows)),
        "defending_agree": share([r.defending for r in rows]),
        "defending_missed": sum(t and not m for t, m in (r.defending for r in rows)) / len(rows),
        "defending_false": sum(m and not t for t, m in (r.defending for r in rows)) / len(rows),
        "opp_control_agree": share([r.opp_control for r in rows]),
        "chaser_agree": share([r.chaser for r in rows]),
        "opp_first_bias": statistics.fmean(m - t for t, m in (r.opp_first for r in free)) if free else 0.0,
    }
