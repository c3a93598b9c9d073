"""The Trainer's session: seed A's Toolkit Trainer as a plain Python class (no web code in here).

The three parts of the seed's tool, as messages (`handle(message) -> reply`):

- Connection: `connect` (operator name, optional file name) builds the world (`worlds.make_world`);
  `disconnect` finishes the data file and releases the world.
- Drop Ball: `drop` with mode `random` (seeded), `place` (a clicked point) or `throw` (a point and a
  velocity). The robot stays where it stands unless the drop gives a pose or asks for a random one.
  Every drop starts a new episode.
- Action: `action` (one of the six skills, latched like a game controller's selection) and `stop`.

`tick()` is one 20 ms cycle; the web app calls it at 50 Hz (real time). The world is stepped only
while an action is active: STOP freezes it (the world interface has no "stand" command; the operator
thinks while nothing moves, and logging is paused). Logging follows the seed and `humanoid.collect`:
while an action is active, one row per cycle, the features of the State the command was given on
plus the command, except while the robot lies or gets up. Rows are appended and flushed one by one by
`RowRecorder` (journal `<file>.partial.csv`); `disconnect` (or closing the server) writes the final
file atomically.

Trial mode (`trial_start`): the robot and ball are placed from the same seeded placement list as the
automated trials; the timer starts with the first action; the trial ends when the humanoid referee
says the robot stands behind the ball facing the goal, at STOP, at the timeout, or at disconnect.
Each finished trial is written by `trialfile.write_trial` under `<data>/trials/`; trials log no
dataset rows (they are evaluation, not training data).

When the last browser leaves (`viewer_left`), the session does what STOP does to the world (it
freezes; a running trial is kept, its clock is the world's and does not run); nothing is lost, since
every row is already flushed.

Correction mode (`engine_load`, `engine_drive`, `retrain`; `web.correction`): a model file from the
data folder becomes the engine (optionally with the dataset it learned from); `engine_drive` lets it
drive the robot; any action key takes over (the person drives; each logged row holds the person's
choice as label and the engine's proposal for the same state, in a corrections file with
`humanoid.corrections.correction_schema()`: round, source `correction`, engine_skill, driver);
`engine_drive` again hands back. `retrain` fits the next round's model on the base data's critical
rows and every correction row, writes it under `models/` and loads it in place. Engine-driven
cycles log nothing: nobody labelled them.
"""

from __future__ import annotations

import math
import random
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from soccerdecide import __version__
from soccerdecide.data.io import FORMATS
from soccerdecide.data.recorder import RowRecorder, journal_path
from soccerdecide.data.schema import Provenance
from soccerdecide.errors import SoccerdecideError
from soccerdecide.humanoid.collect import created_at
from soccerdecide.humanoid.corrections import correction_schema
from soccerdecide.humanoid.episode import DEFAULT_GOAL, DEFAULT_TIMEOUT_S
from soccerdecide.humanoid.features import FEATURE_NAMES, LABEL, features_from_state, humanoid_schema
from soccerdecide.humanoid.field import get_field
from soccerdecide.humanoid.placements import Placement, draw_placement
from soccerdecide.humanoid.skills import SKILL_NAMES, Skill, parse_skill
from soccerdecide.humanoid.trials import trial_seed
from soccerdecide.humanoid.world import HumanoidWorld, State
from soccerdecide.humanoid.worlds import make_world
from soccerdecide.web.correction import CorrectionMode, RetrainResult
from soccerdecide.web.paths import PathError, resolve_in_folder, slug
from soccerdecide.web.trialfile import write_trial

#: Keyboard controls: KeyboardEvent.key (lower case) -> action; "stop" is STOP. Shown on the page.
KEYMAP: tuple[tuple[str, tuple[str, ...], str], ...] = (
    ("FORWARD_WALK", ("w", "arrowup"), "Forward"),
    ("TURN_LEFT", ("q", "arrowleft"), "Turn left"),
    ("TURN_RIGHT", ("e", "arrowright"), "Turn right"),
    ("LEFT_WALK", ("a",), "Left walk"),
    ("RIGHT_WALK", ("d",), "Right walk"),
    ("BACKWARD_WALK", ("s", "arrowdown"), "Backward"),
    ("stop", (" ", "x"), "STOP"),
)
MESSAGE_TYPES: tuple[str, ...] = ("connect", "disconnect", "operator", "drop", "action", "stop", "trial_start",
                                  "engine_load", "engine_drive", "retrain")
#: Keys that hand the robot (back) to the loaded engine in correction mode.
ENGINE_KEYS: tuple[str, ...] = ("g", "enter")
DROP_MODES: tuple[str, ...] = ("random", "place", "throw")
MAX_THROW_SPEED = 12.0  # m/s; a hard kick in the 3D league is about 10 m/s
MAX_OPERATOR_LEN = 40
TRIAL_SEED_RULE = ("trial i of list seed S: placement_seed = soccerdecide.humanoid.trials.trial_seed(S, i), "
                   "placement = soccerdecide.humanoid.placements.draw_placement(placement_seed, field)")


class TrainerError(SoccerdecideError):
    """A message the session cannot carry out; the text is shown to the operator as it is."""


def trial_placement_seed(seed: int, index: int) -> int:
    """The seed of trial `index` of the placement list `seed`: the automated trials' own rule."""
    return trial_seed(seed, index)


def trial_placement(seed: int, index: int, world_field) -> Placement:
    """Placement `index` of the seeded trial list `seed` on `world_field`."""
    return draw_placement(trial_placement_seed(seed, index), world_field)


@dataclass(frozen=True)
class TrainerConfig:
    """What the server was started with (the CLI's options)."""

    data_dir: Path
    world: str = "kinematic"
    profile: str = "t1"
    field: str = "simspark"
    seed: int = 0
    trials: int = 100
    trial_timeout_s: float = DEFAULT_TIMEOUT_S

    def check(self) -> None:
        if not self.data_dir.is_dir():
            raise SoccerdecideError(f"data folder '{self.data_dir}' does not exist")
        if self.trials < 1:
            raise SoccerdecideError(f"--trials must be at least 1 (got {self.trials})")
        if not self.trial_timeout_s > 0:
            raise SoccerdecideError(f"--trial-timeout must be positive (got {self.trial_timeout_s})")


@dataclass
class TrialRun:
    """A trial in progress: its placement, and (state, command) per cycle since the first action."""

    index: int
    placement_seed: int
    placement: Placement
    started_at: str
    trace: list[tuple[State, Skill]] = field(default_factory=list)
    changes: int = 0
    last: Skill | None = None

    @property
    def started(self) -> bool:
        return bool(self.trace)


def _numbers(value: object, n: int, what: str) -> tuple[float, ...]:
    """`value` as n finite numbers, or a TrainerError naming `what`."""
    if (not isinstance(value, list | tuple) or len(value) != n
            or not all(isinstance(v, int | float) and not isinstance(v, bool) for v in value)):
        raise TrainerError(f"{what} must be a list of {n} numbers, got {value!r}")
    out = tuple(float(v) for v in value)
    if not all(math.isfinite(v) for v in out):
        raise TrainerError(f"{what} must be finite numbers, got {value!r}")
    return out


def _operator_name(value: object) -> str:
    if not isinstance(value, str) or not value.strip():
        raise TrainerError("operator name is empty: type your name in Connection")
    name = value.strip()
    if len(name) > MAX_OPERATOR_LEN:
        raise TrainerError(f"operator name is longer than {MAX_OPERATOR_LEN} characters")
    if any(ord(c) < 32 or ord(c) == 127 for c in name):
        raise TrainerError("operator name contains control characters")
    return name


def throw_ball(world: HumanoidWorld, velocity: tuple[float, float]) -> None:
    """Give the ball a velocity (m/s, field frame) right after a drop, through the world's `throw_ball`;
    a world that cannot is one line for the operator."""
    try:
        world.throw_ball(*velocity)
    except SoccerdecideError as exc:
        raise TrainerError(f"{exc} (use a drop without velocity)") from None


class TrainerSession:
    """One Trainer: a world, the operator's commands, the data file, trials. See the module docstring."""

    def __init__(self, config: TrainerConfig,
                 world_factory: Callable[[str, str, str], HumanoidWorld] = make_world) -> None:
        config.check()
        self.config = config
        self.data_dir = config.data_dir.resolve()
        self._world_factory = world_factory
        self.world: HumanoidWorld | None = None
        self.operator = ""
        self.action: Skill | None = None
        self.episode = -1  # number of the current episode in the file (-1: no drop yet)
        self.rows = 0
        self.output: Path | None = None
        self.recorder: RowRecorder | None = None
        self.trial: TrialRun | None = None
        self.last_trial: dict[str, Any] | None = None
        self.finished_files: list[str] = []
        self.trials_written = 0
        self.next_trial = 0
        self.viewers = 0
        self.paused_reason: str | None = None
        self.dropped = False  # a drop since connect / the last trial: data actions are allowed
        self._draws = 0
        self.correction: CorrectionMode | None = None
        self.driver: str | None = None  # correction mode: "engine" or "person" while the world runs
        self._correction_stem = ""

    # ------------------------------------------------------------------ messages
    def handle(self, message: object) -> dict[str, Any]:
        """Carry out one message from the page; returns a reply, raises TrainerError for a bad one."""
        if not isinstance(message, Mapping):
            raise TrainerError(f"a message must be a JSON object, got {type(message).__name__}")
        kind = message.get("type")
        if kind not in MESSAGE_TYPES:
            if kind is None:
                raise TrainerError(f"message has no 'type' (expected one of: {', '.join(MESSAGE_TYPES)})")
            raise TrainerError(f"unknown message type {kind!r} (expected one of: {', '.join(MESSAGE_TYPES)})")
        handler = getattr(self, f"_on_{kind}")
        reply = handler(message) or {}
        return {"ok": True, "type": kind, **reply}

    def _require_world(self) -> HumanoidWorld:
        if self.world is None:
            raise TrainerError("not connected: press Connect first")
        return self.world

    def _on_connect(self, msg: Mapping) -> dict[str, Any]:
        if self.world is not None:
            raise TrainerError("already connected (Disconnect first)")
        operator = _operator_name(msg.get("operator"))
        name = msg.get("file")
        if name is None or (isinstance(name, str) and not name.strip()):
            output = self._default_output(operator)
        else:
            if not isinstance(name, str):
                raise TrainerError(f"file name must be text, got {name!r}")
            output = self._check_output(name)
        world = self._world_factory(self.config.world, self.config.profile, self.config.field)
        try:
            world.reset(self._draw_seed())
        except Exception:
            world.close()
            raise
        self.world, self.operator, self.output = world, operator, output
        self.rows, self.episode, self.action, self.recorder = 0, -1, None, None
        self.paused_reason, self.dropped = None, False
        return {"file": self._rel(output)}

    def _check_output(self, name: str) -> Path:
        try:
            path = resolve_in_folder(self.data_dir, name)
        except PathError as exc:
            raise TrainerError(str(exc)) from None
        if path.suffix.lower() not in FORMATS:
            raise TrainerError(f"file '{name}': unknown file type '{path.suffix or '(none)'}' "
                               f"(known: {', '.join(FORMATS)})")
        if path.exists() or journal_path(path).exists():
            raise TrainerError(f"file '{name}' already exists in the data folder (choose another name)")
        return path

    def _default_output(self, operator: str) -> Path:
        stamp = created_at().replace(":", "").replace("-", "").replace("+0000", "Z")
        return self._free_name(f"trainer-{slug(operator)}-{stamp}")

    def _on_disconnect(self, msg: Mapping) -> dict[str, Any]:
        self._require_world()
        return self._disconnect()

    def _disconnect(self) -> dict[str, Any]:
        try:
            trial = self._end_trial("aborted") if self.trial is not None else None
            written = self._finish_file()  # a full disk: one line saying where the rows are kept
        finally:
            world, self.world = self.world, None
            self.action = None
            self.correction, self.driver = None, None
            if world is not None:
                world.close()
        return {"file": written, "rows": self.rows, "trial": trial}

    def _finish_file(self) -> str | None:
        """Write the final data file (atomically) and forget the recorder; None if nothing was logged."""
        if self.recorder is None:
            return None
        recorder, self.recorder = self.recorder, None
        if recorder.failed is not None:
            recorder.abandon()
            raise TrainerError(f"{self._rel(recorder.journal)}: the journal could not be written ({recorder.failed}); "
                               f"its {recorder.rows} rows are kept: `soccerdecide data convert` recovers them")
        recorder.close()
        rel = self._rel(recorder.output)
        self.finished_files.append(rel)
        return rel

    def _on_operator(self, msg: Mapping) -> dict[str, Any]:
        name = _operator_name(msg.get("name"))
        if self.trial is not None:
            raise TrainerError("cannot change the operator during a trial")
        self.operator = name
        return {"operator": name}

    def _on_drop(self, msg: Mapping) -> dict[str, Any]:
        world = self._require_world()
        if self.trial is not None:
            raise TrainerError("a trial is running: finish it (STOP) before dropping the ball")
        mode = msg.get("mode", "random")
        if mode not in DROP_MODES:
            raise TrainerError(f"unknown drop mode {mode!r} (expected one of: {', '.join(DROP_MODES)})")
        seed = self._draw_seed()
        drawn = draw_placement(seed, world.field)
        ball: tuple[float, float]
        if mode == "random":
            ball = drawn.ball
        elif mode == "place" or msg.get("ball") is not None:
            ball = _numbers(msg.get("ball"), 2, "drop: 'ball'")  # type: ignore[assignment]
        else:  # a throw without a point starts from a random one
            ball = drawn.ball
        velocity = None
        if mode == "throw":
            velocity = _numbers(msg.get("velocity"), 2, "drop: 'velocity'")
            speed = math.hypot(*velocity)
            if speed > MAX_THROW_SPEED:
                raise TrainerError(f"throw speed {speed:.3g} m/s is above {MAX_THROW_SPEED:g} m/s")
        robot_msg = msg.get("robot")
        if robot_msg is None:
            cur = world.state.robot if world.state is not None else drawn.robot
            robot = (float(cur[0]), float(cur[1]), float(cur[2]))
        elif robot_msg == "random":
            robot = drawn.robot
        else:
            robot = _numbers(robot_msg, 3, "drop: 'robot'")  # type: ignore[assignment]
        world.reset(seed, ball=ball, robot=robot)  # checks the field bounds (one-line errors)
        if velocity is not None:
            throw_ball(world, velocity)  # type: ignore[arg-type]
        self.action = None
        self.driver = None
        if self.correction is not None:
            self.correction.reset(seed, world.field)
        self.episode += 1
        self.dropped = True
        return {"episode": self.episode, "ball": list(ball), "robot": list(robot),
                "velocity": None if velocity is None else list(velocity)}

    def _on_action(self, msg: Mapping) -> dict[str, Any]:
        if "skill" not in msg:
            raise TrainerError("action message has no 'skill'")
        skill = parse_skill(msg["skill"])
        self._require_world()
        if self.trial is None and not self.dropped:
            raise TrainerError("no ball dropped yet: use Drop Ball first")
        self.action = skill
        self.paused_reason = None
        taking_over = self.driver == "engine"
        if self.correction is not None and self.trial is None:
            self.driver = "person"
        return {"action": skill.name, **({"took_over": True} if taking_over else {})}

    def _on_stop(self, msg: Mapping) -> dict[str, Any]:
        self.action = None
        self.driver = None
        self.paused_reason = None
        if self.trial is not None:
            return {"trial": self._end_trial("stopped")}
        return {}

    def _on_trial_start(self, msg: Mapping) -> dict[str, Any]:
        world = self._require_world()
        if self.trial is not None:
            raise TrainerError("a trial is already running (STOP ends it)")
        index = msg.get("index", self.next_trial)
        if index is None:
            index = self.next_trial
        if not isinstance(index, int) or isinstance(index, bool) or not 0 <= index < self.config.trials:
            raise TrainerError(f"trial index must be a whole number 0-{self.config.trials - 1}, got {index!r}")
        seed = trial_placement_seed(self.config.seed, index)
        placement = trial_placement(self.config.seed, index, world.field)
        world.reset(seed, ball=placement.ball, robot=placement.robot)
        self.action = None
        self.driver = None
        self.dropped = False  # after the trial, data collection starts with a new drop
        self.trial = TrialRun(index=index, placement_seed=seed, placement=placement, started_at=created_at())
        return {"trial": self._trial_view()}

    # ------------------------------------------------------------------ correction mode
    def _data_file(self, msg: Mapping, key: str, what: str) -> Path:
        name = msg.get(key)
        if not isinstance(name, str) or not name.strip():
            raise TrainerError(f"{what}: give the name of a file in the data folder")
        try:
            path = resolve_in_folder(self.data_dir, name.strip())
        except PathError as exc:
            raise TrainerError(f"{what}: {exc}") from None
        if not path.is_file():
            raise TrainerError(f"{what}: file '{name.strip()}' is not in the data folder")
        return path

    def _on_engine_load(self, msg: Mapping) -> dict[str, Any]:
        world = self._require_world()
        if self.trial is not None:
            raise TrainerError("a trial is running: finish it (STOP) before loading a model")
        path = self._data_file(msg, "file", "model")
        base = None
        if msg.get("data") not in (None, ""):
            from soccerdecide.data.io import read_dataset

            data_path = self._data_file(msg, "data", "base data")
            try:
                base = read_dataset(data_path)
            except SoccerdecideError as exc:
                raise TrainerError(f"base data: {exc}") from None
            if list(base.feature_names) != list(FEATURE_NAMES) or len(base.schema.classes) != len(SKILL_NAMES):
                raise TrainerError(f"base data: '{msg['data']}' is not a humanoid dataset")
        try:
            corr = CorrectionMode(path, self.data_dir / "models", base)
        except SoccerdecideError as exc:
            raise TrainerError(f"model: {exc}") from None
        self._finish_file()  # correction rows go to a file of their own (more columns)
        self.correction, self.driver, self.action = corr, None, None
        corr.reset(0, world.field)
        stamp = created_at().replace(":", "").replace("-", "").replace("+0000", "Z")
        self._correction_stem = f"corrections-{slug(self.operator)}-{stamp}"
        self.output = self._free_name(self._correction_stem)
        self.rows = 0
        return {"model": self._rel(path), "kind": corr.kind, "round": corr.round, "text": corr.text,
                "file": self._rel(self.output), "base_rows": 0 if base is None else base.n_rows}

    def _free_name(self, stem: str) -> Path:
        """`<stem>.csv` in the data folder, or `<stem>-2.csv`, ...: the first name no file or journal has."""
        for k in range(1, 10_000):
            path = self.data_dir / (f"{stem}.csv" if k == 1 else f"{stem}-{k}.csv")
            if not path.exists() and not journal_path(path).exists():
                return path
        raise TrainerError("no free file name in the data folder")  # pragma: no cover

    def _on_engine_drive(self, msg: Mapping) -> dict[str, Any]:
        self._require_world()
        if self.correction is None:
            raise TrainerError("no model loaded: load one in Correction first")
        if self.trial is not None:
            raise TrainerError("a trial is running: the engine drives only outside trials")
        if not self.dropped:
            raise TrainerError("no ball dropped yet: use Drop Ball first")
        self.action = None
        self.driver = "engine"
        self.paused_reason = None
        return {"driver": "engine", "round": self.correction.round}

    def begin_retrain(self) -> Callable[[], RetrainResult]:
        """Check and start a retrain: the returned job fits and writes the model (may run in a thread)."""
        corr = self.correction
        if corr is None:
            raise TrainerError("no model loaded: load one in Correction first")
        if corr.busy:
            raise TrainerError("a retrain is already running")
        job = corr.retrain_job(self._correction_stem)
        corr.busy = True
        return job

    def finish_retrain(self, result: RetrainResult | None) -> dict[str, Any]:
        """Load the retrained engine in place (None: the job failed; just clear the busy flag)."""
        corr = self.correction
        if corr is None:  # disconnected meanwhile: the model file is written, nothing to load it into
            return {"round": None if result is None else result.round}
        corr.busy = False
        if result is None:
            return {}
        corr.finish_retrain(result)
        return {"round": result.round, "model": self._rel(result.path), "rows": result.rows,
                "base_rows": result.base_rows, "correction_rows": result.correction_rows,
                "fit_s": result.fit_s, "text": result.text}

    def _on_retrain(self, msg: Mapping) -> dict[str, Any]:
        job = self.begin_retrain()
        try:
            result = job()
        except BaseException:
            self.finish_retrain(None)
            raise
        return self.finish_retrain(result)

    def _engine_view(self) -> dict[str, Any] | None:
        corr = self.correction
        if corr is None:
            return None
        last = corr.last_retrain
        return {"model": self._rel(corr.model_path), "kind": corr.kind, "round": corr.round, "driver": self.driver,
                "proposal": None if corr.proposal is None else corr.proposal.name, "corrections": len(corr.y),
                "busy": corr.busy,
                "last_retrain": None if last is None else {"round": last.round, "rows": last.rows,
                                                           "fit_s": last.fit_s}}

    # ------------------------------------------------------------------ the clock
    def tick(self) -> bool:
        """One 20 ms cycle: log, step the world with the active action, referee a trial. True if stepped."""
        world = self.world
        skill = self.action
        corr = self.correction if self.trial is None else None
        if world is None or (skill is None and not (corr is not None and self.driver == "engine")):
            return False
        state = world.state
        assert state is not None
        proposal = corr.propose(state) if corr is not None else None
        if corr is not None and self.driver == "engine":
            assert proposal is not None
            world.step(proposal)  # the engine drives: nobody labels the state, no row
            return True
        assert skill is not None
        trial = self.trial
        if trial is not None:
            if trial.last is not None and skill is not trial.last:
                trial.changes += 1
            trial.last = skill
            trial.trace.append((state, skill))
        elif not state.fallen:
            self._log(state, skill, world, proposal)
        new = world.step(skill)
        if trial is not None:
            if DEFAULT_GOAL.reached(new, world.field):
                self._end_trial("success")
            elif new.cycle >= round(self.config.trial_timeout_s / world.dt):
                self._end_trial("timeout")
        return True

    def _log(self, state: State, skill: Skill, world: HumanoidWorld, proposal: Skill | None = None) -> None:
        corr = self.correction
        if self.recorder is None:
            assert self.output is not None
            self.output.parent.mkdir(parents=True, exist_ok=True)
            schema = humanoid_schema() if corr is None else correction_schema()
            self.recorder = RowRecorder(self.output, schema, self._provenance(world))
        feats = features_from_state(state, world.field)
        meta: dict[str, Any] = {"episode": self.episode, "cycle": state.cycle, "time_s": state.time_s,
                                "operator": self.operator, "world": world.name}
        if corr is not None:
            meta.update({"round": corr.round, "source": "correction",
                         "engine_skill": -1 if proposal is None else int(proposal), "driver": "operator"})
        self.recorder.append(feats, int(skill), meta)
        if corr is not None:
            corr.add_row(feats, int(skill))
        self.rows += 1

    def _provenance(self, world: HumanoidWorld) -> Provenance:
        extra = {**world.info(), "operator": self.operator, "simulated_operator": False,
                 **({"correction_of": self._rel(self.correction.model_path)} if self.correction else {}),
                 "drop_seeds": f"draw n of the session: Random('trainer:{self.config.seed}:<n>').getrandbits(62)",
                 "logging": "one row per 20 ms cycle while an action is active, not while fallen"}
        return Provenance(source="soccerdecide trainer", seed=self.config.seed,
                          tool_version=f"soccerdecide {__version__}", created_at=created_at(), extra=extra)

    def _draw_seed(self) -> int:
        n = self._draws
        self._draws += 1
        return random.Random(f"trainer:{int(self.config.seed)}:{n}").getrandbits(62)

    # ------------------------------------------------------------------ trials
    def _end_trial(self, outcome: str) -> dict[str, Any]:
        trial, self.trial = self.trial, None
        assert trial is not None and self.world is not None
        world = self.world
        self.action = None
        self.next_trial = min(trial.index + 1, self.config.trials - 1)
        if not trial.started:
            self.last_trial = {"index": trial.index, "outcome": "cancelled", "files": None}
            return self.last_trial
        final = world.state
        assert final is not None
        meta = {
            "operator": self.operator,
            "simulated_operator": False,
            "world": world.info(),
            "placement_list": {"seed": self.config.seed, "length": self.config.trials, "rule": TRIAL_SEED_RULE},
            "index": trial.index,
            "placement_seed": trial.placement_seed,
            "placement": {"ball": list(trial.placement.ball), "robot": list(trial.placement.robot)},
            "goal": asdict(DEFAULT_GOAL),
            "timeout_s": self.config.trial_timeout_s,
            "outcome": outcome,
            "success": outcome == "success",
            "cycles": final.cycle,
            "time_s": final.time_s,
            "falls": final.falls,
            "action_changes": trial.changes,
            "started_at": trial.started_at,
            "tool_version": f"soccerdecide {__version__}",
        }
        folder = self.data_dir / "trials"
        base = f"{slug(self.operator)}-seed{self.config.seed}-trial{trial.index:03d}"
        stem, k = base, 1
        while (folder / f"{stem}.json").exists() or (folder / f"{stem}.csv").exists():
            k += 1
            stem = f"{base}-{k}"
        meta["attempt"] = k  # the k-th saved run of this trial by this operator
        csv_path, json_path = write_trial(folder, stem, meta, trial.trace, final)
        self.trials_written += 1
        self.last_trial = {"index": trial.index, "outcome": outcome, "time_s": final.time_s,
                           "falls": final.falls, "action_changes": trial.changes,
                           "files": [self._rel(json_path), self._rel(csv_path)]}
        return self.last_trial

    def _trial_view(self) -> dict[str, Any] | None:
        t = self.trial
        if t is None:
            return None
        state = self.world.state if self.world is not None else None
        return {"index": t.index, "started": t.started, "time_s": state.time_s if state and t.started else 0.0,
                "timeout_s": self.config.trial_timeout_s, "action_changes": t.changes,
                "falls": state.falls if state else 0,
                "placement": {"ball": list(t.placement.ball), "robot": list(t.placement.robot)}}

    # ------------------------------------------------------------------ browsers
    def viewer_joined(self) -> None:
        self.viewers += 1

    def viewer_left(self) -> None:
        """The last page gone: freeze the world as STOP does (a running trial is kept, its clock frozen)."""
        self.viewers = max(0, self.viewers - 1)
        if self.viewers == 0 and self.world is not None:
            if self.action is not None or self.driver == "engine":
                self.paused_reason = "browser disconnected: the world is paused"
            self.action = None
            self.driver = None

    def close(self) -> None:
        """Server shutdown: end a trial, write the data file, release the world. Safe to call twice."""
        if self.world is not None:
            self._disconnect()

    # ------------------------------------------------------------------ what the page shows
    def _rel(self, path: Path) -> str:
        try:
            return path.resolve().relative_to(self.data_dir).as_posix()
        except ValueError:  # pragma: no cover - every path is made inside the folder
            return str(path)

    def hello(self) -> dict[str, Any]:
        """Static facts for the page: field, skills, keys, world and trial list."""
        fld = self.world.field if self.world is not None else get_field(self.config.field)
        profile = getattr(self.world, "profile", None)  # the camera, where the world says (kinematic)
        fov, view = getattr(profile, "fov_deg", None), getattr(profile, "max_distance_m", None)
        return {
            "type": "hello",
            "world": self.config.world,
            "field": {"name": fld.name, "length": fld.length, "width": fld.width, "goal_width": fld.goal_width,
                      "border": fld.border},
            "skills": list(SKILL_NAMES),
            "keys": [{"action": a, "keys": list(k), "label": label} for a, k, label in KEYMAP],
            "engine_keys": list(ENGINE_KEYS),
            "features": [*FEATURE_NAMES, LABEL],
            "trials": {"seed": self.config.seed, "count": self.config.trials,
                       "timeout_s": self.config.trial_timeout_s},
            "camera": {"fov_deg": fov, "range_m": view},
            "data_dir": str(self.data_dir),
            "goal": asdict(DEFAULT_GOAL),
        }

    def snapshot(self) -> dict[str, Any]:
        """The live state for the page (JSON-ready)."""
        world = self.world
        snap: dict[str, Any] = {
            "type": "state", "connected": world is not None, "operator": self.operator,
            "action": None if self.action is None else self.action.name, "paused": self.paused_reason,
            "logging": {"recording": False, "rows": self.rows, "episode": self.episode,
                        "file": None if self.output is None else self._rel(self.output),
                        "journal": None if self.recorder is None else self._rel(self.recorder.journal),
                        "finished": self.finished_files[-5:]},
            "trial": self._trial_view(), "last_trial": self.last_trial, "next_trial": self.next_trial,
            "engine": self._engine_view(),
        }
        if world is None or world.state is None:
            return snap
        s = world.state
        fld = world.field
        feats = features_from_state(s, fld)
        snap.update({
            "cycle": s.cycle, "time_s": s.time_s,
            "robot": list(s.robot), "believed": list(s.believed), "ball": list(s.ball),
            "seen_ball": list(s.seen_ball), "ball_seen": s.ball_seen, "fallen": s.fallen, "falls": s.falls,
            "executed": None if s.skill is None else s.skill.name,
            "target": list(DEFAULT_GOAL.target(s.ball, fld)),
            "features": {**dict(zip(FEATURE_NAMES, feats, strict=True)),
                         LABEL: None if self.action is None else int(self.action)},
        })
        snap["logging"]["recording"] = (self.action is not None and self.trial is None and not s.fallen)
        return snap
