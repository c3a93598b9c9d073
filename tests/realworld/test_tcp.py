"""The mujoco world over TCP: a real `rcssservermj` on free loopback ports, placed through the monitor."""

from __future__ import annotations

import math
import os

import pytest

from soccerdecide.humanoid.mujoco import MujocoWorld
from soccerdecide.humanoid.rcsssmj_link import LinkError, ServerProcess
from soccerdecide.humanoid.skills import Skill

pytestmark = pytest.mark.slow


def test_walk_over_tcp_and_read_back_the_pose(policy_path, have_rcsssmj) -> None:
    server = ServerProcess()
    pid = server.pid
    try:
        assert server.host == "127.0.0.1"
        assert (server.workdir / "console.log").exists()
        with MujocoWorld(policy_path, server=server.address) as world:
            assert world.info()["mode"] == "tcp"
            s = world.reset(0, ball=(4.0, -1.0), robot=(2.0, -3.0, math.pi / 2))
            assert s.robot.x == pytest.approx(2.0, abs=0.15) and s.robot.y == pytest.approx(-3.0, abs=0.15)
            assert math.degrees(s.robot.theta) == pytest.approx(90.0, abs=6.0)
            assert not s.fallen
            # The ball, 2.8 m away at 45 deg to the right, is in view: vision puts it where the trainer did.
            for _ in range(2):
                if not s.ball_seen:
                    s = world.step(Skill.FORWARD_WALK)
            assert s.ball_seen and math.dist(s.seen_ball, (4.0, -1.0)) < 0.1
            for _ in range(round(5.0 / world.dt)):
                s = world.step(Skill.FORWARD_WALK)
            # Facing +y: five seconds of forward walking go up the field.
            assert s.robot.y - (-3.0) > 1.2
            assert abs(s.robot.x - 2.0) < 0.5
            assert s.falls == 0
    finally:
        rc = server.stop()
    assert rc is not None
    with pytest.raises(ProcessLookupError):
        os.kill(pid, 0)
    assert not server.workdir.exists()


def test_unreachable_server_is_one_line(policy_path, have_rcsssmj) -> None:
    from soccerdecide.humanoid.rcsssmj_link import free_port

    port = free_port()
    with pytest.raises(LinkError) as err:
        MujocoWorld(policy_path, server=f"127.0.0.1:{port}")
    msg = str(err.value)
    assert msg.startswith(f"cannot connect to rcssservermj at 127.0.0.1:{port} (monitor {port + 1}): ")
    assert "\n" not in msg
