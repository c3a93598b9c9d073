"""Input sets of a humanoid decision engine: seed A's 8 columns, and two documented extensions.

* `seed`: seed A's Figure 3 columns (`features.FEATURE_NAMES`), nothing else. The seed-faithful set.
* `ego`: the 8 columns plus robot-relative values *derived from those same columns* (and the
  field's goal centre and the task's 0.3 m): distance and bearing to the point behind the ball,
  the robot's lateral offset from the goal-ball line, and the detour angle (seen from the ball, how
  far round the ball the robot still has to go). A learner on global coordinates has to rebuild
  these from products of several columns; length-1/2 fuzzy rules cannot.
* `skill`: the 8 columns plus `executing_skill`, the skill the robot is executing when the decision
  is taken (-1 before the first command and after getting up). The robot knows it; a person's choice
  depends on it (people keep what they are doing until there is a reason to change).
* `ego+skill`: both.
* `ego-only`: robot-relative inputs only: the four seed columns that already are (distance and
  direction to the ball and to the goal) and the four derived values; the field coordinates are
  left out (a length-2 rule cannot use them without the robot's heading anyway).
* `ego-frame`: `ego-only` plus the point behind the ball in the robot's frame (`target_ahead`,
  `target_left`), what a side or back step is decided on.

Any set is a tuple of column names from one pool (8 seed columns, 4 ego, 2 frame, the executing
skill); `feature_row` and `dataset_columns` compute only the groups a set needs.

`feature_row(state, goal, names)` gives one engine input from a State's world model;
`dataset_columns(X8, episodes, cycles, labels, names)` gives the same columns for a logged dataset
(the executing skill of a row is the label of the row logged on the previous cycle of its episode,
which is what `State.skill` holds when the robot stood on that cycle). Both use the same arithmetic,
so an engine meets exactly the inputs it learned from.
"""

from __future__ import annotations

import math

import numpy as np

from soccerdecide.angles import wrap_deg_incl_180_array as _wrap_deg_array
from soccerdecide.errors import SoccerdecideError
from soccerdecide.humanoid.features import FEATURE_NAMES, features_from_pose, wrap_deg
from soccerdecide.humanoid.world import State

BEHIND_DISTANCE = 0.3  # m: the task's point behind the ball (referee.BehindBallGoal default)

EGO_NAMES: tuple[str, ...] = ("distance_to_target", "theta_to_target", "lateral_offset", "detour_angle")
FRAME_NAMES: tuple[str, ...] = ("target_ahead", "target_left")
SKILL_NAME = "executing_skill"
#: seed A's columns that are already robot-relative (the other four are field coordinates)
RELATIVE_NAMES: tuple[str, ...] = ("distance_to_ball", "theta_to_ball", "theta_to_opp_goal", "distance_to_opp_goal")
EGO_UNITS = {"distance_to_target": "m", "theta_to_target": "deg", "lateral_offset": "m", "detour_angle": "deg",
             "target_ahead": "m", "target_left": "m",
             SKILL_NAME: "code"}
EGO_DESCRIPTIONS = {
    "distance_to_target": "distance from the robot to the point 0.3 m behind the ball (derived)",
    "theta_to_target": "direction of that point relative to the body heading, (-180, 180] (derived)",
    "lateral_offset": "signed distance of the robot from the goal-ball line, + = left of it seen from the goal "
                      "(derived)",
    "detour_angle": "seen from the ball, angle from the robot round to the target side, (-180, 180] (derived)",
    "target_ahead": "the point behind the ball in the robot's frame: metres ahead (- = behind) (derived)",
    "target_left": "the point behind the ball in the robot's frame: metres to the left (- = right) (derived)",
    SKILL_NAME: "skill being executed when the decision is taken (0-5, -1 none)",
}

FEATURE_SETS: dict[str, tuple[str, ...]] = {
    "seed": FEATURE_NAMES,
    "ego": (*FEATURE_NAMES, *EGO_NAMES),
    "skill": (*FEATURE_NAMES, SKILL_NAME),
    "ego+skill": (*FEATURE_NAMES, *EGO_NAMES, SKILL_NAME),
    "ego-only": (*RELATIVE_NAMES, *EGO_NAMES),
    "ego-frame": (*RELATIVE_NAMES, *EGO_NAMES, *FRAME_NAMES),
}
#: Controller-name suffix of each set in tables and results.json (frbcs_engine, frbcs_engine_ego, ...).
SUFFIX = {"seed": "", "ego": "_ego", "skill": "_skill", "ego+skill": "_ego_skill", "ego-only": "_ego_only",
          "ego-frame": "_ego_frame"}


def feature_set_of(names: list[str] | tuple[str, ...], source: str = "model") -> str:
    """The name of the feature set whose columns are exactly `names` (one-line error otherwise)."""
    names = tuple(names)
    for key, cols in FEATURE_SETS.items():
        if names == cols:
            return key
    cols = FEATURE_NAMES
    at = next((i for i, (a, b) in enumerate(zip(names, cols, strict=False)) if a != b), None)
    where = f"position {at}: '{names[at]}' vs '{cols[at]}'" if at is not None else f"{len(names)} columns"
    raise SoccerdecideError(f"{source}: model features do not match the domain's ({where}); known humanoid "
                            f"feature sets: {', '.join(FEATURE_SETS)}")


def check_feature_set(name: str) -> tuple[str, ...]:
    try:
        return FEATURE_SETS[name]
    except KeyError:
        raise SoccerdecideError(f"unknown feature set '{name}' (expected one of: {', '.join(FEATURE_SETS)})") from None


def _heading_and_target_one(f: tuple[float, ...] | list[float], goal: tuple[float, float]):
    """The robot's heading, the goal-to-ball unit vector and the point behind the ball (one row)."""
    _, _, bx, by, x, y, theta_goal, _ = f
    gx, gy = goal
    heading = math.atan2(gy - y, gx - x) - math.radians(theta_goal)
    ux, uy = bx - gx, by - gy
    n = math.hypot(ux, uy)
    ux, uy = (ux / n, uy / n) if n > 1e-9 else (1.0, 0.0)
    return heading, ux, uy, bx + BEHIND_DISTANCE * ux, by + BEHIND_DISTANCE * uy


def _ego(f: tuple[float, ...] | list[float], goal: tuple[float, float]) -> tuple[float, float, float, float]:
    """The 4 derived values from the 8 columns (scalar version of `_ego_columns`)."""
    bx, by, x, y = f[2], f[3], f[4], f[5]
    heading, ux, uy, tx, ty = _heading_and_target_one(f, goal)
    dist_t = math.hypot(tx - x, ty - y)
    theta_t = wrap_deg(math.degrees(math.atan2(ty - y, tx - x) - heading))
    lateral = (x - bx) * (-uy) + (y - by) * ux
    detour = wrap_deg(math.degrees(math.atan2(uy, ux) - math.atan2(y - by, x - bx)))
    return dist_t, theta_t, lateral, detour


def _frame(f: tuple[float, ...] | list[float], goal: tuple[float, float]) -> tuple[float, float]:
    """The target (the point behind the ball) in the robot's frame: metres ahead, metres to the left."""
    x, y = f[4], f[5]
    heading, _, _, tx, ty = _heading_and_target_one(f, goal)
    dx, dy = tx - x, ty - y
    c, s = math.cos(heading), math.sin(heading)
    return c * dx + s * dy, -s * dx + c * dy


def _layout(names: tuple[str, ...]) -> tuple[tuple[int, ...], bool, bool, bool]:
    """Where each column of `names` sits in [8 seed columns, 4 ego, 2 frame, skill], and what to compute."""
    try:
        return _LAYOUTS[names]
    except KeyError:
        pass
    pool = (*FEATURE_NAMES, *EGO_NAMES, *FRAME_NAMES, SKILL_NAME)
    unknown = [n for n in names if n not in pool]
    if unknown:
        raise SoccerdecideError(f"unknown humanoid feature '{unknown[0]}'")
    idx = tuple(pool.index(n) for n in names)
    lay = (idx, any(8 <= i < 12 for i in idx), any(12 <= i < 14 for i in idx), 14 in idx)
    _LAYOUTS[names] = lay
    return lay


_LAYOUTS: dict[tuple[str, ...], tuple[tuple[int, ...], bool, bool, bool]] = {}


def feature_row(state: State, goal: tuple[float, float], names: tuple[str, ...]) -> np.ndarray:
    """One engine input (float64) for the set with columns `names`, from the State's world model."""
    base = features_from_pose(state.believed, state.seen_ball, goal)
    if names is FEATURE_NAMES or names == FEATURE_NAMES:
        return np.array(base, dtype=np.float64)
    idx, ego, frame, skill = _layout(names)
    row = [*base, *(_ego(base, goal) if ego else (0.0,) * 4), *(_frame(base, goal) if frame else (0.0, 0.0)),
           (-1.0 if state.skill is None else float(int(state.skill))) if skill else 0.0]
    return np.array([row[i] for i in idx], dtype=np.float64)


def _heading_and_target(X8: np.ndarray, goal: tuple[float, float]):
    bx, by, x, y, theta_goal = X8[:, 2], X8[:, 3], X8[:, 4], X8[:, 5], X8[:, 6]
    gx, gy = goal
    heading = np.arctan2(gy - y, gx - x) - np.radians(theta_goal)
    ux, uy = bx - gx, by - gy
    n = np.hypot(ux, uy)
    small = n <= 1e-9
    safe = np.where(small, 1.0, n)
    ux, uy = np.where(small, 1.0, ux / safe), np.where(small, 0.0, uy / safe)
    return heading, ux, uy, bx + BEHIND_DISTANCE * ux, by + BEHIND_DISTANCE * uy


def _ego_columns(X8: np.ndarray, goal: tuple[float, float]) -> np.ndarray:
    bx, by, x, y = X8[:, 2], X8[:, 3], X8[:, 4], X8[:, 5]
    heading, ux, uy, tx, ty = _heading_and_target(X8, goal)
    dist_t = np.hypot(tx - x, ty - y)
    theta_t = _wrap_deg_array(np.degrees(np.arctan2(ty - y, tx - x) - heading))
    lateral = (x - bx) * (-uy) + (y - by) * ux
    detour = _wrap_deg_array(np.degrees(np.arctan2(uy, ux) - np.arctan2(y - by, x - bx)))
    return np.column_stack([dist_t, theta_t, lateral, detour])


def _frame_columns(X8: np.ndarray, goal: tuple[float, float]) -> np.ndarray:
    x, y = X8[:, 4], X8[:, 5]
    heading, _, _, tx, ty = _heading_and_target(X8, goal)
    dx, dy = tx - x, ty - y
    c, s = np.cos(heading), np.sin(heading)
    return np.column_stack([c * dx + s * dy, -s * dx + c * dy])


def executing_skill_column(episodes: np.ndarray, cycles: np.ndarray, labels: np.ndarray) -> np.ndarray:
    """Per row: the label of the row logged on the previous cycle of the same episode, else -1."""
    episodes, cycles, labels = np.asarray(episodes), np.asarray(cycles), np.asarray(labels)
    out = np.full(labels.shape[0], -1.0)
    if labels.shape[0] > 1:
        follows = (episodes[1:] == episodes[:-1]) & (cycles[1:] == cycles[:-1] + 1)
        out[1:][follows] = labels[:-1][follows]
    return out


def dataset_columns(X8: np.ndarray, names: tuple[str, ...], goal: tuple[float, float], *,
                    episodes: np.ndarray | None = None, cycles: np.ndarray | None = None,
                    labels: np.ndarray | None = None) -> np.ndarray:
    """The columns of set `names` for rows of a logged dataset (X8 = the 8 seed columns, in order)."""
    X8 = np.asarray(X8, dtype=np.float64)
    idx, ego, frame, skill = _layout(tuple(names))
    n = X8.shape[0]
    parts = [X8, _ego_columns(X8, goal) if ego else np.zeros((n, 4)),
             _frame_columns(X8, goal) if frame else np.zeros((n, 2))]
    if skill:
        if episodes is None or cycles is None or labels is None:
            raise SoccerdecideError("the 'skill' feature set needs the dataset's episode and cycle columns")
        parts.append(executing_skill_column(episodes, cycles, labels)[:, None])
    else:
        parts.append(np.zeros((n, 1)))
    return np.ascontiguousarray(np.hstack(parts)[:, list(idx)])
