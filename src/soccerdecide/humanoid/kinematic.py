"""The `kinematic` humanoid world: a fast skill-level surrogate of a walking humanoid (20 ms cycles).

Every number comes from a `Profile` (see `profile.py`). Per cycle:

1. Skill -> target body velocity (vx, vy, yaw rate) from the profile's speeds. A switch between
   skills may cause a fall, with probability `switch_fall_prob * s^2` (s: current speed as a fraction
   of full speed), times `reversal_factor` when the switch reverses the motion (forward <-> backward,
   left <-> right, turn left <-> turn right).
2. Speed ramps: each velocity component moves linearly towards its target, reaching full speed in
   `ramp_up_s` and standstill in `ramp_down_s`.
3. Cross-talk (forward walking drifts sideways, side steps turn, turns creep forward), a per-episode
   heading drift bias while translating, per-cycle speed noise; a base fall hazard while walking.
4. Pose integration; the robot is kept inside the field lines + border.
5. Ball: walked into (robot and ball circles overlap), it is pushed out to contact and given
   `push_gain` times the robot's speed towards it (walking into the ball adds a fall hazard); it rolls
   with constant deceleration, bounces off the robot (restitution 0.3) and stops at the field lines
   (the normal velocity is removed).
6. World model: odometry integrates the executed motion with relative noise; every `period_cycles`
   cycle the camera (field of view `fov_deg`, range `max_distance_m`, optional noise) may see the ball,
   and localisation pulls the believed pose towards a noisy fix by `localisation_gain`.

Falls: the robot lies and gets up for `get_up_s`; commands are ignored meanwhile (State.fallen).

Written by hand (pure Python floats, `random.Random`) because no library models skill-level walking,
and because per-cycle numpy calls on scalars would be slower than the 2000 cycles/s target allows.
"""

from __future__ import annotations

import math
import random
from typing import Any

from soccerdecide.angles import wrap_rad_incl_pi as _wrap
from soccerdecide.humanoid.field import DEFAULT_FIELD, Field, get_field
from soccerdecide.humanoid.placements import DEFAULT_RULES, PlacementRules, check_placement, draw_placement
from soccerdecide.humanoid.profile import Profile, load_profile
from soccerdecide.humanoid.skills import SKILLS, Skill, parse_skill
from soccerdecide.humanoid.world import CYCLE_S, Pose, State

_TWO_PI = 2.0 * math.pi
_DEG = math.pi / 180.0


def _ramp(v: float, target: float, up: float, down: float) -> float:
    """One cycle of a linear ramp of one velocity component towards `target`."""
    if v == target:
        return v
    # Accelerating away from zero in the target's direction uses `up`; everything else `down`.
    if (target > 0.0 and v >= 0.0 and target > v) or (target < 0.0 and v <= 0.0 and target < v):
        step = up
    else:
        step = down
        # Crossing zero: decelerate to zero, the rest of the way is a new acceleration next cycle.
        if v > 0.0 > target or v < 0.0 < target:
            return 0.0 if abs(v) <= step else (v - step if v > 0.0 else v + step)
    if abs(target - v) <= step:
        return target
    return v + step if target > v else v - step


class KinematicWorld:
    """The embedded world (implements `world.HumanoidWorld`). See the module docstring."""

    name = "kinematic"
    dt = CYCLE_S

    def __init__(self, profile: Profile | str = "t1", field: Field | str = DEFAULT_FIELD,
                 placement_rules: PlacementRules = DEFAULT_RULES) -> None:
        self.profile = load_profile(profile) if isinstance(profile, str) else profile
        self.field = get_field(field)
        self.placement_rules = placement_rules
        p = self.profile
        dt = self.dt
        # Target velocities (vx, vy, w) per skill.
        self._targets: tuple[tuple[float, float, float], ...] = (
            (p.forward_m_s, 0.0, 0.0),
            (0.0, 0.0, p.turn_left_rad_s),
            (0.0, 0.0, -p.turn_right_rad_s),
            (0.0, p.left_m_s, 0.0),
            (0.0, -p.right_m_s, 0.0),
            (-p.backward_m_s, 0.0, 0.0),
        )
        self._vmax = (max(p.forward_m_s, p.backward_m_s), max(p.left_m_s, p.right_m_s),
                      max(p.turn_left_rad_s, p.turn_right_rad_s))

        def per_cycle(full: float, ramp_s: float) -> float:
            return full if ramp_s <= 0.0 else full * dt / ramp_s

        self._up = tuple(per_cycle(v, p.ramp_up_s) for v in self._vmax)
        self._down = tuple(per_cycle(v, p.ramp_down_s) for v in self._vmax)
        self._half_fov = 0.5 * p.fov_deg * _DEG
        self._contact = p.robot_radius_m + p.radius_m
        self._base_fall_p = p.base_rate_per_min / 60.0 * dt
        self._ball_fall_p = p.ball_contact_fall_per_s * dt
        self._get_up_cycles = int(round(p.get_up_s / dt))
        self._x_lim = self.field.half_length + self.field.border
        self._y_lim = self.field.half_width + self.field.border
        self._bx_lim = self.field.half_length - p.radius_m
        self._by_lim = self.field.half_width - p.radius_m
        self._state: State | None = None
        self._rng = random.Random(0)

    # ------------------------------------------------------------------ interface
    @property
    def state(self) -> State | None:
        return self._state

    def info(self) -> dict[str, Any]:
        return {"world": self.name, "profile": self.profile.name, "field": self.field.name}

    def close(self) -> None:
        """Nothing to release (in-process, pure Python)."""

    def reset(self, seed: int, ball: tuple[float, float] | None = None,
              robot: tuple[float, float, float] | None = None) -> State:
        check_placement(self.field, ball, robot)
        if ball is None or robot is None:
            drawn = draw_placement(seed, self.field, self.placement_rules)
            ball = drawn.ball if ball is None else ball
            robot = drawn.robot if robot is None else robot
        self._rng = random.Random(f"kinematic:{int(seed)}")
        rng = self._rng
        p = self.profile
        self._x, self._y, self._th = float(robot[0]), float(robot[1]), _wrap(float(robot[2]))
        self._bx, self._by = float(ball[0]), float(ball[1])
        self._bvx = self._bvy = 0.0
        self._vx = self._vy = self._w = 0.0
        self._drift = rng.gauss(0.0, p.heading_drift_deg_s * _DEG)  # rad/s at full translation speed
        self._prev_skill: int = -1
        self._fallen_left = 0
        self._falls = 0
        self._cycle = 0
        # World model: the pose is known at the start (beamed / placed by the trainer), the drop-ball
        # position is announced (as the Trainer's Drop Ball does) until the camera sees the ball.
        self._ex, self._ey, self._eth = self._x, self._y, self._th
        self._sbx, self._sby = self._bx, self._by
        self._seen_cycle = -1
        seen = self._look(localise=False)  # the start pose is known exactly
        self._state = self._make_state(None, seen)
        return self._state

    def step(self, skill: Skill | int) -> State:
        if self._state is None:
            raise RuntimeError("reset() the world before step()")
        if type(skill) is not Skill:
            skill = parse_skill(skill)
        k = int(skill)
        rng = self._rng
        p = self.profile
        self._cycle += 1
        executed: Skill | None = None
        if self._fallen_left > 0:  # lying or getting up: the command is ignored until up again
            self._fallen_left -= 1
            if self._fallen_left == 0:
                self._prev_skill = -1  # standing again, from a standstill: this cycle's command runs
        if self._fallen_left == 0:
            vx, vy, w = self._vx, self._vy, self._w
            vmx, vmy, vmw = self._vmax
            speed = max(abs(vx) / vmx, abs(vy) / vmy, abs(w) / vmw)
            tx, ty, tw = self._targets[k]
            if k != self._prev_skill and self._prev_skill >= 0 and speed > 0.0:
                reverse = vx * tx < 0.0 or vy * ty < 0.0 or w * tw < 0.0
                prob = p.switch_fall_prob * speed * speed * (p.reversal_factor if reverse else 1.0)
                if rng.random() < prob:
                    self._fall()
            if self._fallen_left == 0:
                self._prev_skill = k
                up, down = self._up, self._down
                vx = _ramp(vx, tx, up[0], down[0])
                vy = _ramp(vy, ty, up[1], down[1])
                w = _ramp(w, tw, up[2], down[2])
                self._vx, self._vy, self._w = vx, vy, w
                if self._base_fall_p > 0.0:
                    moving = max(abs(vx) / vmx, abs(vy) / vmy, abs(w) / vmw)
                    if rng.random() < self._base_fall_p * moving:
                        self._fall()
                if self._fallen_left == 0:
                    executed = SKILLS[k]
                    self._move()
        self._roll_ball()
        seen = self._look() if self._cycle % p.period_cycles == 0 else False
        self._state = self._make_state(executed if self._fallen_left == 0 else None, seen)
        return self._state

    # ------------------------------------------------------------------ physics
    def _fall(self) -> None:
        self._fallen_left = max(1, self._get_up_cycles)
        self._falls += 1
        self._vx = self._vy = self._w = 0.0

    def _move(self) -> None:
        p = self.profile
        rng = self._rng
        dt = self.dt
        vx, vy, w = self._vx, self._vy, self._w
        if vx == 0.0 and vy == 0.0 and w == 0.0:
            return
        # Cross-talk and drift act on the executed motion, not on the commanded one.
        ex = vx + p.forward_per_turn * abs(w)
        ey = vy + p.lateral_per_forward * abs(vx)
        trans = max(abs(vx) / self._vmax[0], abs(vy) / self._vmax[1])
        ew = w + p.yaw_per_side * vy + self._drift * trans
        if p.speed_noise_rel > 0.0:
            g = rng.gauss
            s = p.speed_noise_rel
            ex *= 1.0 + g(0.0, s)
            ey *= 1.0 + g(0.0, s)
            ew *= 1.0 + g(0.0, s)
        dx_b, dy_b, dth = ex * dt, ey * dt, ew * dt
        th_mid = self._th + 0.5 * dth
        c, s_ = math.cos(th_mid), math.sin(th_mid)
        nx = self._x + c * dx_b - s_ * dy_b
        ny = self._y + s_ * dx_b + c * dy_b
        self._x = min(max(nx, -self._x_lim), self._x_lim)
        self._y = min(max(ny, -self._y_lim), self._y_lim)
        self._th = _wrap(self._th + dth)
        self._odometry(dx_b, dy_b, dth)
        self._push_ball(c * ex - s_ * ey, s_ * ex + c * ey)

    def _odometry(self, dx_b: float, dy_b: float, dth: float) -> None:
        """Dead reckoning of the believed pose from the body-frame motion of this cycle, with noise."""
        p = self.profile
        if dx_b != 0.0 or dy_b != 0.0 or dth != 0.0:
            g = self._rng.gauss
            if p.odometry_noise_rel > 0.0:
                dx_b *= 1.0 + g(0.0, p.odometry_noise_rel)
                dy_b *= 1.0 + g(0.0, p.odometry_noise_rel)
                dth *= 1.0 + g(0.0, p.odometry_noise_rel)
            if p.odometry_yaw_noise_deg > 0.0:
                dth += g(0.0, p.odometry_yaw_noise_deg * _DEG)
            th_mid = self._eth + 0.5 * dth
            c, s = math.cos(th_mid), math.sin(th_mid)
            self._ex += c * dx_b - s * dy_b
            self._ey += s * dx_b + c * dy_b
            self._eth = _wrap(self._eth + dth)

    def _push_ball(self, vwx: float, vwy: float) -> None:
        """Resolve robot-ball overlap: push the ball out to contact and give it the robot's approach speed."""
        dx, dy = self._bx - self._x, self._by - self._y
        d2 = dx * dx + dy * dy
        contact = self._contact
        if d2 >= contact * contact:
            return
        d = math.sqrt(d2)
        if d < 1e-9:
            nx, ny = math.cos(self._th), math.sin(self._th)
        else:
            nx, ny = dx / d, dy / d
        self._bx = self._x + nx * contact
        self._by = self._y + ny * contact
        approach = vwx * nx + vwy * ny  # robot speed towards the ball, m/s
        if approach > 0.0:
            p = self.profile
            along = self._bvx * nx + self._bvy * ny
            target = p.push_gain * approach
            if along < target:
                self._bvx += (target - along) * nx
                self._bvy += (target - along) * ny
            frac = approach / self._vmax[0]
            if self._ball_fall_p > 0.0 and self._rng.random() < self._ball_fall_p * min(1.0, frac):
                self._fall()
        self._keep_ball_on_field()

    def _roll_ball(self) -> None:
        vx, vy = self._bvx, self._bvy
        if vx == 0.0 and vy == 0.0:
            return
        speed = math.hypot(vx, vy)
        dv = self.profile.deceleration_m_s2 * self.dt
        if speed <= dv:
            self._bvx = self._bvy = 0.0
            return
        f = (speed - dv) / speed
        vx *= f
        vy *= f
        self._bvx, self._bvy = vx, vy
        self._bx += vx * self.dt
        self._by += vy * self.dt
        self._bounce_off_robot()
        self._keep_ball_on_field()

    def _bounce_off_robot(self) -> None:
        """A rolling ball that runs into the robot stops at contact and bounces back (restitution 0.3)."""
        dx, dy = self._bx - self._x, self._by - self._y
        d2 = dx * dx + dy * dy
        contact = self._contact
        if d2 >= contact * contact or d2 < 1e-18:
            return
        d = math.sqrt(d2)
        nx, ny = dx / d, dy / d
        self._bx = self._x + nx * contact
        self._by = self._y + ny * contact
        along = self._bvx * nx + self._bvy * ny
        if along < 0.0:
            self._bvx -= 1.3 * along * nx
            self._bvy -= 1.3 * along * ny

    def _keep_ball_on_field(self) -> None:
        if self._bx > self._bx_lim or self._bx < -self._bx_lim:
            self._bx = min(max(self._bx, -self._bx_lim), self._bx_lim)
            self._bvx = 0.0
        if self._by > self._by_lim or self._by < -self._by_lim:
            self._by = min(max(self._by, -self._by_lim), self._by_lim)
            self._bvy = 0.0

    def throw_ball(self, vx: float, vy: float) -> None:
        """Give the ball a velocity (m/s, field frame); it rolls with the profile's deceleration from the
        next cycle on."""
        self._bvx, self._bvy = float(vx), float(vy)

    # ------------------------------------------------------------------ perception
    def ball_in_view(self) -> bool:
        """True if the true ball lies inside the camera's field of view and range (ground truth)."""
        dx, dy = self._bx - self._x, self._by - self._y
        d = math.hypot(dx, dy)
        if d > self.profile.max_distance_m:
            return False
        bearing = _wrap(math.atan2(dy, dx) - self._th)
        return abs(bearing) <= self._half_fov

    def _look(self, localise: bool = True) -> bool:
        """A vision cycle: localise; maybe see the ball. Returns whether the ball was seen."""
        p = self.profile
        rng = self._rng
        if self._fallen_left > 0:
            return False
        if localise and p.localisation_gain > 0.0:
            gain = p.localisation_gain
            fx = self._x + (rng.gauss(0.0, p.localisation_noise_m) if p.localisation_noise_m > 0.0 else 0.0)
            fy = self._y + (rng.gauss(0.0, p.localisation_noise_m) if p.localisation_noise_m > 0.0 else 0.0)
            fth = self._th + (rng.gauss(0.0, p.localisation_noise_deg * _DEG) if p.localisation_noise_deg > 0.0 else 0.0)
            self._ex += gain * (fx - self._ex)
            self._ey += gain * (fy - self._ey)
            self._eth = _wrap(self._eth + gain * _wrap(fth - self._eth))
        if not self.ball_in_view():
            return False
        dx, dy = self._bx - self._x, self._by - self._y
        d = math.hypot(dx, dy)
        bearing = math.atan2(dy, dx) - self._th
        if p.noise_distance_rel > 0.0:
            d *= 1.0 + rng.gauss(0.0, p.noise_distance_rel)
        if p.noise_angle_deg > 0.0:
            bearing += rng.gauss(0.0, p.noise_angle_deg * _DEG)
        # The sighting is relative to the body; the world model places it from the believed pose.
        a = self._eth + bearing
        self._sbx = self._ex + d * math.cos(a)
        self._sby = self._ey + d * math.sin(a)
        self._seen_cycle = self._cycle
        return True

    def _make_state(self, executed: Skill | None, seen: bool) -> State:
        return State(
            cycle=self._cycle,
            time_s=self._cycle * self.dt,
            robot=Pose(self._x, self._y, self._th),
            ball=(self._bx, self._by),
            fallen=self._fallen_left > 0,
            falls=self._falls,
            skill=executed,
            believed=Pose(self._ex, self._ey, self._eth),
            seen_ball=(self._sbx, self._sby),
            ball_seen=seen,
            ball_seen_cycle=self._seen_cycle,
        )


def expected_motion(profile: Profile, skill: Skill, seconds: float) -> tuple[float, float]:
    """Distance (m) and turn (deg) a skill should achieve from a standstill in `seconds` (no noise).

    Full speed is reached after `ramp_up_s` (linear ramp), so the ramp costs half of it.
    """
    speed = {
        Skill.FORWARD_WALK: profile.forward_m_s, Skill.BACKWARD_WALK: profile.backward_m_s,
        Skill.LEFT_WALK: profile.left_m_s, Skill.RIGHT_WALK: profile.right_m_s,
        Skill.TURN_LEFT: profile.turn_left_rad_s, Skill.TURN_RIGHT: profile.turn_right_rad_s,
    }[skill]
    ramp = min(profile.ramp_up_s, seconds)
    amount = speed * (seconds - ramp) + 0.5 * speed * ramp * (ramp / profile.ramp_up_s if profile.ramp_up_s else 1.0)
    if skill in (Skill.TURN_LEFT, Skill.TURN_RIGHT):
        sign = 1.0 if skill is Skill.TURN_LEFT else -1.0
        return (0.0, sign * math.degrees(amount))
    return (amount, 0.0)
