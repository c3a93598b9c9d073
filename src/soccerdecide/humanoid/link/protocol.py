"""`Link`: what the MuJoCo world needs of its connection to rcsssmj (the in-process and the TCP link)."""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from soccerdecide.humanoid.link.messages import DROP_Z, Perception


@runtime_checkable
class Link(Protocol):
    """What the MuJoCo world needs of its connection to rcsssmj; `InProcessLink` and `TcpLink` are the two."""

    def first_perception(self) -> Perception:
        """The perception the simulator sends before the first action."""
        ...

    def exchange(self, targets: np.ndarray | None) -> Perception:
        """Send one cycle's joint targets (None: hold) and return the next perception."""
        ...

    def place_robot(self, x: float, y: float, theta: float, z: float = DROP_Z) -> None:
        """Put the robot at (x, y) facing `theta`, dropped from height `z`."""
        ...

    def place_ball(self, x: float, y: float, vx: float = 0.0, vy: float = 0.0) -> None:
        """Put the ball at (x, y) with velocity (vx, vy)."""
        ...

    def close(self) -> None:
        """Release the simulator or the connection. Safe to call twice."""
        ...
