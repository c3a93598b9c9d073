"""The in-process link's fast path (index-array motor targets, perceptions read from MuJoCo's arrays)
gives the T1 exactly what rcsssmj's own `MotorAction`s and `generate_perceptions` give it: the same
perceptions and states, bit for bit, through walking, turning, ball sightings and a fall."""

from __future__ import annotations

import pytest

from soccerdecide.humanoid.skills import Skill

pytestmark = pytest.mark.slow


def _reference(world) -> None:
    """Route a world's link through rcsssmj's own action and perception code."""
    link = world._link
    link.exchange = link.exchange_reference

    def first() -> object:
        link.sim.generate_perceptions()
        return link._perception()

    link.first_perception = first
    world._p = link.first_perception()


def _trace(world) -> list:
    plan = [Skill.FORWARD_WALK] * 60 + [Skill.TURN_LEFT] * 80 + [Skill.LEFT_WALK] * 40 + [Skill.BACKWARD_WALK] * 40
    out = []
    for episode, ball in enumerate(((2.0, 0.3), (-1.5, 2.0))):
        world.reset(episode, ball=ball, robot=(0.0, 0.0, 0.4))
        for k, skill in enumerate(plan):
            if episode == 1 and k == 30:  # the trainer lays the robot on its back: a fall and a get-up
                world._link.sim.request_place_player(1, world.settings.team, (0.0, 0.0, 0.3),
                                                     (0.7071, 0.0, 0.7071, 0.0))
            s = world.step(skill)
            p = world.perception
            out.append((s, p.time, p.play_mode, p.vision, p.ball_polar, p.true_ball,
                        *(a.tobytes() for a in (p.quat, p.pos, p.gyro, p.acc, p.q, p.dq))))
    return out


def test_fast_path_equals_rcsssmj_perceptions_and_actions(policy_path, have_rcsssmj) -> None:
    from soccerdecide.humanoid.mujoco import MujocoWorld

    with MujocoWorld(policy_path) as fast, MujocoWorld(policy_path) as ref:
        _reference(ref)
        a, b = _trace(fast), _trace(ref)
    assert any(row[3] and row[4] is not None for row in a), "the ball must be seen"
    assert a[-1][0].falls == 1, "the trace must hold a fall"
    first = next((i for i, (x, y) in enumerate(zip(a, b, strict=True)) if x != y), None)
    assert first is None, f"cycle {first}: fast {a[first]} != reference {b[first]}"
