"""Small teams for tests: idle (never acts) and scripted (a function per cycle)."""

from __future__ import annotations


class Idle:
    def act(self, world, commands) -> None:
        return None


class IdleTeam:
    def __init__(self, name: str) -> None:
        self.name = name

    def create_agents(self, side: str) -> list[Idle]:
        return [Idle() for _ in range(11)]


class ScriptAgent:
    def __init__(self, fn, k: int) -> None:
        self.fn, self.k = fn, k

    def act(self, world, commands) -> None:
        self.fn(self.k, world, commands)


class ScriptTeam:
    def __init__(self, name: str, fn) -> None:
        self.name, self.fn = name, fn

    def create_agents(self, side: str) -> list[ScriptAgent]:
        return [ScriptAgent(self.fn, k) for k in range(11)]
