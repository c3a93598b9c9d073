"""Shared helpers: noise-free and fall-free variants of the shipped profiles."""

from __future__ import annotations

from pathlib import Path

import pytest

from soccerdecide.humanoid.profile import Profile, load_profile

#: The pre-calibration t1 (estimates; issue 5), kept for the mechanics tests: the shipped t1 is now the
#: profile calibrated in the mujoco world (issue 6), whose numbers these tests should not depend on.
T1_ESTIMATED = str(Path(__file__).resolve().parent / "data" / "t1_estimated.json")

QUIET = dict(heading_drift_deg_s=0.0, speed_noise_rel=0.0, odometry_noise_rel=0.0, odometry_yaw_noise_deg=0.0,
             localisation_noise_m=0.0, localisation_noise_deg=0.0, noise_distance_rel=0.0, noise_angle_deg=0.0,
             lateral_per_forward=0.0, yaw_per_side=0.0, forward_per_turn=0.0)
NO_FALLS = dict(base_rate_per_min=0.0, switch_fall_prob=0.0, ball_contact_fall_per_s=0.0)


def quiet_profile(name: str = T1_ESTIMATED, **changes: float) -> Profile:
    """A shipped profile without noise, cross-talk or falls (then `changes` applied)."""
    return load_profile(name).replace(**{**QUIET, **NO_FALLS, **changes})


@pytest.fixture
def quiet_t1() -> Profile:
    return quiet_profile()
