"""The file format of a Trainer trial: a per-cycle trajectory (CSV) and a summary (JSON) beside it.

`<stem>.csv` has one row per cycle: the State the operator's command was given on and that command
(`skill`, label 0-5); the last row is the final State with an empty `skill`. This is exactly
`EpisodeResult.trace` plus `EpisodeResult.final` of the automated episode runner, so the trial metrics
of seed A's Tables 4 and 5 (time_dis, angle, time_total, action changes, falls) are computed from a
person's trial the same way as from an engine's or a simulated operator's: `read_trial(path).result`
is an `EpisodeResult` rebuilt State by State (floats written with `repr`, so they round-trip exactly).

Columns (ground truth first, then the robot's world model):
  cycle, time_s                  cycles since the trial's reset (the timer starts with the first command)
  x, y, theta                    true robot pose (m, m, rad)
  ball_x, ball_y                 true ball position (m)
  fallen, falls                  1 while lying or getting up; falls so far
  executed                       State.skill: the skill executed in this cycle (empty before the first
                                 command and while fallen)
  believed_x, believed_y, believed_theta, seen_ball_x, seen_ball_y, ball_seen, ball_seen_cycle
                                 the world model (State.believed, seen_ball, ball_seen, ball_seen_cycle)
  skill                          the command given on this State (empty in the final row)

`<stem>.json` (format "soccerdecide-trainer-trial", version 1): operator, world info, the placement and
the seeded list it comes from, the goal test, timeout, outcome and the summary (success, cycles,
time_s, falls, action_changes), and the name of the CSV. Both files are written atomically.
"""

from __future__ import annotations

import csv
import io
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from soccerdecide.atomicio import atomic_write
from soccerdecide.errors import DataError
from soccerdecide.humanoid.episode import EpisodeResult
from soccerdecide.humanoid.skills import Skill
from soccerdecide.humanoid.world import Pose, State

FORMAT = "soccerdecide-trainer-trial"
FORMAT_VERSION = 1
COLUMNS: tuple[str, ...] = (
    "cycle", "time_s", "x", "y", "theta", "ball_x", "ball_y", "fallen", "falls", "executed",
    "believed_x", "believed_y", "believed_theta", "seen_ball_x", "seen_ball_y", "ball_seen",
    "ball_seen_cycle", "skill",
)


def _row(state: State, skill: Skill | None) -> list[str]:
    f = repr
    return [
        str(state.cycle), f(float(state.time_s)), f(float(state.robot.x)), f(float(state.robot.y)),
        f(float(state.robot.theta)), f(float(state.ball[0])), f(float(state.ball[1])),
        str(int(state.fallen)), str(int(state.falls)), "" if state.skill is None else str(int(state.skill)),
        f(float(state.believed.x)), f(float(state.believed.y)), f(float(state.believed.theta)),
        f(float(state.seen_ball[0])), f(float(state.seen_ball[1])), str(int(state.ball_seen)),
        str(int(state.ball_seen_cycle)), "" if skill is None else str(int(skill)),
    ]


def trajectory_csv(trace: list[tuple[State, Skill]], final: State) -> str:
    """The trajectory as CSV text (header + one row per decision + the final State)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(COLUMNS)
    for state, skill in trace:
        w.writerow(_row(state, skill))
    w.writerow(_row(final, None))
    return buf.getvalue()


def write_trial(folder: Path, stem: str, meta: dict[str, Any], trace: list[tuple[State, Skill]],
                final: State) -> tuple[Path, Path]:
    """Write `<stem>.csv` then `<stem>.json` (the JSON last: its presence means the trial is complete)."""
    folder.mkdir(parents=True, exist_ok=True)
    csv_path, json_path = folder / f"{stem}.csv", folder / f"{stem}.json"
    with atomic_write(csv_path, "w") as fh:
        fh.write(trajectory_csv(trace, final))
    doc = {"format": FORMAT, "format_version": FORMAT_VERSION, **meta, "trajectory": csv_path.name,
           "columns": list(COLUMNS)}
    with atomic_write(json_path, "w") as fh:
        fh.write(json.dumps(doc, indent=2, sort_keys=False) + "\n")
    return csv_path, json_path


@dataclass
class TrialRecord:
    """A trial read back: its JSON document and the trajectory as an EpisodeResult."""

    meta: dict[str, Any]
    result: EpisodeResult


def _state(row: dict[str, str], path: Path, line: int) -> tuple[State, Skill | None]:
    try:
        executed = None if row["executed"] == "" else Skill(int(row["executed"]))
        skill = None if row["skill"] == "" else Skill(int(row["skill"]))
        state = State(
            cycle=int(row["cycle"]), time_s=float(row["time_s"]),
            robot=Pose(float(row["x"]), float(row["y"]), float(row["theta"])),
            ball=(float(row["ball_x"]), float(row["ball_y"])), fallen=row["fallen"] == "1",
            falls=int(row["falls"]), skill=executed,
            believed=Pose(float(row["believed_x"]), float(row["believed_y"]), float(row["believed_theta"])),
            seen_ball=(float(row["seen_ball_x"]), float(row["seen_ball_y"])), ball_seen=row["ball_seen"] == "1",
            ball_seen_cycle=int(row["ball_seen_cycle"]),
        )
    except (KeyError, ValueError, TypeError) as exc:
        raise DataError(f"bad trajectory row ({exc})", file=path, row=line) from None
    return state, skill


def read_trial(json_path: str | Path) -> TrialRecord:
    """Read `<stem>.json` and its trajectory CSV; one-line DataError for a broken or foreign file."""
    json_path = Path(json_path)
    try:
        meta = json.loads(json_path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise DataError(f"cannot read ({exc.strerror})", file=json_path) from None
    except json.JSONDecodeError as exc:
        raise DataError(f"not JSON ({exc.msg} at line {exc.lineno})", file=json_path) from None
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        raise DataError(f"not a Trainer trial file (expected \"format\": \"{FORMAT}\")", file=json_path)
    if meta.get("format_version") != FORMAT_VERSION:
        raise DataError(f"trial format version {meta.get('format_version')!r} is not supported "
                        f"(this version reads {FORMAT_VERSION})", file=json_path)
    csv_path = json_path.with_name(str(meta.get("trajectory", "")))
    try:
        text = csv_path.read_text(encoding="utf-8")
    except OSError as exc:
        raise DataError(f"cannot read trajectory ({exc.strerror})", file=csv_path) from None
    reader = csv.DictReader(io.StringIO(text))
    if tuple(reader.fieldnames or ()) != COLUMNS:
        raise DataError(f"trajectory header is not {','.join(COLUMNS)}", file=csv_path, row=1)
    rows = [_state(r, csv_path, i + 2) for i, r in enumerate(reader)]
    if not rows or rows[-1][1] is not None:
        raise DataError("trajectory has no final row (empty 'skill')", file=csv_path)
    trace = [(s, k) for s, k in rows[:-1] if k is not None]
    if len(trace) != len(rows) - 1:
        raise DataError("only the final row may have an empty 'skill'", file=csv_path)
    final = rows[-1][0]
    start = rows[0][0]
    result = EpisodeResult(
        seed=int(meta.get("placement_seed", 0)), success=bool(meta.get("success", False)),
        cycles=final.cycle, time_s=final.time_s, falls=final.falls,
        action_changes=sum(1 for a, b in zip(trace, trace[1:], strict=False) if a[1] is not b[1]),
        start=start, final=final, trace=trace,
    )
    return TrialRecord(meta, result)


def read_trials(folder: str | Path, operator: str | None = None) -> list[TrialRecord]:
    """Every complete trial (`*.json`) in `folder`, optionally of one operator, by (operator, index, attempt)."""
    records = []
    for path in sorted(Path(folder).glob("*.json")):
        rec = read_trial(path)
        if operator is None or rec.meta.get("operator") == operator:
            records.append(rec)
    records.sort(key=lambda r: (str(r.meta.get("operator", "")), int(r.meta.get("index", 0)),
                                int(r.meta.get("attempt", 1))))
    return records
