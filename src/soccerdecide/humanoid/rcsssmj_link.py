"""Low-level drivers of one Booster T1 in rcsssmj: in-process simulation, or TCP to `rcssservermj`.

Both links offer the same three calls, in the server's `--sync` timing (the policy was trained with
a one-cycle action delay): `exchange(targets)` sends the joint targets computed from the last
perception and returns the next perception; those targets act during the cycle after the one that
produced the returned perception, exactly as the parallel sync server applies an agent's reply.
`place_robot(x, y, theta)` and `place_ball(x, y)` are the trainer (monitor) commands; they take
effect at the end of the next simulation step.

- `InProcessLink` builds rcsssmj's `SoccerSimulation` in this process (no sockets; needs the
  `mujoco` extra; ~4x faster). rcsssmj 0.2.1 needs one `sim.step([])` before the first player is
  added (an array-shape quirk of its audio engine).
- `TcpLink` talks to a running server: it connects the monitor first and waits for its first scene
  message (a player joining before the server's first step crashes rcsssmj 0.2.1), then the agent
  port (`(init T1 team unum)`, then one reply per
  perception) and monitor port (scene messages every 2nd cycle, drained by a thread; commands
  `(ball (pos x y z))`, `(agent (unum N) (team T) (move x y z theta_deg))`). Frames are TCP messages
  prefixed by a 4-byte big-endian length.
- `ServerProcess` starts `rcssservermj --no-render --no-realtime --sync` on free loopback ports in a
  temporary working directory (it writes `console.log`) and stops it by its PID.

The concepts live in `humanoid/link/` (messages, protocol, inprocess, tcp, framing, server); this
module re-exports them under the names users import.
"""

from __future__ import annotations

from soccerdecide.humanoid.link.framing import recv_message, send_message
from soccerdecide.humanoid.link.inprocess import InProcessLink
from soccerdecide.humanoid.link.messages import (
    BALL_RADIUS,
    CAMERA_O1,
    CAMERA_O2,
    CAMERA_O3,
    DROP_Z,
    LinkError,
    Perception,
    action_message,
    ball_from_vision,
    parse_perception,
    up_z,
    yaw_of,
)
from soccerdecide.humanoid.link.protocol import Link
from soccerdecide.humanoid.link.server import ServerProcess, free_port, server_command
from soccerdecide.humanoid.link.tcp import TcpLink, parse_address

__all__ = [
    "BALL_RADIUS", "CAMERA_O1", "CAMERA_O2", "CAMERA_O3", "DROP_Z", "InProcessLink", "Link", "LinkError",
    "Perception", "ServerProcess", "TcpLink", "action_message", "ball_from_vision", "free_port",
    "parse_address", "parse_perception", "recv_message", "send_message", "server_command", "up_z", "yaw_of",
]
