"""`scheme`: the base team whose ball holder follows seed B's supervision scheme (`soccer2d.team.scheme`)."""

from __future__ import annotations

from soccerdecide.soccer2d.team.scheme import scheme_selector
from soccerdecide.soccer2d.team.teams.base import BaseTeam


class SchemeTeam(BaseTeam):
    def __init__(self, name: str = "scheme") -> None:
        super().__init__(name, action_selector=scheme_selector)
