"""Seed A's trial protocol (Tables 4 and 5): placements, per-trial metrics, and the trial runner.

* `trial_placements(n, seed, field)`: the placement list. Trial `i` of a run with master seed `s`
  uses `trial_seed(s, i)` for its placement (`placements.draw_placement`), its world noise and its
  controller, so every controller (and a human in the Trainer's trial mode) gets the same list.
* `trial_metrics(trajectory, goal_xy, thresholds)`: a pure function from per-cycle arrays (ground
  truth: times, poses, ball, commanded skills, fallen flags, fall counts) to the paper's numbers:
  `time_dis` (s, first time robot-ball distance <= reach radius), `angle` (deg, |straight| at that
  moment; straight = angle between robot->ball and robot->opponent goal), `time_total` (s, first
  time straight <= tolerance while at the ball and standing), `action_changes`, `falls`, `success`
  (the referee's test: standing at the point behind the ball, facing the goal). It works the same on
  a human's trial saved by the Trainer as on a simulated one.
* `run_trials(specs, n, seed, ...)`: every controller on the same placements, in parallel processes
  with joblib (`jobs`); each trial depends only on its seed, so results are identical for any `jobs`.

Times are measured from the first command (cycle 0), as the paper's timer starts with the first
action. A metric that never happened in a trial (the robot never reached the ball) is NaN.
"""

from __future__ import annotations

import math
import random
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from typing import Any, Protocol

import numpy as np

from soccerdecide.angles import wrap_deg_incl_180_array
from soccerdecide.errors import SoccerdecideError
from soccerdecide.humanoid.episode import run_episode
from soccerdecide.humanoid.field import Field, get_field
from soccerdecide.humanoid.operators import Controller, make_controller
from soccerdecide.humanoid.placements import Placement, draw_placement
from soccerdecide.humanoid.referee import BehindBallGoal
from soccerdecide.humanoid.world import State
from soccerdecide.humanoid.worlds import make_world
from soccerdecide.parallel import ordered_map

#: Trials per joblib task: fixed, so that the grouping never depends on the number of jobs.
TRIALS_PER_TASK = 5


@dataclass(frozen=True)
class TrialThresholds:
    """The thresholds behind the metrics (written under each table). Distances m, angles deg, times s."""

    reach_radius: float = 0.5
    straight_tolerance_deg: float = 15.0
    timeout_s: float = 120.0
    behind_distance: float = 0.3
    target_tolerance: float = 0.2
    facing_tolerance_deg: float = 15.0

    def __post_init__(self) -> None:
        for name in ("reach_radius", "straight_tolerance_deg", "timeout_s", "behind_distance",
                     "target_tolerance", "facing_tolerance_deg"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise SoccerdecideError(f"trial threshold {name} must be a positive number (got {v!r})")

    @property
    def goal(self) -> BehindBallGoal:
        """The referee's success test with these thresholds."""
        return BehindBallGoal(self.behind_distance, self.target_tolerance, self.facing_tolerance_deg)

    def describe(self) -> str:
        """One sentence for the foot of a table."""
        return (f"Thresholds: reached the ball = robot-ball distance <= {self.reach_radius:g} m; time total = "
                f"first time |straight| <= {self.straight_tolerance_deg:g} deg while at the ball and standing; "
                f"success = standing within {self.target_tolerance:g} m of the point {self.behind_distance:g} m "
                f"behind the ball facing the goal within {self.facing_tolerance_deg:g} deg "
                f"(the trial ends there); timeout {self.timeout_s:g} s.")


@dataclass
class Trajectory:
    """Per-cycle ground truth of one trial, n cycles.

    time_s (n,) s; pose (n, 3) true x, y (m), theta (rad); ball (n, 2) true ball (m);
    skill (n,) int, the skill commanded on that cycle (-1: none, e.g. the final state);
    fallen (n,) bool; falls (n,) int, falls since the start (cumulative).
    """

    time_s: np.ndarray
    pose: np.ndarray
    ball: np.ndarray
    skill: np.ndarray
    fallen: np.ndarray
    falls: np.ndarray

    def __post_init__(self) -> None:
        self.time_s = np.asarray(self.time_s, dtype=np.float64).reshape(-1)
        n = self.time_s.shape[0]
        self.pose = np.asarray(self.pose, dtype=np.float64).reshape(n, 3)
        self.ball = np.asarray(self.ball, dtype=np.float64).reshape(n, 2)
        self.skill = np.asarray(self.skill, dtype=np.int64).reshape(n)
        self.fallen = np.asarray(self.fallen, dtype=bool).reshape(n)
        self.falls = np.asarray(self.falls, dtype=np.int64).reshape(n)
        if n == 0:
            raise SoccerdecideError("a trajectory needs at least one cycle")

    def __len__(self) -> int:
        return int(self.time_s.shape[0])

    @classmethod
    def from_states(cls, states: Sequence[State], skills: Sequence[int]) -> Trajectory:
        """From world States and the skill commanded on each (-1 where none)."""
        return cls(time_s=[s.time_s for s in states], pose=[tuple(s.robot) for s in states],
                   ball=[s.ball for s in states], skill=list(skills), fallen=[s.fallen for s in states],
                   falls=[s.falls for s in states])

    @classmethod
    def from_episode(cls, trace: Sequence[tuple[State, Any]], final: State) -> Trajectory:
        """From an episode's (state, commanded skill) trace and its final State: `EpisodeResult.trace`
        and `.final`, which is also what the Trainer's saved trials rebuild (`web.trialfile`)."""
        return cls.from_states([s for s, _ in trace] + [final], [int(k) for _, k in trace] + [-1])


@dataclass(frozen=True)
class TrialMetrics:
    """Seed A's per-trial numbers (NaN where the event never happened)."""

    success: bool
    time_dis: float
    angle: float
    time_total: float
    action_changes: int
    falls: int
    end_time: float
    cycles: int


def straight_deg_array(pose: np.ndarray, ball: np.ndarray, goal_xy: tuple[float, float]) -> np.ndarray:
    """Seed A's straight (deg, [0, 180]) per cycle: angle between robot->ball and robot->goal."""
    a = np.arctan2(ball[:, 1] - pose[:, 1], ball[:, 0] - pose[:, 0])
    b = np.arctan2(goal_xy[1] - pose[:, 1], goal_xy[0] - pose[:, 0])
    return np.degrees(np.abs((a - b + np.pi) % (2.0 * np.pi) - np.pi))


def success_mask(traj: Trajectory, goal_xy: tuple[float, float], th: TrialThresholds) -> np.ndarray:
    """Per cycle: the referee's test (standing at the point behind the ball, facing the goal)."""
    gx, gy = goal_xy
    dx, dy = traj.ball[:, 0] - gx, traj.ball[:, 1] - gy
    norm = np.hypot(dx, dy)
    safe = np.where(norm < 1e-9, 1.0, norm)
    tx = np.where(norm < 1e-9, traj.ball[:, 0] - th.behind_distance, traj.ball[:, 0] + th.behind_distance * dx / safe)
    ty = np.where(norm < 1e-9, traj.ball[:, 1], traj.ball[:, 1] + th.behind_distance * dy / safe)
    x, y, theta = traj.pose[:, 0], traj.pose[:, 1], traj.pose[:, 2]
    at_target = np.hypot(x - tx, y - ty) <= th.target_tolerance
    err = np.degrees(np.arctan2(gy - y, gx - x) - theta)
    err = wrap_deg_incl_180_array(err)
    return ~traj.fallen & at_target & (np.abs(err) <= th.facing_tolerance_deg)


def _first(mask: np.ndarray) -> int:
    hits = np.flatnonzero(mask)
    return int(hits[0]) if hits.size else -1


def trial_metrics(traj: Trajectory, goal_xy: tuple[float, float], th: TrialThresholds = TrialThresholds()) -> TrialMetrics:
    """The metrics of one trial from its per-cycle arrays (see the module docstring)."""
    t = traj.time_s - traj.time_s[0]
    dist = np.hypot(traj.ball[:, 0] - traj.pose[:, 0], traj.ball[:, 1] - traj.pose[:, 1])
    straight = straight_deg_array(traj.pose, traj.ball, goal_xy)
    at_ball = dist <= th.reach_radius
    i_dis = _first(at_ball)
    i_total = _first(at_ball & ~traj.fallen & (straight <= th.straight_tolerance_deg))
    i_end = _first(success_mask(traj, goal_xy, th))
    nan = float("nan")
    commanded = traj.skill[traj.skill >= 0]
    changes = int(np.count_nonzero(commanded[1:] != commanded[:-1])) if commanded.size > 1 else 0
    return TrialMetrics(
        success=i_end >= 0,
        time_dis=float(t[i_dis]) if i_dis >= 0 else nan,
        angle=float(straight[i_dis]) if i_dis >= 0 else nan,
        time_total=float(t[i_total]) if i_total >= 0 else nan,
        action_changes=changes,
        falls=int(traj.falls[-1] - traj.falls[0]),
        end_time=float(t[i_end]) if i_end >= 0 else float(t[-1]),
        cycles=len(traj),
    )


# ---- placements -----------------------------------------------------------------------------------------
#: Placement lists: "trial" = the test placements of Tables 4 and 5; "validation" = the placements an
#: experiment chooses engine options on (a separate seed namespace: never a test placement).
NAMESPACES: tuple[str, ...] = ("trial", "validation")


def trial_seed(master_seed: int, index: int, namespace: str = "trial") -> int:
    """The seed of trial `index` of a run with `master_seed` (stable across Python versions)."""
    if namespace not in NAMESPACES:
        raise SoccerdecideError(f"unknown placement list '{namespace}' (expected one of: {', '.join(NAMESPACES)})")
    return random.Random(f"{namespace}:{int(master_seed)}:{int(index)}").getrandbits(62)


def trial_placements(n: int, seed: int = 0, field: Field | str = "simspark",
                     namespace: str = "trial") -> list[tuple[int, Placement]]:
    """(trial seed, placement) for trials 0..n-1: the same list for every controller and the Trainer.

    `namespace="validation"` gives the validation list (disjoint seeds, for choosing engine options).
    """
    if n < 1:
        raise SoccerdecideError(f"the number of trials must be at least 1 (got {n})")
    fld = get_field(field)
    out = []
    for i in range(n):
        s = trial_seed(seed, i, namespace)
        out.append((s, draw_placement(s, fld)))
    return out


# ---- running -------------------------------------------------------------------------------------------
class ControllerSpec(Protocol):
    """A picklable recipe for a controller: worker processes build their own from it."""

    name: str
    label: str

    def build(self) -> Controller: ...


@dataclass(frozen=True)
class OperatorSpec:
    """A simulated person (expert, footballer, regular) or the naive controller, by name.

    People are built with `pauses=False`: in a trial STOP ends the trial (the Trainer's timer), so
    nobody presses it to think.
    """

    name: str

    @property
    def label(self) -> str:
        return make_controller(self.name).label

    def build(self) -> Controller:
        return make_controller(self.name, pauses=False)


@dataclass(frozen=True)
class WorldSpec:
    name: str = "kinematic"
    profile: str = "t1"
    field: str = "simspark"


@dataclass
class TrialResult:
    """One controller on one placement."""

    controller: str
    trial: int
    seed: int
    placement: Placement
    metrics: TrialMetrics
    trajectory: Trajectory | None = None

    def row(self) -> dict[str, Any]:
        """A flat CSV row."""
        b, r = self.placement.ball, self.placement.robot
        return {"controller": self.controller, "trial": self.trial, "seed": self.seed,
                "ball_x": b[0], "ball_y": b[1], "robot_x": r[0], "robot_y": r[1], "robot_theta": r[2],
                **asdict(self.metrics)}


@dataclass
class TaskOutput:
    results: list[TrialResult]
    latencies_ns: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))


def run_trial(world, controller: Controller, seed: int, placement: Placement, th: TrialThresholds,
              keep_trajectory: bool = False) -> tuple[TrialMetrics, Trajectory]:
    """One trial: the episode runner with the referee's end test; metrics from the ground truth."""
    states: list[State] = []
    skills: list[int] = []

    def record(state: State, skill) -> None:
        states.append(state)
        skills.append(int(skill))

    res = run_episode(world, controller, seed, ball=placement.ball, robot=placement.robot, goal=th.goal,
                      timeout_s=th.timeout_s, on_cycle=record)
    states.append(res.final)
    skills.append(-1)
    traj = Trajectory.from_states(states, skills)
    return trial_metrics(traj, world.field.opp_goal, th), traj


def _run_task(spec: ControllerSpec, world_spec: WorldSpec, items: list[tuple[int, int, Placement]],
              th: TrialThresholds, keep: frozenset[int]) -> TaskOutput:
    """Worker: one controller on a group of trials (index, seed, placement)."""
    world = make_world(world_spec.name, world_spec.profile, world_spec.field)
    ctrl = spec.build()
    out = []
    for index, seed, placement in items:
        metrics, traj = run_trial(world, ctrl, seed, placement, th)
        out.append(TrialResult(spec.name, index, seed, placement, metrics, traj if index in keep else None))
    world.close()
    lat = getattr(ctrl, "latencies_ns", None)
    return TaskOutput(out, np.asarray(lat() if callable(lat) else [], dtype=np.int64))


def run_trials(specs: Sequence[ControllerSpec], n: int, seed: int = 0, *, world: WorldSpec = WorldSpec(),
               thresholds: TrialThresholds = TrialThresholds(), jobs: int = 1, keep_trajectories: int = 0,
               progress: Callable[[str, int], None] | None = None, namespace: str = "trial") -> dict[str, TaskOutput]:
    """Every controller of `specs` on the same `n` placements; `progress(controller, trials done)`.

    Returns controller name -> TaskOutput with the results in trial order (identical for any `jobs`)
    and, for engine controllers, every decision's latency. Trajectories are kept for the first
    `keep_trajectories` trials (for plots). `namespace` picks the placement list ("trial" or "validation").
    """
    if jobs < 1:
        raise SoccerdecideError(f"--jobs must be at least 1 (got {jobs})")
    names = [s.name for s in specs]
    if len(set(names)) != len(names):
        raise SoccerdecideError(f"controller names must be unique (got {', '.join(names)})")
    placements = trial_placements(n, seed, world.field, namespace)
    items = [(i, s, p) for i, (s, p) in enumerate(placements)]
    keep = frozenset(range(min(keep_trajectories, n)))
    tasks = [(spec, items[a:a + TRIALS_PER_TASK]) for spec in specs for a in range(0, n, TRIALS_PER_TASK)]
    outputs: dict[str, TaskOutput] = {s.name: TaskOutput([]) for s in specs}
    lat_parts: dict[str, list[np.ndarray]] = {s.name: [] for s in specs}
    for (spec, group), out in zip(tasks, ordered_map(jobs, [(_run_task, (spec, world, group, thresholds, keep))
                                                         for spec, group in tasks]), strict=True):
        outputs[spec.name].results.extend(out.results)
        lat_parts[spec.name].append(out.latencies_ns)
        if progress is not None:
            progress(spec.name, len(group))
    for name, parts in lat_parts.items():
        outputs[name].latencies_ns = np.concatenate(parts) if parts else np.zeros(0, dtype=np.int64)
    return outputs
