"""The `mujoco` humanoid world: a Booster T1 in rcsssmj walking on the example locomotion policy.

Behind the same `HumanoidWorld` interface as the kinematic world (`reset(seed, ball=, robot=)`,
`step(skill)`, 20 ms cycles). Each skill is a velocity command to the policy (`skills.POLICY_COMMANDS`);
the straight walks (forward, backward, sideways) add a heading hold, a proportional loop on the
torso yaw that keeps the heading the robot had when the walk began (the bare policy drifts ~1 deg/s).

A fall is the README's rule (torso up-axis z < 0.5 or torso height < 0.35 m). It is counted and
recovered like a get-up: the trainer re-places the robot upright where it lies (drop from 0.70 m)
and the policy stands it up with a zero command; during `getup_s` seconds in all, commands are ignored
and `State.fallen` is True.

World model: rcsssmj gives the agent its torso pose (ground truth), so the believed pose is the
perceived one; the ball comes from vision (every 2nd cycle, +-60 deg field of view), mapped to the
field through the head kinematics, and is kept when out of view. Ground truth of the ball: the
simulator's ball in-process; over TCP the noise-free vision estimate (rcsssmj 0.2.1 has no vision
noise), kept while the ball is out of view.

Two modes: in-process (default, `InProcessLink`) or TCP to a running `rcssservermj --sync`
(`server="host:agent_port[:monitor_port]"`).
"""

from __future__ import annotations

import os
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from soccerdecide.angles import wrap_rad as _wrap
from soccerdecide.errors import SoccerdecideError
from soccerdecide.humanoid.field import RCSSSMJ_7V7, Field
from soccerdecide.humanoid.placements import PlacementRules, check_placement, draw_placement
from soccerdecide.humanoid.policy import POLICY_SHA256, WalkingController, load_policy, resolve_policy_path
from soccerdecide.humanoid.rcsssmj_link import (
    InProcessLink,
    Link,
    LinkError,
    Perception,
    TcpLink,
    ball_from_vision,
    parse_address,
    up_z,
    yaw_of,
)
from soccerdecide.humanoid.skills import POLICY_COMMANDS, Skill, parse_skill
from soccerdecide.humanoid.world import CYCLE_S, Pose, State

#: Skills whose heading is held by the yaw loop.
STRAIGHT_SKILLS = frozenset({Skill.FORWARD_WALK, Skill.BACKWARD_WALK, Skill.LEFT_WALK, Skill.RIGHT_WALK})


@dataclass(frozen=True)
class MujocoSettings:
    """Tunables of the mujoco world (recorded in `info()` and in every dataset's provenance)."""

    heading_gain: float = 1.5  # yaw-rate command per rad of heading error (1/s)
    heading_max: float = 0.1  # |yaw-rate correction| limit, rad/s (0.25 fell ~3x as often in switching)
    settle_s: float = 1.0  # standing still after a placement, before cycle 0 (not counted)
    getup_s: float = 3.0  # time a fall costs: lying + re-place + standing up (commands ignored)
    fall_up_z: float = 0.5  # fallen if torso up-axis z is below this
    fall_z: float = 0.35  # ... or torso height (m) below this
    team: str = "SoccerDecide"
    unum: int = 1


def is_fallen(p: Perception, settings: MujocoSettings = MujocoSettings()) -> bool:
    """The README's fall rule (no false alarm in > 1000 s of walking)."""
    return up_z(p.quat) < settings.fall_up_z or float(p.pos[2]) < settings.fall_z


class MujocoWorld:
    """A T1 in rcsssmj (in-process, or over TCP when `server` is given) behind the HumanoidWorld interface."""

    name = "mujoco"
    dt = CYCLE_S

    def __init__(
        self,
        policy: str | Path | None = None,
        *,
        server: str | None = None,
        field: Field = RCSSSMJ_7V7,
        settings: MujocoSettings = MujocoSettings(),
        placement_rules: PlacementRules | None = None,
    ) -> None:
        self.field = field
        self.settings = settings
        self.placement_rules = placement_rules if placement_rules is not None else PlacementRules()
        self.policy_path = resolve_policy_path(policy)
        self._controller = WalkingController(load_policy(self.policy_path))
        self.server = server
        if server is None:
            self._link: Link = InProcessLink(team=settings.team, unum=settings.unum)
        else:
            host, aport, mport = parse_address(server)
            self._link = TcpLink(host, aport, mport, team=settings.team, unum=settings.unum)
        self._p: Perception = self._link.first_perception()
        self._targets: np.ndarray | None = None
        self._state: State | None = None
        self._cycle = 0
        self._falls = 0
        self._getup_left = 0
        self._replace_pending = False
        self._heading_ref: float | None = None
        self._skill: Skill | None = None
        self._seen_ball = (0.0, 0.0)
        self._seen_cycle = -1
        self._true_ball = (0.0, 0.0)
        self._closed = False
        #: cycles simulated in total (settling and get-ups included), for benchmarks
        self.sim_cycles = 0

    # -- HumanoidWorld ------------------------------------------------------------------------------

    @property
    def state(self) -> State | None:
        return self._state

    def info(self) -> dict[str, Any]:
        from importlib import metadata

        try:
            version = metadata.version("rcsssmj")
        except metadata.PackageNotFoundError:  # pragma: no cover - TCP to a server elsewhere
            version = "unknown"
        return {
            "world": self.name,
            "field": self.field.name,
            "mode": "in-process" if self.server is None else "tcp",
            "server": self.server,
            "rcsssmj": version,
            "robot": "T1",
            "policy_sha256": POLICY_SHA256,
            "settings": asdict(self.settings),
        }

    def reset(
        self,
        seed: int,
        ball: tuple[float, float] | None = None,
        robot: tuple[float, float, float] | None = None,
    ) -> State:
        """Place ball and robot (drawn from `seed` when None), let the robot settle, return cycle 0."""
        check_placement(self.field, ball, robot)
        if ball is None or robot is None:
            drawn = draw_placement(seed, self.field, self.placement_rules)
            ball = drawn.ball if ball is None else ball
            robot = drawn.robot if robot is None else robot
        bx, by = float(ball[0]), float(ball[1])
        rx, ry, rth = (float(v) for v in robot)
        for _attempt in range(3):
            self._link.place_ball(bx, by)
            self._place_robot(rx, ry, rth)
            if self._settle():
                break
        else:
            raise LinkError(f"the T1 does not stand after being placed at ({rx:g}, {ry:g}, {rth:g})")
        self._cycle = 0
        self._falls = 0
        self._getup_left = 0
        self._replace_pending = False
        self._heading_ref = None
        self._skill = None
        self._seen_ball = (bx, by)  # the drop-ball announcement
        self._seen_cycle = -1
        self._true_ball = (bx, by)
        self._observe_ball()
        self._state = self._make_state(ball_seen=self._p.ball_polar is not None and self._p.vision)
        return self._state

    def step(self, skill: Skill | int) -> State:
        """One 20 ms cycle of `skill` (ignored while getting up after a fall)."""
        if self._state is None:
            raise SoccerdecideError("step() before reset(): call reset(seed) first")
        skill = parse_skill(skill)
        if self._getup_left > 0:  # lying or getting up: the command is ignored until up again
            self._getup_left -= 1
            if self._getup_left == 0 and is_fallen(self._p, self.settings):
                # The stand-up failed: the same fall goes on (not counted again).
                self._getup_left = max(2, round(self.settings.getup_s / CYCLE_S))
                self._replace_pending = True
        if self._getup_left > 0:
            if self._replace_pending:
                self._replace_pending = False
                p = self._p
                self._place_robot(float(p.pos[0]), float(p.pos[1]), yaw_of(p.quat))
            else:
                self._advance((0.0, 0.0, 0.0))
            self._heading_ref = None
            self._skill = None
        else:  # standing: this cycle's command runs (also on the cycle the get-up ends)
            if skill != self._skill or self._heading_ref is None:
                self._heading_ref = yaw_of(self._p.quat) if skill in STRAIGHT_SKILLS else None
            self._skill = skill
            self._advance(self._command(skill))
            if is_fallen(self._p, self.settings):
                # Counted now; the next `getup_s` of cycles re-place the robot and stand it up.
                self._falls += 1
                self._skill = None
                self._getup_left = max(2, round(self.settings.getup_s / CYCLE_S))
                self._replace_pending = True
        self._cycle += 1
        seen = self._observe_ball()
        self._state = self._make_state(ball_seen=seen)
        return self._state

    def throw_ball(self, vx: float, vy: float) -> None:
        """Not offered: the links place the ball but cannot set its velocity."""
        raise SoccerdecideError(f"world '{self.name}' cannot throw the ball")

    def close(self) -> None:
        if not self._closed:
            self._closed = True
            self._link.close()

    def __enter__(self) -> MujocoWorld:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- internals ----------------------------------------------------------------------------------

    def _command(self, skill: Skill) -> tuple[float, float, float]:
        vx, vy, wz = POLICY_COMMANDS[skill]
        if self._heading_ref is not None:
            err = _wrap(self._heading_ref - yaw_of(self._p.quat))
            s = self.settings
            wz += max(-s.heading_max, min(s.heading_max, s.heading_gain * err))
        return (vx, vy, wz)

    def _advance(self, command: tuple[float, float, float]) -> None:
        p = self._p
        # Targets from this perception act during the next cycle (one-cycle delay, as trained).
        self._targets = self._controller.act(p.q, p.dq, p.gyro, p.quat, command)
        self._p = self._link.exchange(self._targets)
        self.sim_cycles += 1

    def _place_robot(self, x: float, y: float, theta: float) -> None:
        self._link.place_robot(x, y, theta)
        # The move acts at the end of the next step; the policy starts afresh on the dropped robot.
        self._p = self._link.exchange(None)
        self.sim_cycles += 1
        self._controller.reset()
        self._targets = None

    def _settle(self) -> bool:
        n = max(1, round(self.settings.settle_s / CYCLE_S))
        for _ in range(n):
            self._advance((0.0, 0.0, 0.0))
        return not is_fallen(self._p, self.settings)

    def _observe_ball(self) -> bool:
        p = self._p
        if p.true_ball is not None:
            self._true_ball = (p.true_ball[0], p.true_ball[1])
        seen = ball_from_vision(p) if p.vision else None
        if seen is None:
            return False
        self._seen_ball = seen
        self._seen_cycle = self._cycle
        if p.true_ball is None:
            self._true_ball = seen
        return True

    def _make_state(self, *, ball_seen: bool) -> State:
        p = self._p
        pose = Pose(float(p.pos[0]), float(p.pos[1]), yaw_of(p.quat))
        return State(
            cycle=self._cycle,
            time_s=self._cycle * CYCLE_S,
            robot=pose,
            ball=self._true_ball,
            fallen=self._getup_left > 0,
            falls=self._falls,
            skill=self._skill,
            believed=pose,
            seen_ball=self._seen_ball,
            ball_seen=ball_seen,
            ball_seen_cycle=self._seen_cycle,
        )

    def stand(self) -> State:
        """One cycle with a zero velocity command (standing in place; calibration and tests only)."""
        if self._state is None:
            raise SoccerdecideError("stand() before reset(): call reset(seed) first")
        if self._getup_left > 0:
            return self.step(Skill.TURN_LEFT)  # ignored while getting up
        self._heading_ref = None
        self._skill = None
        self._advance((0.0, 0.0, 0.0))
        self._cycle += 1
        seen = self._observe_ball()
        self._state = self._make_state(ball_seen=seen)
        return self._state

    def place_ball(self, x: float, y: float, vx: float = 0.0, vy: float = 0.0) -> None:
        """Trainer command: put the ball at (x, y) with velocity (vx, vy) m/s (acts after the next cycle)."""
        self._link.place_ball(x, y, vx, vy)

    @property
    def perception(self) -> Perception:
        """The last raw perception (torso z, up-axis, joints), for calibration and tests."""
        return self._p


#: Environment variable naming a running server (`host:agent_port[:monitor_port]`) for the TCP mode.
SERVER_ENV = "SOCCERDECIDE_RCSSSMJ_SERVER"


def make_mujoco_world(
    field: Field | None = None, policy: str | Path | None = None, server: str | None = None
) -> MujocoWorld:
    """The factory `worlds.make_world("mujoco")` calls: policy from `policy` or `$SOCCERDECIDE_T1_POLICY`,
    TCP when `server` (or `$SOCCERDECIDE_RCSSSMJ_SERVER`) names one, else in-process."""
    if server is None:
        server = os.environ.get(SERVER_ENV) or None
    return MujocoWorld(policy, server=server, field=field if field is not None else RCSSSMJ_7V7)
