"""Calibration: the estimators recover a known kinematic profile; the shipped t1 reproduces the real world."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from soccerdecide.cli import main
from soccerdecide.humanoid.calibrate import (
    _PARKED_BALL,
    AXIS,
    SPEED_FIELD,
    CalibrationPlan,
    _start_pose,
    measure_rampdown,
    measure_skills,
    run_track,
)
from soccerdecide.humanoid.field import RCSSSMJ_7V7
from soccerdecide.humanoid.kinematic import KinematicWorld
from soccerdecide.humanoid.profile import load_profile
from soccerdecide.humanoid.skills import SKILLS, Skill


def _quiet_profile():
    return load_profile("t1").replace(
        speed_noise_rel=0.0, heading_drift_deg_s=0.0, lateral_per_forward=0.0, yaw_per_side=0.0,
        forward_per_turn=0.0, base_rate_per_min=0.0, switch_fall_prob=0.0, ramp_up_s=0.8, ramp_down_s=0.4,
    )


def test_estimators_recover_a_known_kinematic_profile() -> None:
    prof = _quiet_profile()
    world = KinematicWorld(profile=prof, field=RCSSSMJ_7V7)
    plan = CalibrationPlan(repeats=1)
    skills = measure_skills(world, plan, log=lambda _m: None)
    for sk in SKILLS:
        assert skills[sk.name]["speed"] == pytest.approx(getattr(prof, SPEED_FIELD[sk]), rel=0.01), sk.name
        vmax = {0: max(prof.forward_m_s, prof.backward_m_s), 1: max(prof.left_m_s, prof.right_m_s),
                2: max(prof.turn_left_rad_s, prof.turn_right_rad_s)}[AXIS[sk][0]]
        expected_ramp = prof.ramp_up_s * getattr(prof, SPEED_FIELD[sk]) / vmax
        assert skills[sk.name]["ramp_s"] == pytest.approx(expected_ramp, abs=0.05), sk.name
    down = measure_rampdown(world, plan, skills)
    # FORWARD_WALK -> TURN_LEFT stops the fastest forward skill: exactly the profile's ramp-down.
    assert down["FORWARD_WALK->TURN_LEFT"] == pytest.approx(prof.ramp_down_s, abs=0.05)


def _main_axis_after(world, skill, seconds: float) -> float:
    start = world.reset(0, ball=(20.0, 14.0), robot=(-6.0, 0.0, 1.2))
    tr = run_track(world, [skill] * round(seconds / world.dt), start)
    axis, sign = AXIS[skill]
    return sign * float((tr.fwd, tr.side, tr.yaw)[axis][-1])


REPORT = Path(__file__).resolve().parents[2] / "docs" / "calibration" / "t1.report.json"


def test_shipped_t1_reproduces_the_measured_real_speeds() -> None:
    """The kinematic world on the shipped t1 covers, per skill, what the real T1 covered in calibration
    (mean of the calibration's runs, same start poses and duration) within the profile's 10 %."""
    report = json.loads(REPORT.read_text())
    prof = load_profile("t1")
    assert report["profile"] == prof.to_dict(), "the shipped t1 is the profile of this report"
    plan = CalibrationPlan(**report["plan"])
    kin = KinematicWorld(profile=prof, field=RCSSSMJ_7V7)
    n = round(plan.skill_s / kin.dt)
    for sk in SKILLS:
        real = report["measured"]["skills"][sk.name]["covered"]
        axis, sign = AXIS[sk]
        model = []
        for r in range(plan.repeats):
            start = kin.reset(plan.seed + r, ball=_PARKED_BALL, robot=_start_pose(r, plan.repeats))
            tr = run_track(kin, [sk] * n, start)
            model.append(sign * (tr.fwd, tr.side, tr.yaw)[axis][-1])
        assert sum(model) / len(model) == pytest.approx(real, rel=prof.speed_tolerance_rel), sk.name


#: Side steps vary from run to run in the real world (one 10 s run differs from the calibration mean by
#: up to ~15 %); the steady gaits stay within the profile's 10 %.
FRESH_TOLERANCE = {Skill.LEFT_WALK: 0.2, Skill.RIGHT_WALK: 0.2}


@pytest.mark.slow
def test_shipped_t1_predicts_a_fresh_real_run(world) -> None:
    """10 s of each skill from a start pose the calibration never used: kinematic (t1) vs mujoco."""
    kin = KinematicWorld(profile="t1", field=RCSSSMJ_7V7)
    for sk in SKILLS:
        real = _main_axis_after(world, sk, 10.0)
        model = _main_axis_after(kin, sk, 10.0)
        tol = FRESH_TOLERANCE.get(sk, kin.profile.speed_tolerance_rel)
        assert model == pytest.approx(real, rel=tol), f"{sk.name}: {model:.3f} vs {real:.3f}"


@pytest.mark.slow
def test_calibrate_command_writes_a_loadable_profile_and_report(tmp_path: Path, policy_path, have_rcsssmj,
                                                               capsys) -> None:
    out = tmp_path / "profiles" / "t1.json"
    rc = main(["humanoid", "calibrate", "--world", "mujoco", "--quick", "--switch-minutes", "0.1",
               "-o", str(out), "--policy", str(policy_path)])
    assert rc == 0
    printed = capsys.readouterr().out
    assert "FORWARD_WALK" in printed and f"wrote {out}" in printed
    prof = load_profile(out)
    assert prof.name == "t1" and prof.source.startswith("calibrated: world mujoco (in-process, rcsssmj 0.2.1")
    assert 0.3 <= prof.forward_m_s <= 0.45 and 0.3 <= prof.turn_left_rad_s <= 0.5
    assert prof.localisation_gain == 1.0 and prof.odometry_noise_rel == 0.0
    report = json.loads(out.with_name("t1.report.json").read_text())
    assert set(report["measured"]) >= {"skills", "rampdown", "switches", "ball"}
    assert report["profile"] == prof.to_dict()
    assert math.isfinite(report["measured"]["ball"]["deceleration_m_s2"])


def test_calibrate_without_policy_says_where_to_get_it(tmp_path: Path, monkeypatch, capsys) -> None:
    monkeypatch.delenv("SOCCERDECIDE_T1_POLICY", raising=False)
    rc = main(["humanoid", "calibrate", "-o", str(tmp_path / "p.json")])
    assert rc == 2
    assert capsys.readouterr().err == (
        "soccerdecide: error: no T1 walking policy given: get it from the RCSSServerMJ repository "
        "(example/nn_client/locomotion_nn.pth) and pass --policy PATH or set SOCCERDECIDE_T1_POLICY=PATH\n"
    )
    assert not (tmp_path / "p.json").exists()
