"""The rcsssmj agent protocol's messages: a perception parsed into `Perception` (SI units, policy
joint order), the agent's reply (`action_message`), and what a perception tells (heading, uprightness,
the ball seen through the T1's head kinematics); `LinkError` for everything a link can fail at."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from soccerdecide import sexp
from soccerdecide.errors import SoccerdecideError
from soccerdecide.humanoid.policy import JOINTS, KD, KP, MOTORS, N_JOINTS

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


def action_message(targets: np.ndarray | None) -> bytes:
    """The agent's reply: one `(<motor> q_deg 0 kp kd 0)` per joint, or `(syn)` when there is nothing to send."""
    if targets is None:
        return b"(syn)"
    deg = np.degrees(targets)
    return "".join(f"({m} {v:.3f} 0 {KP:g} {KD:g} 0)" for m, v in zip(MOTORS, deg, strict=True)).encode()
