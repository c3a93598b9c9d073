"""The offline trainer (port 6001): place the ball and players, change the play mode, look.

Used to set up situations on the real server, as seed A's Trainer does for the humanoid. Needs
`server::coach=true` on the server (otherwise every command answers
`(error connected_offline_coach_without_coach_mode)`).
"""

from __future__ import annotations

import time

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.server.commands import format_number
from soccerdecide.soccer2d.team.rcss.client import UdpClient, trainer_init
from soccerdecide.soccer2d.team.rcss.messages import GlobalView, Message, Ok, ServerError


class TrainerClient:
    def __init__(self, host: str = "127.0.0.1", port: int = 6001, *, version: int = 19,
                 loss_timeout: float = 2.0) -> None:
        self.client = UdpClient(host, port, loss_timeout=loss_timeout)
        self.client.wait_init(trainer_init(version))

    def _request(self, text: str, expect: str) -> Message:
        self.client.send(text)
        deadline = time.monotonic() + self.client.loss_timeout
        while time.monotonic() < deadline:
            msg = self.client.receive(deadline - time.monotonic())
            if isinstance(msg, ServerError):
                raise SoccerdecideError(f"trainer command {text} refused: {msg.text}")
            if isinstance(msg, Ok) and msg.command == expect:
                return msg
            if isinstance(msg, GlobalView) and msg.kind == "look" and expect == "look":
                return msg
        raise SoccerdecideError(f"no answer to trainer command {text}")

    def move_ball(self, x: float, y: float, vx: float | None = None, vy: float | None = None) -> None:
        vel = "" if vx is None else f" 0 {format_number(vx)} {format_number(vy or 0.0)}"
        self._request(f"(move (ball) {format_number(x)} {format_number(y)}{vel})", "move")

    def move_player(self, team: str, unum: int, x: float, y: float, body: float = 0.0) -> None:
        self._request(f"(move (player {team} {int(unum)}) {format_number(x)} {format_number(y)} "
                      f"{format_number(body)} 0 0)", "move")

    def change_mode(self, mode: str) -> None:
        self._request(f"(change_mode {mode})", "change_mode")

    def look(self) -> GlobalView:
        msg = self._request("(look)", "look")
        assert isinstance(msg, GlobalView)
        return msg

    def ear(self, on: bool) -> None:
        self._request(f"(ear {'on' if on else 'off'})", "ear")

    def eye(self, on: bool) -> None:
        self._request(f"(eye {'on' if on else 'off'})", "eye")

    def close(self) -> None:
        self.client.close()
