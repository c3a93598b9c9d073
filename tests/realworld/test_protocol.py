"""S-expressions and the rcsssmj agent protocol: perception parsing, action messages, addresses."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from soccerdecide import sexp
from soccerdecide.errors import SoccerdecideError
from soccerdecide.humanoid.policy import JOINTS, MOTORS
from soccerdecide.humanoid.rcsssmj_link import (
    LinkError,
    Perception,
    action_message,
    ball_from_vision,
    parse_address,
    parse_perception,
    up_z,
    yaw_of,
)

from .conftest import DATA


def test_sexpr_parses_nested_expressions() -> None:
    assert sexp.parse_all(b"(time (now 1.5))(B (pol 1 -2 3))") == [
        [b"time", [b"now", b"1.5"]],
        [b"B", [b"pol", b"1", b"-2", b"3"]],
    ]
    assert sexp.parse_all(b"") == []
    assert sexp.dumps([b"ball", [b"pos", 1.5, 2.0, 0.11]]) == "(ball (pos 1.5 2 0.11))"


@pytest.mark.parametrize(
    "data,message",
    [(b"(a (b 1)", "1 unclosed '(' in a 8-byte message"), (b"(a))", "unbalanced ')' at byte 3 of a 4-byte message")],
)
def test_sexpr_rejects_unbalanced(data: bytes, message: str) -> None:
    with pytest.raises(sexp.SExprError) as err:
        sexp.parse_all(data)
    assert str(err.value) == message


def _lines() -> list[bytes]:
    return (DATA / "perceptions_T1_head.txt").read_bytes().splitlines()


def test_parses_a_recorded_t1_perception() -> None:
    p = parse_perception(_lines()[0])
    assert p.time == pytest.approx(331.93)
    assert p.play_mode == "BeforeKickOff"
    np.testing.assert_allclose(p.quat, [0.707, 0.0, 0.0, -0.707])
    np.testing.assert_allclose(p.pos, [-9.0, 21.0, 0.673])
    assert p.q.shape == (23,) and p.dq.shape == (23,)
    assert not p.vision and p.ball_polar is None
    assert math.degrees(yaw_of(p.quat)) == pytest.approx(-90.0, abs=0.1)
    assert up_z(p.quat) == pytest.approx(1.0)


def test_parses_vision_with_the_ball() -> None:
    p = parse_perception(_lines()[1])
    assert p.vision
    assert p.ball_polar == (22.76, 23.31, -2.48)
    np.testing.assert_allclose(p.acc, [0.0, 0.0, 0.47])
    np.testing.assert_allclose(p.q[JOINTS.index("q_llj5")], 0.0)
    np.testing.assert_allclose(p.dq[JOINTS.index("q_llj5")], math.radians(-0.1))
    # The robot at (-9, 21) faces -y; the ball 22.7 m away, 23 deg to its left: towards the field centre.
    bx, by = ball_from_vision(p)
    assert bx == pytest.approx(-9.0 + 22.7 * math.sin(math.radians(23.31)), abs=0.3)
    assert by == pytest.approx(21.0 - 22.7 * math.cos(math.radians(23.31)), abs=0.3)


def test_ball_from_vision_inverts_the_camera_geometry() -> None:
    """A ball straight ahead of the camera at the same height maps to camera position + distance along x."""
    from soccerdecide.humanoid.rcsssmj_link import CAMERA_O1, CAMERA_O2, CAMERA_O3

    theta = math.radians(30)
    quat = np.array([math.cos(theta / 2), 0, 0, math.sin(theta / 2)])
    p = Perception(0.0, "", quat, np.array([1.0, 2.0, 0.6]), np.zeros(3), np.zeros(3), np.zeros(23), np.zeros(23),
                   True, (3.0, 0.0, 0.0))
    cam = CAMERA_O1 + CAMERA_O2 + CAMERA_O3
    bx, by = ball_from_vision(p)
    assert bx == pytest.approx(1.0 + (cam[0] + 3.0) * math.cos(theta))
    assert by == pytest.approx(2.0 + (cam[0] + 3.0) * math.sin(theta))


def test_perception_without_the_t1_joints_is_refused() -> None:
    with pytest.raises(LinkError) as err:
        parse_perception(b"(time (now 1.0))(quat (n torso_quat) (q 1 0 0 0))")
    assert str(err.value) == (
        "perception lacks torso quat/pos/gyro or some of the 23 T1 joints (is the robot a T1?)"
    )
    with pytest.raises(LinkError, match="malformed perception: 1 unclosed"):
        parse_perception(b"(time (now 1.0)")


def test_action_message_sends_every_motor_in_degrees() -> None:
    msg = action_message(np.full(23, math.radians(10.0))).decode()
    parts = sexp.parse_all(msg.encode())
    assert [p[0].decode() for p in parts] == list(MOTORS)
    assert parts[0] == [b"he1", b"10.000", b"0", b"25", b"0.6", b"0"]
    assert action_message(None) == b"(syn)"


def test_parse_address() -> None:
    assert parse_address("127.0.0.1:60000") == ("127.0.0.1", 60000, 60001)
    assert parse_address("localhost:5000:6000") == ("localhost", 5000, 6000)
    with pytest.raises(SoccerdecideError) as err:
        parse_address("nowhere")
    assert str(err.value) == "bad server address 'nowhere' (expected host:agent_port[:monitor_port])"


def test_package_works_without_rcsssmj() -> None:
    """With rcsssmj unimportable the modules still import, and the in-process link says what to install."""
    code = (
        "import sys; sys.modules['rcsssmj'] = None\n"
        "import soccerdecide.humanoid.mujoco, soccerdecide.humanoid.calibrate, soccerdecide.cli.humanoid_mujoco_cmd\n"
        "from soccerdecide.humanoid.rcsssmj_link import InProcessLink, LinkError\n"
        "try:\n    InProcessLink()\nexcept LinkError as e:\n    print(e)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert out == (
        "the mujoco world needs rcsssmj 0.2.1, which is not installed: pip install 'soccerdecide[mujoco]'"
    )
