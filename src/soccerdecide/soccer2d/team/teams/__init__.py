"""Teams by name for `soccerdecide soccer2d match --left TEAM --right TEAM`.

A spec is a registered kind (`simple`), optionally with an argument after a colon (`model:PATH`, for
kinds that take one). Kinds are added with `register_team("base", factory)`; a factory takes (team name,
argument or None) and returns an object with `name` and `create_agents(side)`. `simple`, `base`,
`scheme`, `formation` (the base team with HELIOS-base's formations), `cutback` (the base team with a
cut-back guard and a goalie who keeps his line) and `keeper` (the base team with a ball holder who keeps
possession: the safest pass under pressure, else shield) and `calib` (the base team whose passes from our
third are judged by the team's own interception) and `talk` (the base team whose players, on a real server,
tell each other where the players are) and `eager` (the base team whose field players go for a ball they reach within
three cycles, as HELIOS-base's do) and `wary` (the base team whose plan counts on opponents not seen lately being
nearer the ball, as librcsc's intercept predictor does) are registered here; `model` (a trained model as the ball holder) by `engine/soccer2d.py` when
it is imported, so that this package never imports the engine.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.server.agent import Team

TeamFactory = Callable[[str, str | None], Team]
_FACTORIES: dict[str, TeamFactory] = {}


def register_team(kind: str, factory: TeamFactory) -> None:
    _FACTORIES[kind] = factory


def known_teams() -> list[str]:
    return sorted(_FACTORIES)


def make_team(spec: str, name: str | None = None) -> Team:
    kind, _, arg = spec.partition(":")
    factory = _FACTORIES.get(kind)
    if factory is None:
        raise SoccerdecideError(f"unknown team {spec!r} (known: {', '.join(known_teams())})")
    return factory(name or kind, arg or None)


def make_teams(left: str, right: str) -> tuple[Team, Team]:
    """Both teams; the same kind on both sides gets the names KIND_A and KIND_B."""
    lk, rk = left.partition(":")[0], right.partition(":")[0]
    if lk == rk:
        return make_team(left, f"{lk}_A"), make_team(right, f"{rk}_B")
    return make_team(left), make_team(right)


def _simple(name: str, arg: str | None) -> Team:
    from soccerdecide.soccer2d.team.teams.simple import SimpleTeam

    if arg:
        raise SoccerdecideError(f"team 'simple' takes no argument (got 'simple:{arg}')")
    return SimpleTeam(name)


register_team("simple", _simple)


def _base(name: str, arg: str | None) -> Team:
    from soccerdecide.soccer2d.team.teams.base import BaseTeam

    if arg:
        raise SoccerdecideError(f"team 'base' takes no argument (got 'base:{arg}')")
    return BaseTeam(name)


def _scheme(name: str, arg: str | None) -> Team:
    from soccerdecide.soccer2d.team.teams.scheme import SchemeTeam

    if arg:
        raise SoccerdecideError(f"team 'scheme' takes no argument (got 'scheme:{arg}')")
    return SchemeTeam(name)


def _made_by(module: str) -> TeamFactory:
    """The factory of a team kind whose module (`teams/<module>.py`, imported when the kind is first
    made) has its own `make(name, arg)`, which checks the argument."""

    def factory(name: str, arg: str | None) -> Team:
        return importlib.import_module(f"soccerdecide.soccer2d.team.teams.{module}").make(name, arg)

    return factory


register_team("base", _base)
register_team("scheme", _scheme)
for _kind in ("formation", "cutback", "keeper", "calib", "talk", "eager", "wary"):
    register_team(_kind, _made_by(_kind))
