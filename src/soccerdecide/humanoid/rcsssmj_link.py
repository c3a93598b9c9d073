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
"""

from __future__ import annotations

import contextlib
import logging
import math
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol, runtime_checkable

import numpy as np

from soccerdecide import sexp
from soccerdecide.errors import SoccerdecideError
from soccerdecide.humanoid.policy import FLIP, JOINTS, KD, KP, MOTORS, N_JOINTS, NOMINAL

#: Height (m) of the torso when the trainer drops a T1 (README: the policy recovers from 0.70 m).
DROP_Z = 0.70
#: Ball radius in rcsssmj 0.2.1 (m).
BALL_RADIUS = 0.11
#: Camera kinematics of the T1 model (rcsssmj 0.2.1), torso frame: head-yaw joint (z axis) at O1,
#: head-pitch joint (y axis) O2 above it, camera site O3 ahead of that; camera axes = head axes.
CAMERA_O1 = np.array([0.0625, 0.0, 0.243])
CAMERA_O2 = np.array([0.0, 0.0, 0.06185])
CAMERA_O3 = np.array([0.05, 0.0, 0.12])

_JOINT_INDEX = {name: i for i, name in enumerate(JOINTS)}


class LinkError(SoccerdecideError):
    """The simulator could not be reached, refused the robot, or the connection broke."""


@dataclass(slots=True)
class Perception:
    """One cycle's perception of the T1, in SI units (rad, rad/s) and policy joint order."""

    time: float
    play_mode: str
    quat: np.ndarray  # torso orientation (w, x, y, z), ground truth in rcsssmj
    pos: np.ndarray  # torso position (x, y, z), m, ground truth
    gyro: np.ndarray  # rad/s, torso frame
    acc: np.ndarray  # m/s^2
    q: np.ndarray  # joint angles, rad (simulator convention)
    dq: np.ndarray  # joint velocities, rad/s
    vision: bool  # a See block came with this perception
    ball_polar: tuple[float, float, float] | None  # (distance m, azimuth deg, elevation deg), camera frame
    true_ball: tuple[float, float, float] | None = None  # ground truth, in-process only


def yaw_of(quat: np.ndarray) -> float:
    """Heading (rad) of a (w, x, y, z) quaternion: rotation of the body x axis about the world z axis."""
    w, x, y, z = (float(v) for v in quat)
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def up_z(quat: np.ndarray) -> float:
    """z component of the torso's up axis: 1 upright, 0 lying (the README's fall rule uses < 0.5)."""
    _, x, y, _ = (float(v) for v in quat)
    return 1.0 - 2.0 * (x * x + y * y)


def _rotation(quat: np.ndarray) -> np.ndarray:
    w, x, y, z = (float(v) for v in quat)
    n = w * w + x * x + y * y + z * z
    s = 2.0 / n if n > 0 else 0.0
    return np.array(
        [
            [1 - s * (y * y + z * z), s * (x * y - w * z), s * (x * z + w * y)],
            [s * (x * y + w * z), 1 - s * (x * x + z * z), s * (y * z - w * x)],
            [s * (x * z - w * y), s * (y * z + w * x), 1 - s * (x * x + y * y)],
        ]
    )


def ball_from_vision(p: Perception) -> tuple[float, float] | None:
    """Field position (x, y) of the ball seen in `p` (polar, camera frame) via the T1's head kinematics."""
    if p.ball_polar is None:
        return None
    d, az, el = p.ball_polar
    az, el = math.radians(az), math.radians(el)
    v = np.array([d * math.cos(el) * math.cos(az), d * math.cos(el) * math.sin(az), d * math.sin(el)])
    yaw, pitch = float(p.q[0]), float(p.q[1])
    cy, sy, cp, sp = math.cos(yaw), math.sin(yaw), math.cos(pitch), math.sin(pitch)
    rz = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
    ry = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
    local = CAMERA_O1 + rz @ (CAMERA_O2 + ry @ (CAMERA_O3 + v))
    world = p.pos + _rotation(p.quat) @ local
    return float(world[0]), float(world[1])


# ----------------------------------------------------------------------------------------------------
# Perception messages
# ----------------------------------------------------------------------------------------------------


def parse_perception(data: bytes) -> Perception:
    """Parse one rcsssmj perception message (length prefix stripped); one-line LinkError if malformed."""
    try:
        exprs = sexp.parse_all(data)
    except sexp.SExprError as exc:
        raise LinkError(f"malformed perception: {exc}") from None
    t = math.nan
    pm = ""
    quat = pos = gyro = acc = None
    q = np.full(N_JOINTS, math.nan)
    dq = np.full(N_JOINTS, math.nan)
    vision = False
    ball = None
    try:
        for e in exprs:
            if not isinstance(e, list) or not e:
                continue
            head = e[0]
            if head == b"time":
                t = sexp.floats(sexp.child(e, b"now"))[0]
            elif head == b"GS":
                sub = sexp.child(e, b"pm")
                pm = sub[1].decode() if sub else ""
            elif head == b"quat":
                quat = np.array(sexp.floats(sexp.child(e, b"q")))
            elif head == b"pos":
                pos = np.array(sexp.floats(sexp.child(e, b"p")))
            elif head == b"GYR":
                gyro = np.radians(sexp.floats(sexp.child(e, b"rt")))
            elif head == b"ACC":
                acc = np.array(sexp.floats(sexp.child(e, b"a")))
            elif head == b"HJ":
                name = sexp.child(e, b"n")[1].decode()
                i = _JOINT_INDEX.get(name)
                if i is not None:
                    q[i] = math.radians(sexp.floats(sexp.child(e, b"ax"))[0])
                    dq[i] = math.radians(sexp.floats(sexp.child(e, b"vx"))[0])
            elif head == b"See":
                vision = True
                b = sexp.child(e, b"B")
                if b is not None:
                    d, az, el = sexp.floats(sexp.child(b, b"pol"))
                    ball = (d, az, el)
    except (TypeError, IndexError, ValueError, AttributeError) as exc:
        raise LinkError(f"malformed perception near {str(e)[:60]}: {type(exc).__name__}") from None
    if quat is None or pos is None or gyro is None or np.isnan(q).any():
        raise LinkError("perception lacks torso quat/pos/gyro or some of the 23 T1 joints (is the robot a T1?)")
    return Perception(
        time=t, play_mode=pm, quat=quat, pos=pos, gyro=gyro, acc=acc if acc is not None else np.zeros(3),
        q=q, dq=dq, vision=vision, ball_polar=ball,
    )  # fmt: skip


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


def action_message(targets: np.ndarray | None) -> bytes:
    """The agent's reply: one `(<motor> q_deg 0 kp kd 0)` per joint, or `(syn)` when there is nothing to send."""
    if targets is None:
        return b"(syn)"
    deg = np.degrees(targets)
    return "".join(f"({m} {v:.3f} 0 {KP:g} {KD:g} 0)" for m, v in zip(MOTORS, deg, strict=True)).encode()


# ----------------------------------------------------------------------------------------------------
# In-process
# ----------------------------------------------------------------------------------------------------


class InProcessLink:
    """rcsssmj's soccer simulation in this process, one T1 of team `team`, player `unum`."""

    def __init__(self, team: str = "SoccerDecide", unum: int = 1) -> None:
        try:
            from rcsssmj.games.soccer.sim.soccer_referee import SoccerReferee
            from rcsssmj.games.soccer.sim.soccer_sim import SoccerSimulation
            from rcsssmj.games.soccer.soccer_fields import create_soccer_field
            from rcsssmj.games.soccer.soccer_rules import SoccerRuleBooks, create_soccer_rule_book
            from rcsssmj.sim import perceptions as rp
            from rcsssmj.sim.actions import MotorAction
        except ImportError:
            raise LinkError(
                "the mujoco world needs rcsssmj 0.2.1, which is not installed: pip install 'soccerdecide[mujoco]'"
            ) from None
        logging.getLogger("rcsssmj").setLevel(logging.WARNING)
        self._rp = rp
        self._motor_action = MotorAction
        rules = create_soccer_rule_book(SoccerRuleBooks.SSIM.value)
        self.sim = SoccerSimulation(
            field=create_soccer_field(rules.default_field_version.value), rules=rules, referee=SoccerReferee()
        )
        if not self.sim.init():
            raise LinkError("rcsssmj could not build its soccer world")
        self.sim.step([])  # rcsssmj 0.2.1: the audio engine needs one step before players join

        class _Params:
            model_name = "T1"
            team_name = team
            player_no = unum

        # rcsssmj 0.2.1 / MuJoCo 3.5 leave uninitialised values in `ctrl` when the recompilation that adds
        # a player runs mj_forward: MuJoCo warns "Nan, Inf or huge value in CTRL" (and writes
        # MUJOCO_LOG.TXT into the working directory). That one known warning is muted; ctrl is zeroed.
        import mujoco

        previous = mujoco.get_mju_user_warning()
        muted: list[str] = []
        mujoco.set_mju_user_warning(muted.append)
        try:
            agent = self.sim.add_players([_Params()])[0]
        finally:
            mujoco.set_mju_user_warning(previous)
        if agent is None:
            raise LinkError(f"rcsssmj refused player {team} #{unum}")
        self.sim.mj_data.ctrl[:] = 0.0
        self.agent = agent
        self.team = team
        self.unum = unum
        self._prefix = agent.agent_id.prefix
        self._pending: list = []
        self._ball_radius = float(getattr(self.sim.ball, "_radius", BALL_RADIUS))

    def place_robot(self, x: float, y: float, theta: float, z: float = DROP_Z) -> None:
        """Trainer move: torso at (x, y, z) with heading theta (rad), joints reset to 0.

        In-process the drop is also made reproducible: the motors get the policy's nominal pose as
        target (not whatever the last action was) and MuJoCo's solver warm start is cleared, so the
        same placement and the same commands give the same trajectory whatever ran before.
        """
        half = theta / 2.0
        self.sim.request_place_player(self.unum, self.team, (x, y, z), (math.cos(half), 0.0, 0.0, math.sin(half)))
        self._pending = []
        for m, v in zip(MOTORS, FLIP * NOMINAL, strict=True):
            self.sim.ctrl_motor(self._prefix + m, float(v), 0.0, KP, KD, 0.0)
        self.sim.mj_data.qacc_warmstart[:] = 0.0

    def place_ball(self, x: float, y: float, vx: float = 0.0, vy: float = 0.0) -> None:
        self.sim.request_place_ball((x, y, self._ball_radius), vel=(vx, vy, 0.0))

    def exchange(self, targets: np.ndarray | None) -> Perception:
        """Apply the previous reply, queue `targets` as this cycle's reply, step 20 ms, perceive."""
        self.agent.set_actions(self._pending)
        if targets is None:
            self._pending = []
        else:
            ma = self._motor_action
            pre = self._prefix
            self._pending = [
                ma(pre + m, float(v), 0.0, KP, KD, 0.0) for m, v in zip(MOTORS, targets, strict=True)
            ]
        self.sim.step([])
        self.sim.generate_perceptions()
        return self._perception()

    def first_perception(self) -> Perception:
        self.sim.generate_perceptions()
        return self._perception()

    def _perception(self) -> Perception:
        rp = self._rp
        quat = pos = gyro = acc = None
        q = dq = None
        vision = False
        ball = None
        t = math.nan
        pm = ""
        for p in self.agent.perceptions:
            if isinstance(p, rp.JointStatePerception):
                idx = {n: i for i, n in enumerate(p.joint_names)}
                order = [idx[j] for j in JOINTS]
                q = np.radians(np.asarray(p.joint_axs, dtype=np.float64)[order])
                dq = np.radians(np.asarray(p.joint_vxs, dtype=np.float64)[order])
            elif isinstance(p, rp.OrientationPerception):
                quat = np.array([p.qw, p.qx, p.qy, p.qz], dtype=np.float64)
            elif isinstance(p, rp.PositionPerception):
                pos = np.array([p.x, p.y, p.z], dtype=np.float64)
            elif isinstance(p, rp.GyroPerception):
                gyro = np.radians([p.rx, p.ry, p.rz])
            elif isinstance(p, rp.AccelerometerPerception):
                acc = np.array([p.ax, p.ay, p.az], dtype=np.float64)
            elif isinstance(p, rp.TimePerception):
                t = float(p.time)
            elif isinstance(p, rp.VisionPerception):
                vision = True
                for o in p.obj_detections:
                    if getattr(o, "name", "") == "B":
                        ball = (float(o.distance), float(o.azimuth), float(o.inclination))
            elif hasattr(p, "play_mode"):
                pm = str(p.play_mode)
        bx, by, bz = (float(v) for v in self.sim.ball._xpos)
        return Perception(
            time=t, play_mode=pm, quat=quat, pos=pos, gyro=gyro, acc=acc, q=q, dq=dq,
            vision=vision, ball_polar=ball, true_ball=(bx, by, bz),
        )  # fmt: skip

    def close(self) -> None:
        with contextlib.suppress(Exception):
            self.sim.shutdown()


# ----------------------------------------------------------------------------------------------------
# TCP
# ----------------------------------------------------------------------------------------------------


def _recv_exact(sock: socket.socket, n: int) -> bytes:
    buf = bytearray(n)
    view = memoryview(buf)
    got = 0
    while got < n:
        k = sock.recv_into(view[got:], n - got)
        if k == 0:
            raise ConnectionError("connection closed by the server")
        got += k
    return bytes(buf)


def recv_message(sock: socket.socket) -> bytes:
    """One length-prefixed message (4-byte big-endian length, then the payload)."""
    size = int.from_bytes(_recv_exact(sock, 4), "big")
    return _recv_exact(sock, size)


def send_message(sock: socket.socket, payload: bytes) -> None:
    sock.sendall(len(payload).to_bytes(4, "big") + payload)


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


# ----------------------------------------------------------------------------------------------------
# Server process
# ----------------------------------------------------------------------------------------------------


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def server_command() -> list[str]:
    """How to run rcssservermj: the console script beside this Python, else `python -m rcsssmj`."""
    exe = Path(sys.executable).with_name("rcssservermj")
    if exe.exists():
        return [str(exe)]
    found = shutil.which("rcssservermj")
    return [found] if found else [sys.executable, "-m", "rcsssmj"]


class ServerProcess:
    """`rcssservermj --no-render --no-realtime --sync --host 127.0.0.1` on free ports, in a temp dir."""

    def __init__(self, *, host: str = "127.0.0.1", startup_timeout: float = 30.0) -> None:
        self.host = host
        self.agent_port = free_port()
        self.monitor_port = free_port()
        while self.monitor_port == self.agent_port:
            self.monitor_port = free_port()
        self.workdir = Path(tempfile.mkdtemp(prefix="rcssservermj-"))
        cmd = [
            *server_command(), "--no-render", "--no-realtime", "--sync", "--host", host,
            "--aport", str(self.agent_port), "--mport", str(self.monitor_port),
        ]  # fmt: skip
        self._log = open(self.workdir / "stdout.log", "wb")  # noqa: SIM115 (closed in stop())
        try:
            self.proc = subprocess.Popen(
                cmd, cwd=self.workdir, stdout=self._log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                start_new_session=True,
            )  # fmt: skip
        except OSError as exc:
            self._log.close()
            raise LinkError(f"cannot start rcssservermj ({exc}); install it: pip install 'soccerdecide[mujoco]'") from None
        self.pid = self.proc.pid
        deadline = time.monotonic() + startup_timeout
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                tail = (self.workdir / "stdout.log").read_text(errors="replace")[-300:]
                self.stop()
                raise LinkError(f"rcssservermj exited at start (code {self.proc.returncode}): {tail!r}")
            if self._listening(self.agent_port) and self._listening(self.monitor_port):
                return
            time.sleep(0.1)
        self.stop()
        raise LinkError(f"rcssservermj did not open ports {self.agent_port}/{self.monitor_port} in {startup_timeout} s")

    def _listening(self, port: int) -> bool:
        # The server logs 'listening' lines; a probe connection would register as an agent or monitor.
        try:
            text = (self.workdir / "console.log").read_text(errors="replace")
        except OSError:
            return False
        return f"connections on {self.host}:{port}" in text

    @property
    def address(self) -> str:
        return f"{self.host}:{self.agent_port}:{self.monitor_port}"

    def stop(self, timeout: float = 10.0) -> int | None:
        """SIGINT (the server's own clean shutdown), then SIGKILL by PID after `timeout` s."""
        if self.proc.poll() is None:
            with contextlib.suppress(ProcessLookupError):
                os.kill(self.pid, signal.SIGINT)
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                with contextlib.suppress(ProcessLookupError):
                    os.kill(self.pid, signal.SIGKILL)
                self.proc.wait(5)
        with contextlib.suppress(Exception):
            self._log.close()
        shutil.rmtree(self.workdir, ignore_errors=True)
        return self.proc.returncode

    def __enter__(self) -> ServerProcess:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()
