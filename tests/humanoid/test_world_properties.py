"""Property tests: for any placement and any skill sequence the kinematic world stays consistent."""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st

from soccerdecide.humanoid.features import features_from_state
from soccerdecide.humanoid.field import FIELDS
from soccerdecide.humanoid.kinematic import KinematicWorld
from soccerdecide.humanoid.profile import load_profile
from soccerdecide.humanoid.skills import SKILLS

FALL_PRONE = load_profile("t1").replace(name="t1-fall-prone", switch_fall_prob=0.5, base_rate_per_min=30.0,
                                        ball_contact_fall_per_s=5.0, get_up_s=0.5)
WORLDS = {(p, f): KinematicWorld(p, field=f) for p in ("t1", "nao2012") for f in FIELDS}
WORLDS[("t1-fall-prone", "simspark")] = KinematicWorld(FALL_PRONE)

segments = st.lists(st.tuples(st.sampled_from(SKILLS), st.integers(1, 120)), min_size=1, max_size=12)


@settings(max_examples=60, deadline=None)
@given(st.sampled_from(sorted(WORLDS)), st.integers(0, 10**9), segments)
def test_invariants(key, seed, plan):
    world = WORLDS[key]
    fld = world.field
    state = world.reset(seed)
    radius = world.profile.radius_m
    contact = world.profile.robot_radius_m + radius
    falls = 0
    fell = False
    for skill, cycles in plan:
        for _ in range(cycles):
            prev = state
            state = world.step(skill)
            assert state.cycle == prev.cycle + 1 and math.isclose(state.time_s, state.cycle * 0.02)
            r = state.robot
            assert abs(r.x) <= fld.half_length + fld.border + 1e-9 and abs(r.y) <= fld.half_width + fld.border + 1e-9
            assert -math.pi < r.theta <= math.pi
            bx, by = state.ball
            assert abs(bx) <= fld.half_length - radius + 1e-9 and abs(by) <= fld.half_width - radius + 1e-9
            # The ball never stays inside the robot, except where a field line blocks it.
            if fld.contains(bx, by, margin=radius + 1e-6):
                assert math.hypot(bx - r.x, by - r.y) >= contact - 1e-6 or prev.fallen or state.fallen
            assert state.falls >= falls
            falls = state.falls
            if state.fallen:
                fell = True
                assert state.skill is None and not state.ball_seen
            else:
                assert state.skill is skill
            f = features_from_state(state, fld)
            assert all(math.isfinite(v) for v in f)
            assert -180.0 < f[1] <= 180.0 and -180.0 < f[6] <= 180.0
            assert state.ball_seen_cycle <= state.cycle
    # 30 falls/min while moving: over 20 s of walking the chance of no fall is about e^-10 (400 cycles
    # left it at ~2 %, which Hypothesis found: seed 110).
    if key[0] == "t1-fall-prone" and sum(c for _, c in plan) > 1000:
        assert fell
