"""Calibrate the kinematic world's profile in the real (`mujoco`) world.

Experiments, all through the `HumanoidWorld` interface (plus the trainer's ball placement):

1. **Skill runs**: each skill from a standstill for `skill_s` seconds, `repeats` headings. Per run the
   body-frame displacement (forward, sideways) and the unwrapped yaw are integrated per cycle.
   Speed and ramp-up time: least-squares fit of the kinematic model (linear ramp to v in T, then v)
   to the whole run, the ramp expressed like the kinematic model's (the time the fastest skill on
   that axis needs); cross-talk over the window after `steady_from_s` (sideways per forward speed, yaw
   per sideways speed, forward per yaw rate, magnitudes), heading drift of the straight walks (rms,
   deg/s, with the world's heading hold on) and per-cycle speed noise (from the spread of 1 s means).
2. **Ramp-down**: full speed in one skill, then a skill without that motion; the distance (or angle)
   still covered after the switch gives the time to stop (linear: d = v T / 2).
3. **Switching**: a random skill sequence switching every `switch_s` seconds for `switch_minutes`;
   each fall within `fall_window_s` of a switch is charged to that switch (reversal: forward <->
   backward, left <-> right, turn left <-> turn right; other: any other change), the others to the
   base rate of walking.
4. **Ball**: a rolling ball's deceleration; walking into a ball: push gain (ball speed / approach
   speed), contact radius of the robot, falls per second of contact.
5. **Vision**: the sighting errors (distance, bearing) against ground truth (in-process only).

Values the real world fixes rather than measures: rcsssmj gives the agent its torso pose (odometry and
localisation errors 0, gain 1), the camera (+-60 deg, every 2nd cycle, no range limit: the field's
diagonal), the get-up time charged by the mujoco world. All are stated in the profile's `source`.
"""

from __future__ import annotations

import json
import math
import random
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from soccerdecide.angles import wrap_rad as _wrap
from soccerdecide.atomicio import atomic_write
from soccerdecide.humanoid.profile import PROFILE_FIELDS, Profile, profile_from_dict
from soccerdecide.humanoid.skills import SKILLS, Skill
from soccerdecide.humanoid.world import CYCLE_S, HumanoidWorld, State

REVERSALS = frozenset(
    {
        (Skill.FORWARD_WALK, Skill.BACKWARD_WALK), (Skill.BACKWARD_WALK, Skill.FORWARD_WALK),
        (Skill.LEFT_WALK, Skill.RIGHT_WALK), (Skill.RIGHT_WALK, Skill.LEFT_WALK),
        (Skill.TURN_LEFT, Skill.TURN_RIGHT), (Skill.TURN_RIGHT, Skill.TURN_LEFT),
    }
)  # fmt: skip

#: Main axis and sign of each skill: 0 forward, 1 sideways (left +), 2 yaw (counter-clockwise +).
AXIS: dict[Skill, tuple[int, float]] = {
    Skill.FORWARD_WALK: (0, 1.0), Skill.BACKWARD_WALK: (0, -1.0),
    Skill.LEFT_WALK: (1, 1.0), Skill.RIGHT_WALK: (1, -1.0),
    Skill.TURN_LEFT: (2, 1.0), Skill.TURN_RIGHT: (2, -1.0),
}  # fmt: skip
SPEED_FIELD = {
    Skill.FORWARD_WALK: "forward_m_s", Skill.BACKWARD_WALK: "backward_m_s",
    Skill.LEFT_WALK: "left_m_s", Skill.RIGHT_WALK: "right_m_s",
    Skill.TURN_LEFT: "turn_left_rad_s", Skill.TURN_RIGHT: "turn_right_rad_s",
}  # fmt: skip

#: Where calibration runs happen (rcsssmj field, around the centre) and where the ball is parked.
_ORIGIN = (-6.0, 0.0)
_PARKED_BALL = (20.0, 14.0)


@dataclass(frozen=True)
class CalibrationPlan:
    """How much to measure. `quick()` is the bounded plan of the tests; the defaults made the shipped t1."""

    seed: int = 0
    skill_s: float = 12.0
    steady_from_s: float = 4.0
    repeats: int = 3
    rampdown_s: float = 3.0
    switch_s: float = 2.5
    switch_minutes: float = 20.0
    fall_window_s: float = 2.0
    pushes: int = 4
    roll_speed: float = 1.5

    @classmethod
    def quick(cls, seed: int = 0) -> CalibrationPlan:
        return cls(seed=seed, skill_s=6.0, steady_from_s=2.5, repeats=1, rampdown_s=2.0, switch_minutes=0.5,
                   pushes=1)


@dataclass
class Track:
    """Per-cycle ground truth of one run: time, body-frame cumulative displacement, unwrapped yaw."""

    t: np.ndarray
    fwd: np.ndarray
    side: np.ndarray
    yaw: np.ndarray
    falls: int


def run_track(world: HumanoidWorld, skills: list[Skill], start: State) -> Track:
    """Step `skills` (one per cycle) from `start`; integrate the true motion in the body frame."""
    n = len(skills)
    t = np.zeros(n + 1)
    fwd = np.zeros(n + 1)
    side = np.zeros(n + 1)
    yaw = np.zeros(n + 1)
    prev = start.robot
    for k, sk in enumerate(skills, start=1):
        s = world.step(sk)
        dx, dy = s.robot.x - prev.x, s.robot.y - prev.y
        dth = _wrap(s.robot.theta - prev.theta)
        mid = prev.theta + 0.5 * dth
        c, si = math.cos(mid), math.sin(mid)
        t[k] = k * CYCLE_S
        fwd[k] = fwd[k - 1] + c * dx + si * dy
        side[k] = side[k - 1] - si * dx + c * dy
        yaw[k] = yaw[k - 1] + dth
        prev = s.robot
    return Track(t, fwd, side, yaw, world.state.falls if world.state else 0)


def _axis(track: Track, axis: int) -> np.ndarray:
    return (track.fwd, track.side, track.yaw)[axis]


def _rate(values: np.ndarray, i0: int, i1: int) -> float:
    """Least-squares slope per second of `values[i0:i1 + 1]` (robust to the gait's sway, unlike end points)."""
    seg = values[i0 : i1 + 1]
    return float(np.polyfit(np.arange(len(seg)) * CYCLE_S, seg, 1)[0])


def fit_ramp(main: np.ndarray, max_ramp_s: float = 5.0) -> tuple[float, float]:
    """Least-squares fit of the kinematic model to a whole run from a standstill: (speed, ramp time).

    The model covers d(t) = v t^2 / (2 T) during the ramp (t < T) and v (t - T / 2) after it. For each
    T on a 20 ms grid the best v is linear least squares; the (v, T) with the smallest residual wins.
    Fitting the whole run (not only the steady end) keeps the distance covered after N seconds right
    even when a gait starts faster or slower than it goes on.
    """
    t = np.arange(len(main)) * CYCLE_S
    best = (math.inf, 0.0, 0.0)
    for ramp in np.arange(0.0, min(max_ramp_s, t[-1] / 2) + 1e-9, CYCLE_S):
        basis = np.where(t < ramp, t * t / (2.0 * ramp) if ramp > 0 else t, t - ramp / 2.0)
        v = float(basis @ main / (basis @ basis))
        err = float(np.sum((main - v * basis) ** 2))
        if err < best[0]:
            best = (err, v, float(ramp))
    return best[1], best[2]


def _start_pose(r: int, repeats: int) -> tuple[float, float, float]:
    return (_ORIGIN[0], _ORIGIN[1], _wrap(0.4 + 2.0 * math.pi * r / max(1, repeats)))


def measure_skills(world: HumanoidWorld, plan: CalibrationPlan, log: Callable[[str], None]) -> dict[str, Any]:
    """Steady speeds, ramp-up, cross-talk, drift and speed noise of each skill from a standstill."""
    n = round(plan.skill_s / CYCLE_S)
    i0 = round(plan.steady_from_s / CYCLE_S)
    per_skill: dict[str, Any] = {}
    for sk in SKILLS:
        axis, sign = AXIS[sk]
        runs = []
        for r in range(plan.repeats):
            start = world.reset(plan.seed + r, ball=_PARKED_BALL, robot=_start_pose(r, plan.repeats))
            tr = run_track(world, [sk] * n, start)
            main = _axis(tr, axis) * sign
            v, ramp = fit_ramp(main)
            # 2 s mean speeds in the steady window -> the per-cycle iid noise that spreads them as much.
            w = round(2.0 / CYCLE_S)
            means = [_rate(main, a, a + w) for a in range(i0, n - w + 1, w)]
            runs.append(
                {
                    "speed": v,
                    "steady_slope": _rate(main, i0, n),
                    "covered": float(main[n]),
                    "ramp_s": ramp,
                    "fwd_rate": _rate(tr.fwd, i0, n),
                    "side_rate": _rate(tr.side, i0, n),
                    "yaw_rate": _rate(tr.yaw, i0, n),
                    "noise_rel": float(np.std(means) / v * math.sqrt(w)) if v > 0 and len(means) > 1 else 0.0,
                    "falls": tr.falls,
                }
            )
        agg = {k: float(np.mean([r[k] for r in runs])) for k in runs[0]}
        agg["falls"] = int(sum(r["falls"] for r in runs))
        agg["runs"] = len(runs)
        per_skill[sk.name] = agg
        unit = "rad/s" if axis == 2 else "m/s"
        log(f"  {sk.name:<14} {agg['speed']:.3f} {unit}  ramp {agg['ramp_s']:.2f} s  "
            f"covered {agg['covered']:.2f} in {plan.skill_s:g} s  falls {agg['falls']}")
    return per_skill


def measure_rampdown(world: HumanoidWorld, plan: CalibrationPlan, skills: dict[str, Any]) -> dict[str, float]:
    """Time to stop each axis: full speed, then a skill without that motion (cross-talk subtracted)."""
    n_up = round(plan.skill_s / 2 / CYCLE_S)
    n_dn = round(plan.rampdown_s / CYCLE_S)
    pairs = [
        (Skill.FORWARD_WALK, Skill.TURN_LEFT),
        (Skill.LEFT_WALK, Skill.FORWARD_WALK),
        (Skill.TURN_LEFT, Skill.FORWARD_WALK),
    ]
    out: dict[str, float] = {}
    for a, b in pairs:
        axis, _ = AXIS[a]
        start = world.reset(plan.seed, ball=_PARKED_BALL, robot=_start_pose(0, 1))
        tr = run_track(world, [a] * n_up + [b] * n_dn, start)
        main = _axis(tr, axis)
        v = _rate(main, n_up - round(1.0 / CYCLE_S), n_up)
        cross = {0: "fwd_rate", 1: "side_rate", 2: "yaw_rate"}[axis]
        leftover = (main[n_up + n_dn] - main[n_up]) - skills[b.name][cross] * plan.rampdown_s
        out[f"{a.name}->{b.name}"] = float(min(5.0, max(0.0, 2.0 * leftover / v))) if v > 0 else 0.0
    return out


def measure_switches(world: HumanoidWorld, plan: CalibrationPlan, log: Callable[[str], None]) -> dict[str, Any]:
    """Falls per kind of switch in a random sequence switching every `switch_s` s."""
    rng = random.Random(f"calibrate-switch:{plan.seed}")
    per = round(plan.switch_s / CYCLE_S)
    n_switches = max(1, round(plan.switch_minutes * 60.0 / plan.switch_s))
    window = round(plan.fall_window_s / CYCLE_S)
    counts = {"reversal": [0, 0], "other": [0, 0]}  # [switches, falls]
    base_falls = 0
    walking_cycles = 0
    state = world.reset(plan.seed, ball=_PARKED_BALL, robot=(0.0, 0.0, 0.0))
    current = rng.choice(SKILLS)
    last_kind: str | None = None
    since_switch = 10**9
    falls_seen = 0
    for i in range(n_switches):
        nxt = rng.choice([s for s in SKILLS if s != current]) if i else current
        if i:
            last_kind = "reversal" if (current, nxt) in REVERSALS else "other"
            counts[last_kind][0] += 1
            since_switch = 0
        current = nxt
        for _ in range(per):
            state = world.step(current)
            since_switch += 1
            if not state.fallen:
                walking_cycles += 1
            if state.falls > falls_seen:
                falls_seen = state.falls
                if last_kind is not None and since_switch <= window:
                    counts[last_kind][1] += 1
                else:
                    base_falls += 1
        # Keep the robot on the field: re-centre when it wandered far.
        if abs(state.robot.x) > 20.0 or abs(state.robot.y) > 12.0:
            state = world.reset(plan.seed + i, ball=_PARKED_BALL, robot=(0.0, 0.0, state.robot.theta))
            falls_seen = 0
            last_kind = None
    minutes = walking_cycles * CYCLE_S / 60.0
    out = {
        "switches": {k: v[0] for k, v in counts.items()},
        "falls": {k: v[1] for k, v in counts.items()},
        "base_falls": base_falls,
        "walking_minutes": minutes,
    }
    log(f"  {n_switches - 1} switches in {minutes:.1f} min: falls after reversals "
        f"{counts['reversal'][1]}/{counts['reversal'][0]}, after other switches {counts['other'][1]}/"
        f"{counts['other'][0]}, while walking {base_falls}")
    return out


def _sighting_errors(states: list[State], errors: dict[str, list[float]]) -> None:
    """Collect relative distance and bearing errors of the sightings in `states` (vs ground truth)."""
    for s in states:
        if not s.ball_seen:
            continue
        x, y, th = s.robot
        d_true = math.hypot(s.ball[0] - x, s.ball[1] - y)
        d_seen = math.hypot(s.seen_ball[0] - x, s.seen_ball[1] - y)
        if d_true < 0.3:
            continue
        errors["dist_rel"].append(d_seen / d_true - 1.0)
        b_true = math.atan2(s.ball[1] - y, s.ball[0] - x)
        b_seen = math.atan2(s.seen_ball[1] - y, s.seen_ball[0] - x)
        errors["bearing_deg"].append(math.degrees(_wrap(b_seen - b_true)))


def measure_ball(world: Any, plan: CalibrationPlan, log: Callable[[str], None]) -> dict[str, Any]:
    """Rolling deceleration; walking into the ball: push gain, contact radius, falls per contact second.

    Needs the trainer's `place_ball(x, y, vx, vy)` and `stand()` (a cycle with a zero command) of
    the mujoco world; the robot faces the ball so that over TCP vision sees it too.
    """
    rx, ry = _ORIGIN
    errors: dict[str, list[float]] = {"dist_rel": [], "bearing_deg": []}
    world.reset(plan.seed, ball=(rx + 1.0, ry), robot=(rx, ry, 0.0))
    world.place_ball(rx + 1.0, ry, plan.roll_speed, 0.0)
    roll = [world.stand() for _ in range(round(6.0 / CYCLE_S))]
    _sighting_errors(roll, errors)
    xs = np.array([s.ball[0] for s in roll])
    ts = np.arange(len(xs)) * CYCLE_S
    v = np.gradient(xs, ts)
    moving = (v > 0.15) & (v < plan.roll_speed * 0.9)
    decel = float(-np.polyfit(ts[moving], v[moving], 1)[0]) if moving.sum() > 10 else float("nan")
    log(f"  ball rolling from {plan.roll_speed:g} m/s: deceleration {decel:.2f} m/s^2")

    gains: list[float] = []
    radii: list[float] = []
    contact_s = 0.0
    falls = 0
    ball_r = 0.11
    for r in range(plan.pushes):
        off = (0.0, -0.05, 0.05, 0.1)[r % 4]
        hist = [world.reset(plan.seed + r, ball=(rx + 1.2, ry + off), robot=(rx, ry, 0.0))]
        contact_k: int | None = None
        for _ in range(round(7.0 / CYCLE_S)):
            s = world.step(Skill.FORWARD_WALK)
            prev = hist[-1]
            hist.append(s)
            if contact_k is None:
                bv = math.hypot(s.ball[0] - prev.ball[0], s.ball[1] - prev.ball[1]) / CYCLE_S
                if bv > 0.05:
                    contact_k = len(hist) - 1
                    radii.append(math.hypot(prev.ball[0] - prev.robot.x, prev.ball[1] - prev.robot.y) - ball_r)
            elif math.hypot(s.ball[0] - s.robot.x, s.ball[1] - s.robot.y) < radii[-1] + ball_r + 0.05:
                contact_s += CYCLE_S
        _sighting_errors(hist, errors)
        falls += hist[-1].falls
        if contact_k is None or contact_k < 12:
            continue
        a, b = hist[contact_k - 11], hist[contact_k - 1]
        approach = ((b.robot.x - a.robot.x) * math.cos(b.robot.theta)
                    + (b.robot.y - a.robot.y) * math.sin(b.robot.theta)) / (10 * CYCLE_S)
        after = hist[contact_k - 1: contact_k + 25]
        peak = max(math.hypot(q.ball[0] - p.ball[0], q.ball[1] - p.ball[1]) / CYCLE_S
                   for p, q in zip(after, after[1:], strict=False))
        if approach > 0.05:
            gains.append(peak / approach)
    out = {
        "deceleration_m_s2": decel,
        "push_gain": float(np.median(gains)) if gains else float("nan"),
        "contact_radius_m": float(np.median(radii)) if radii else float("nan"),
        "contact_s": contact_s,
        "contact_falls": falls,
        "pushes": plan.pushes,
        "sightings": len(errors["dist_rel"]),
        "sighting_dist_rel_sd": float(np.std(errors["dist_rel"])) if errors["dist_rel"] else 0.0,
        "sighting_bearing_sd_deg": float(np.std(errors["bearing_deg"])) if errors["bearing_deg"] else 0.0,
    }
    log(f"  walking into the ball: push gain {out['push_gain']:.2f}, contact radius "
        f"{out['contact_radius_m']:.2f} m, falls {falls} in {contact_s:.1f} s of contact; "
        f"{out['sightings']} sightings, distance error sd {100 * out['sighting_dist_rel_sd']:.2f} %, "
        f"bearing error sd {out['sighting_bearing_sd_deg']:.2f} deg")
    return out


def _clip(name: str, value: float) -> float:
    spec = next(f for f in PROFILE_FIELDS if f.name == name)
    if not math.isfinite(value):
        raise ValueError(f"calibration measured no value for '{name}'")
    return float(min(spec.high, max(spec.low, value)))


def build_profile(
    measured: dict[str, Any], *, name: str, world_info: dict[str, Any], plan: CalibrationPlan, field_diagonal: float
) -> Profile:
    """The kinematic profile from the measurements (see the module docstring for each mapping)."""
    sk = measured["skills"]
    speeds = {SPEED_FIELD[s]: round(_clip(SPEED_FIELD[s], sk[s.name]["speed"]), 4) for s in SKILLS}
    vmax = {
        0: max(speeds["forward_m_s"], speeds["backward_m_s"]),
        1: max(speeds["left_m_s"], speeds["right_m_s"]),
        2: max(speeds["turn_left_rad_s"], speeds["turn_right_rad_s"]),
    }
    # The kinematic ramp reaches the axis' top speed in ramp_up_s: a slower skill gets there sooner.
    ramp_up = float(np.median([sk[s.name]["ramp_s"] * vmax[AXIS[s][0]] / sk[s.name]["speed"] for s in SKILLS]))
    down = measured["rampdown"]
    axis_of = {f"{a}->{b}": AXIS[Skill[a]][0] for a, b in (k.split("->") for k in down)}
    ramp_down = float(np.median([down[k] * vmax[axis_of[k]] / max(1e-6, abs(sk[k.split("->")[0]]["speed"]))
                                 for k in down]))
    straight = [Skill.FORWARD_WALK, Skill.BACKWARD_WALK]
    lat = float(np.mean([abs(sk[s.name]["side_rate"]) / sk[s.name]["speed"] for s in straight]))
    sides = [Skill.LEFT_WALK, Skill.RIGHT_WALK]
    yaw_side = float(np.mean([abs(sk[s.name]["yaw_rate"]) / sk[s.name]["speed"] for s in sides]))
    turns = [Skill.TURN_LEFT, Skill.TURN_RIGHT]
    fwd_turn = float(np.mean([abs(sk[s.name]["fwd_rate"]) / sk[s.name]["speed"] for s in turns]))
    walks = straight + sides
    drift = float(math.degrees(math.sqrt(np.mean([sk[s.name]["yaw_rate"] ** 2 for s in walks]))))
    noise = float(np.median([sk[s.name]["noise_rel"] for s in SKILLS]))

    sw = measured["switches"]
    n_rev, n_oth = sw["switches"]["reversal"], sw["switches"]["other"]
    p_rev = sw["falls"]["reversal"] / n_rev if n_rev else 0.0
    p_oth = sw["falls"]["other"] / n_oth if n_oth else 0.0
    if p_oth > 0:
        switch_p, rev_factor = p_oth, max(1.0, p_rev / p_oth)
    elif p_rev > 0:  # only reversals fell: the largest factor the profile allows
        rev_factor = 100.0
        switch_p = p_rev / rev_factor
    else:
        switch_p, rev_factor = 0.0, 1.0
    skill_minutes = sum(sk[s.name]["runs"] * plan.skill_s for s in SKILLS) / 60.0
    skill_falls = sum(sk[s.name]["falls"] for s in SKILLS)
    base_rate = (sw["base_falls"] + skill_falls) / max(1e-9, sw["walking_minutes"] + skill_minutes)
    ball = measured["ball"]
    contact_rate = ball["contact_falls"] / ball["contact_s"] if ball["contact_s"] > 0 else 0.0
    settings = world_info.get("settings", {})
    doc = {
        "name": name,
        "description": (
            "Booster T1 on rcsssmj walking on the example locomotion policy, calibrated in the mujoco world "
            "by `soccerdecide humanoid calibrate --world mujoco` (measurements in the profile's report)."
        ),
        "source": (
            f"calibrated: world {world_info.get('world')} ({world_info.get('mode')}, rcsssmj "
            f"{world_info.get('rcsssmj')}, policy sha256 {str(world_info.get('policy_sha256'))[:16]}..., heading "
            f"hold gain {settings.get('heading_gain')}), plan {json.dumps(asdict(plan), sort_keys=True)}; measured: "
            "speeds, ramps, cross-talk, heading drift, speed noise, ball deceleration, push gain, contact radius, "
            "sighting noise, fall rates (per switch kind, walking, ball contact); set by the real world: "
            "odometry and localisation exact (rcsssmj gives the torso pose), camera +-60 deg every 2nd cycle "
            "without range limit (max distance = field diagonal), get-up time = the mujoco world's recovery"
        ),
        "speeds": speeds,
        "ramps": {"ramp_up_s": round(_clip("ramp_up_s", ramp_up), 3),
                  "ramp_down_s": round(_clip("ramp_down_s", ramp_down), 3)},
        "cross_talk": {
            "lateral_per_forward": round(_clip("lateral_per_forward", lat), 4),
            "yaw_per_side": round(_clip("yaw_per_side", yaw_side), 4),
            "forward_per_turn": round(_clip("forward_per_turn", fwd_turn), 4),
        },
        "noise": {
            "heading_drift_deg_s": round(_clip("heading_drift_deg_s", drift), 4),
            "speed_noise_rel": round(_clip("speed_noise_rel", noise), 4),
            "odometry_noise_rel": 0.0,
            "odometry_yaw_noise_deg": 0.0,
            "localisation_gain": 1.0,
            "localisation_noise_m": 0.0,
            "localisation_noise_deg": 0.0,
        },
        "vision": {
            "fov_deg": 120.0,
            "period_cycles": 2,
            "max_distance_m": round(_clip("max_distance_m", field_diagonal), 1),
            "noise_distance_rel": round(_clip("noise_distance_rel", ball["sighting_dist_rel_sd"]), 5),
            "noise_angle_deg": round(_clip("noise_angle_deg", ball["sighting_bearing_sd_deg"]), 4),
        },
        "ball": {
            "radius_m": 0.11,
            "deceleration_m_s2": round(_clip("deceleration_m_s2", ball["deceleration_m_s2"]), 3),
            "push_gain": round(_clip("push_gain", ball["push_gain"]), 3),
        },
        "body": {"robot_radius_m": round(_clip("robot_radius_m", ball["contact_radius_m"]), 3)},
        "falls": {
            "base_rate_per_min": round(_clip("base_rate_per_min", base_rate), 5),
            "switch_fall_prob": round(_clip("switch_fall_prob", switch_p), 5),
            "reversal_factor": round(_clip("reversal_factor", rev_factor), 3),
            "ball_contact_fall_per_s": round(_clip("ball_contact_fall_per_s", contact_rate), 5),
            "get_up_s": float(settings.get("getup_s", 3.0)),
        },
        "checks": {"speed_tolerance_rel": 0.1},
    }
    return profile_from_dict(doc, source=f"calibrated profile '{name}'")


def calibrate(
    world: Any, plan: CalibrationPlan, *, name: str = "t1", log: Callable[[str], None] = print
) -> tuple[Profile, dict[str, Any]]:
    """Run every experiment in `world` (a MujocoWorld) and return (profile, report of the measurements)."""
    log(f"calibrating in {world.name} ({world.info().get('mode', '')}): skill runs")
    skills = measure_skills(world, plan, log)
    log("ramp-down")
    rampdown = measure_rampdown(world, plan, skills)
    log("  " + ", ".join(f"{k} {v:.2f} s" for k, v in rampdown.items()))
    log("switching")
    switches = measure_switches(world, plan, log)
    log("ball")
    ball = measure_ball(world, plan, log)
    # Forward creep while side-stepping: measured, but the profile format has no field for it (report only).
    forward_per_side = float(np.mean([abs(skills[s.name]["fwd_rate"]) / skills[s.name]["speed"]
                                      for s in (Skill.LEFT_WALK, Skill.RIGHT_WALK)]))
    measured = {"skills": skills, "rampdown": rampdown, "switches": switches, "ball": ball,
                "unmodelled": {"forward_per_side": forward_per_side}}
    profile = build_profile(measured, name=name, world_info=world.info(), plan=plan,
                            field_diagonal=world.field.diagonal())
    report = {"world": world.info(), "plan": asdict(plan), "measured": measured, "profile": profile.to_dict()}
    return profile, report


def write_profile(profile: Profile, path: str | Path) -> None:
    """The profile as JSON (2-space indent, groups in file order), written atomically."""
    with atomic_write(Path(path), "w") as fh:
        fh.write(json.dumps(profile.to_dict(), indent=2) + "\n")


def write_report(report: dict[str, Any], path: str | Path) -> None:
    with atomic_write(Path(path), "w") as fh:
        fh.write(json.dumps(report, indent=2, sort_keys=True) + "\n")
