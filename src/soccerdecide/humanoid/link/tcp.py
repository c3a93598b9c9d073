"""`TcpLink`: a T1 agent and a trainer (monitor) connection to a running `rcssservermj`; server addresses."""

from __future__ import annotations

import contextlib
import math
import socket
import threading

import numpy as np

from soccerdecide.errors import SoccerdecideError
from soccerdecide.humanoid.link.framing import recv_message, send_message
from soccerdecide.humanoid.link.messages import (
    BALL_RADIUS,
    DROP_Z,
    LinkError,
    Perception,
    action_message,
    parse_perception,
)


def parse_address(text: str) -> tuple[str, int, int]:
    """`host:aport[:mport]` -> (host, agent port, monitor port; default agent port + 1)."""
    parts = text.rsplit(":", 2) if text.count(":") >= 2 else text.rsplit(":", 1)
    try:
        if len(parts) == 3:
            return parts[0] or "127.0.0.1", int(parts[1]), int(parts[2])
        if len(parts) == 2:
            return parts[0] or "127.0.0.1", int(parts[1]), int(parts[1]) + 1
    except ValueError:
        pass
    raise SoccerdecideError(f"bad server address '{text}' (expected host:agent_port[:monitor_port])")


class TcpLink:
    """A T1 agent and a trainer (monitor) connection to a running `rcssservermj`."""

    def __init__(
        self,
        host: str = "127.0.0.1",
        agent_port: int = 60000,
        monitor_port: int = 60001,
        team: str = "SoccerDecide",
        unum: int = 1,
        timeout: float = 10.0,
    ) -> None:
        self.team = team
        self.unum = unum
        self.monitor_messages = 0
        self._closed = False
        try:
            self._mon = socket.create_connection((host, monitor_port), timeout=timeout)
            # rcsssmj 0.2.1 crashes its simulation thread when a player joins before the first step
            # (the audio-engine quirk): a monitor scene message proves the world has stepped.
            recv_message(self._mon)
            self._agent = socket.create_connection((host, agent_port), timeout=timeout)
        except (OSError, ConnectionError) as exc:
            self.close()
            raise LinkError(
                f"cannot connect to rcssservermj at {host}:{agent_port} (monitor {monitor_port}): "
                f"{getattr(exc, 'strerror', None) or exc}"
            ) from None
        for s in (self._mon, self._agent):
            s.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self._drain = threading.Thread(target=self._drain_monitor, name="rcsssmj-monitor-drain", daemon=True)
        self._drain.start()
        self._lock = threading.Lock()
        send_message(self._agent, f"(init T1 {team} {unum})".encode())
        self._first = self._receive()

    def _drain_monitor(self) -> None:
        """Read and discard the monitor's scene stream (the server blocks if nobody reads it)."""
        try:
            while not self._closed:
                recv_message(self._mon)
                self.monitor_messages += 1
        except (OSError, ConnectionError):
            return

    def _receive(self) -> Perception:
        try:
            return parse_perception(recv_message(self._agent))
        except (OSError, ConnectionError) as exc:
            raise LinkError(f"rcssservermj connection lost: {exc}") from None

    def first_perception(self) -> Perception:
        return self._first

    def exchange(self, targets: np.ndarray | None) -> Perception:
        try:
            send_message(self._agent, action_message(targets))
        except OSError as exc:
            raise LinkError(f"rcssservermj connection lost: {exc}") from None
        return self._receive()

    def _command(self, text: str) -> None:
        with self._lock:
            try:
                send_message(self._mon, text.encode())
            except OSError as exc:
                raise LinkError(f"rcssservermj monitor connection lost: {exc}") from None

    def place_robot(self, x: float, y: float, theta: float, z: float = DROP_Z) -> None:
        self._command(
            f"(agent (unum {self.unum}) (team {self.team}) (move {x:.4f} {y:.4f} {z:.4f} {math.degrees(theta):.3f}))"
        )

    def place_ball(self, x: float, y: float, vx: float = 0.0, vy: float = 0.0) -> None:
        self._command(f"(ball (pos {x:.4f} {y:.4f} {BALL_RADIUS:.3f}) (vel {vx:.4f} {vy:.4f} 0))")

    def close(self) -> None:
        self._closed = True
        for name in ("_agent", "_mon"):
            s = getattr(self, name, None)
            if s is not None:
                with contextlib.suppress(OSError):
                    s.shutdown(socket.SHUT_RDWR)
                with contextlib.suppress(OSError):
                    s.close()
