"""Run one of our agents as a player on rcssserver: messages in, one set of commands per cycle out.

Synch mode: the server sends `(think)` when a cycle's sensing is complete and waits for `(done)`;
we act then. Real-time mode: we act on each new `sense_body` (it opens the cycle). Either way at
most one command set is sent per simulation cycle.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable
from dataclasses import dataclass

from soccerdecide.soccer2d.agent import Agent, Commands
from soccerdecide.soccer2d.commands import format_command
from soccerdecide.soccer2d.rcss.client import ServerLost, UdpClient, player_init
from soccerdecide.soccer2d.rcss.messages import Other, SenseBody
from soccerdecide.soccer2d.rcss.world import RemoteWorld


def render_commands(commands: Commands) -> str:
    """The queued commands in the server's syntax, in order."""
    return "".join(item if isinstance(item, str) else format_command(*item) for item in commands.queue)


@dataclass
class PlayerResult:
    cycles: int
    reason: str


class RemotePlayer:
    """One agent connected to the server."""

    def __init__(self, client: UdpClient, team: str, agent_factory: Callable[[RemoteWorld], Agent], *,
                 version: int = 19, goalie: bool = False) -> None:
        self.client = client
        self.team = team
        self.version = version
        self.goalie = goalie
        self.world = RemoteWorld(team)
        self._agent_factory = agent_factory
        self.agent: Agent | None = None
        self.cycles = 0

    def connect(self) -> None:
        reply = self.client.wait_init(player_init(self.team, self.version, self.goalie))
        self.world.update(reply)
        self.agent = self._agent_factory(self.world)

    @property
    def synch(self) -> bool:
        """The server runs in synch mode (server_param synch_mode): act on (think), answer (done)."""
        return bool(self.world.sp.synch_mode)

    def _act(self) -> None:
        if self.agent is None:
            return
        commands = Commands()
        self.agent.act(self.world.world_model(), commands)
        text = render_commands(commands)
        if text:
            self.client.send(text)
        self.cycles += 1

    def step(self, max_cycles: int | None = None) -> PlayerResult | None:
        """Handle one message; a result when the game is over, the server is gone, or enough cycles."""
        try:
            msg = self.client.receive()
        except ServerLost as exc:
            return PlayerResult(self.cycles, str(exc))
        if msg is None:
            return None
        self.world.update(msg)
        if self.synch:
            if isinstance(msg, Other) and msg.head == "think":
                self._act()
                self.client.send("(done)")
        elif isinstance(msg, SenseBody):  # real time: sense_body opens each cycle
            self._act()
        if self.world.playmode == "time_over":
            return PlayerResult(self.cycles, "the game is over (time_over)")
        if max_cycles is not None and self.cycles >= max_cycles:
            return PlayerResult(self.cycles, f"played {self.cycles} cycles")
        return None

    def bye(self) -> None:
        with contextlib.suppress(OSError):
            self.client.send("(bye)")
        self.client.close()
