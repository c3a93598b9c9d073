"""The supervisor monitor of seed B (section 3.3) as a plain Python class (no web code in here).

A person replays a game log, stops at each situation (a cycle where a player, not a goalie, can
kick the ball; play_on only unless `--all-modes`), sees the attributes the player's own egocentric
world model gives and the scheme's suggestion, and picks one of the 15 actions. Each choice is a
seed B `Example` (labeller "human") in one examples file, the same file kind the automatic
labellers write (`soccer2d.labels.examples`).

Saving: after every label and every undo the whole file is written again atomically
(`write_examples`), so the file on disk is always the session's state: a crash loses nothing and a
restart resumes (the examples already in the file mark their situations as labelled). Examples in
the file from other logs, or of situations outside this session's list, are kept untouched. The
file lists examples in the order they were labelled (a relabelled situation moves to the end), so
its last row of this log is always the most recent label.

Undo: the session keeps a history of its own changes; undo reverts the last one (removes a new
label, or restores the label a relabel replaced) and goes back to that situation. After a restart
the history is empty and undo removes the last human label of this log in the file.

`handle(message)` takes the page's commands (`label`, `accept`, `undo`, `goto`, `next`, `prev`,
`skip`) and returns the new state; bad input raises `SupervisorError` naming the field.

Two tabs (or a tab and a script) on one session: `label` and `accept` name the situation they
label and `undo` the situation whose label it reverts (`state()["undo_situation"]`); when the
session has moved on (another tab labelled or navigated), the command is refused with
`SupervisorConflict` (409) and changes nothing, so a label never lands on a situation the person
did not see. Two processes on one examples file: the session holds an exclusive lock on it
(`filelock.FileLock`) from start to `close()`; a second one fails at start with one line.

Correcting a model (`model=PATH`, issue 17): the page also shows what a trained model (a tree team's
`model:PATH`, any 2D model file) decides at each situation, beside the scheme's suggestion, and each
label is stored with both in `<examples>.decisions.csv` (`decisions_path`: the situation's key, the
label, the scheme's action and rule, the model's action and the model file), written atomically with
the examples after every label and undo. The examples file itself stays seed B's format, so
`soccerdecide train c45 <examples>` retrains the team on its corrected games.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from soccerdecide.data import make_provenance
from soccerdecide.errors import SoccerdecideError
from soccerdecide.filelock import FileLock
from soccerdecide.soccer2d.labels.examples import Example, read_examples, write_examples
from soccerdecide.soccer2d.labels.labelling import example_of
from soccerdecide.soccer2d.labels.replay import GOALIE_FLAG, SIDES, Replay, Situation, SituationRef
from soccerdecide.soccer2d.server._defaults import SERVER_DEFAULTS
from soccerdecide.soccer2d.server.params import (
    GOAL_AREA_LENGTH,
    GOAL_AREA_WIDTH,
    GOAL_DEPTH,
    KICK_OFF_CLEAR_DISTANCE,
    PENALTY_AREA_LENGTH,
    PENALTY_AREA_WIDTH,
    PITCH_LENGTH,
    PITCH_WIDTH,
)
from soccerdecide.soccer2d.team.actions import DESCRIPTIONS, Action
from soccerdecide.soccer2d.team.attributes import FEATURES
from soccerdecide.soccer2d.team.regions import REGION_NAMES
from soccerdecide.soccer2d.team.scheme import Decision, decide

LABELLER = "human"
#: Keyboard keys (KeyboardEvent.key, lower case) of the 15 actions: digits for 1..10, mnemonic
#: letters for the rest (s shoot, c clear, t turn, w switch wing, o kick out). Shown on the buttons.
ACTION_KEYS: dict[Action, str] = {
    Action.DRIBBLE: "1", Action.OUTPLAY_OPPONENT: "2", Action.DIRECT_PASS_ATTACK: "3",
    Action.THROUGH_PASS: "4", Action.LEADING_PASS: "5", Action.DIRECT_PASS_BUILDUP: "6",
    Action.BACK_PASS: "7", Action.FORWARD_PASS: "8", Action.CROSS: "9", Action.HOLD_BALL: "0",
    Action.SHOOT: "s", Action.CLEAR_BALL: "c", Action.TURN_TO_OPPONENT_GOAL: "t",
    Action.SWITCH_WING: "w", Action.KICK_OUT: "o",
}
#: The other keys: (command, keys, what it does). The page handles play/step itself.
CONTROL_KEYS: tuple[tuple[str, tuple[str, ...], str], ...] = (
    ("accept", ("enter",), "accept the scheme's suggestion"),
    ("undo", ("backspace", "z"), "undo the last label"),
    ("next", ("n",), "next situation"),
    ("prev", ("p",), "previous situation"),
    ("skip", ("u",), "skip to the next unlabelled situation"),
    ("play", (" ",), "play / pause the replay"),
    ("step", ("arrowright",), "one frame forward"),
    ("back", ("arrowleft",), "one frame back"),
    ("home", ("home",), "back to the situation's frame"),
)
COMMANDS: tuple[str, ...] = ("label", "accept", "undo", "goto", "next", "prev", "skip")
DECISION_COLUMNS: tuple[str, ...] = ("log", "cycle", "stoppage", "side", "unum", "label", "labeller", "scheme",
                                     "scheme_rule", "model", "model_file")
assert sorted(ACTION_KEYS) == list(Action) and len(set(ACTION_KEYS.values())) == len(Action)


class SupervisorError(SoccerdecideError):
    """A command the session cannot carry out; `field` names the bad part of the input, if any."""

    def __init__(self, message: str, field: str | None = None) -> None:
        super().__init__(message)
        self.field = field


class SupervisorConflict(SupervisorError):
    """The command names a situation that is not the one it would apply to (another tab moved on)."""


class SaveError(SupervisorError):
    """The examples file could not be written (the label or undo was not applied)."""


def decisions_path(examples_path: Path) -> Path:
    """`<examples file>.decisions.csv`: each label with the scheme's and the model's decisions."""
    return examples_path.with_name(examples_path.name + ".decisions.csv")


def default_examples_path(log: Path, folder: Path | None = None) -> Path:
    """`<folder or the log's folder>/<log name without .rcg[.gz]>.examples.csv`."""
    name = log.name
    for suffix in (".rcg.gz", ".rcg", ".gz"):
        if name.endswith(suffix):
            name = name[: -len(suffix)]
            break
    return (folder if folder is not None else log.parent) / f"{name}.examples.csv"


def open_replay(log: Path) -> Replay:
    """The log opened for replay; a missing file or a file that is no game log is one clear line."""
    if not log.exists():
        raise SoccerdecideError(f"log '{log}' not found")
    if log.is_dir():
        raise SoccerdecideError(f"log '{log}' is a folder, not a game log")
    try:
        return Replay.open(log)
    except SoccerdecideError:
        raise
    except (OSError, EOFError, UnicodeDecodeError) as exc:  # e.g. a broken gzip stream, a binary file
        raise SoccerdecideError(f"{log}: not a readable game log ({type(exc).__name__}: {exc})") from None


def _display(value: float, feature) -> str:
    if value is None or not math.isfinite(value):
        return "unknown"
    if feature.kind == "discrete":
        code = int(value)
        if feature.name == "MyCurrentPlayingRegion" and code in REGION_NAMES:
            return f"{code} ({REGION_NAMES[code]})"
        return feature.values[code] if 0 <= code < len(feature.values) else f"code {code}"
    if feature.unit == "count":
        return str(int(value))
    return f"{value:.1f} {feature.unit}".strip()


def attribute_rows(values: np.ndarray) -> list[dict[str, Any]]:
    """The 35 attributes as the page shows them: name, unit, readable value (value names, 'unknown')."""
    rows = []
    for f, v in zip(FEATURES, values, strict=True):
        v = float(v)
        rows.append({"name": f.name, "unit": f.unit, "kind": f.kind, "description": f.description,
                     "value": v if math.isfinite(v) else None, "text": _display(v, f)})
    return rows


def parse_action(value: object) -> Action:
    """An action number 1..15 (or its name, e.g. "SHOOT"); anything else names the field."""
    number = value
    if isinstance(value, str) and value.strip().upper() in Action.__members__:
        return Action[value.strip().upper()]
    if isinstance(value, str) and value.strip().isdigit():
        number = int(value.strip())
    if isinstance(number, int) and not isinstance(number, bool) and 1 <= number <= len(Action):
        return Action(number)
    raise SupervisorError(f"unknown action {value!r}: give a number 1..15 ({Action(1).name} .. {Action(15).name})",
                          field="action")


def _index(value: object, n: int, what: str) -> int:
    if not isinstance(value, int) or isinstance(value, bool):
        raise SupervisorError(f"{what} must be a whole number, got {value!r}", field=what)
    if not 0 <= value < n:
        span = f"0..{n - 1}" if n else "none"
        raise SupervisorError(f"{what} {value} is out of range (this log has {n} {what}s: {span})", field=what)
    return value


@dataclass(frozen=True)
class _Change:
    """One change of the examples list, to undo it: the new example's key, what it replaced (and where)."""

    key: tuple
    previous: Example | None
    previous_at: int | None


class SupervisorSession:
    """One log being labelled into one examples file."""

    def __init__(self, replay: Replay, examples_path: Path, *, sides: tuple[str, ...] = SIDES,
                 playmodes: tuple[str, ...] | None = ("play_on",), log_path: Path | None = None,
                 model: Path | None = None) -> None:
        self.replay = replay
        self.model_path = Path(model) if model is not None else None
        self.model = None
        if self.model_path is not None:
            from soccerdecide.engine.soccer2d import ModelSelector

            self.model = ModelSelector(self.model_path)  # a bad model file fails here, in one line
        self._model_actions: dict[int, Action] = {}
        self.examples_path = Path(examples_path)
        self.log_path = log_path
        self.sides = tuple(sides)
        self.playmodes = playmodes
        self.refs: list[SituationRef] = replay.situation_refs(sides=self.sides, playmodes=playmodes)
        self._ref_index = {self._key_of(r): i for i, r in enumerate(self.refs)}
        self._at_frame: dict[int, list[int]] = {}
        for i, r in enumerate(self.refs):
            self._at_frame.setdefault(r.frame, []).append(i)
        self._situations: dict[int, Situation] = {}
        self._decisions: dict[int, Decision] = {}
        self.lock = FileLock(self.examples_path, "supervisor")
        if self.examples_path.parent.is_dir():
            self.lock.acquire()  # before reading: one writer (a missing folder: taken before the first save)
        try:
            self.examples: list[Example] = self._load()
            self._decisions_file_rows = self._read_decisions()
        except BaseException:
            self.lock.release()
            raise
        self.loaded = len(self.examples)
        self.history: list[_Change] = []
        self.saves = 0
        self.saved_at: str | None = None
        self.message = ""
        self.pos: int | None = self._first_unlabelled(0) if self.refs else None
        if self.pos is None and self.refs:
            self.pos = 0

    # ------------------------------------------------------------------ setup

    def close(self) -> None:
        """Release the examples file (another supervisor may then open it). Safe to call twice."""
        self.lock.release()

    def __enter__(self) -> SupervisorSession:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _key_of(self, ref: SituationRef) -> tuple:
        return (self.replay.name, ref.time, ref.stoppage, ref.side, ref.unum)

    def _load(self) -> list[Example]:
        p = self.examples_path
        if not p.exists():
            return []
        if p.is_dir():
            raise SoccerdecideError(f"examples file '{p}' is a folder")
        return read_examples(p)  # not a seed B examples file: one DataError line naming it

    # ------------------------------------------------------------------ lookups

    def situation(self, i: int) -> Situation:
        if i not in self._situations:
            self._situations[i] = self.replay.situation(self.refs[i])
        return self._situations[i]

    def suggestion(self, i: int) -> Decision:
        if i not in self._decisions:
            self._decisions[i] = decide(self.situation(i).ego)
        return self._decisions[i]

    def model_decision(self, i: int) -> Action | None:
        """What the loaded model decides at situation `i` (None without a model)."""
        if self.model is None:
            return None
        if i not in self._model_actions:
            number = self.model.actions[self.model._decide(self.situation(i).attributes)]
            self._model_actions[i] = Action(int(number))
        return self._model_actions[i]

    def _labels(self) -> dict[tuple, Example]:
        return {e.key: e for e in self.examples}

    def label_of(self, i: int) -> Example | None:
        key = self._key_of(self.refs[i])
        for e in reversed(self.examples):
            if e.key == key:
                return e
        return None

    def labels(self) -> list[int]:
        """Per situation: the action number labelled (any labeller), 0 when unlabelled."""
        known = self._labels()
        return [int(known[k].action) if (k := self._key_of(r)) in known else 0 for r in self.refs]

    @property
    def labelled(self) -> int:
        """Situations of this session's list that have a label."""
        known = self._labels()
        return sum(1 for r in self.refs if self._key_of(r) in known)

    def _first_unlabelled(self, start: int) -> int | None:
        """The first unlabelled situation at or after `start`, wrapping around; None if all are labelled."""
        labels = self.labels()
        n = len(labels)
        for k in range(n):
            i = (start + k) % n
            if not labels[i]:
                return i
        return None

    # ------------------------------------------------------------------ saving

    def _save(self) -> None:
        prov = make_provenance("soccerdecide supervisor", None, log=self.replay.name)
        try:
            self.lock.acquire()
            write_examples(self.examples, self.examples_path, prov)
            if self.model is not None or self._decisions_file_rows:
                self._write_decisions()
        except SoccerdecideError as exc:
            reason = getattr(exc, "reason", str(exc))
            raise SaveError(f"cannot save the examples to '{self.examples_path}' ({reason}); nothing was changed") \
                from None
        except OSError as exc:
            raise SaveError(f"cannot save the examples to '{self.examples_path}' "
                                  f"({exc.strerror or exc}); nothing was changed") from None
        self.saves += 1
        self.saved_at = time.strftime("%H:%M:%S")

    def _decision_row(self, e: Example) -> list[str]:
        """The stored decisions of one label: kept from the file, or computed for this session's situations."""
        kept = self._decisions_file_rows.get(e.key)
        i = self._ref_index.get(e.key)
        if i is None or (kept is not None and kept[5] == str(int(e.action))):  # as shown when it was labelled
            return kept if kept is not None else [*map(str, e.key), str(int(e.action)), e.labeller, "", "", "", ""]
        d = self.suggestion(i)
        m = self.model_decision(i)
        return [*map(str, e.key), str(int(e.action)), e.labeller, str(int(d.action)), d.rule,
                "" if m is None else str(int(m)), "" if self.model_path is None else str(self.model_path)]

    def _write_decisions(self) -> None:
        import csv

        from soccerdecide.atomicio import atomic_write

        rows = [self._decision_row(e) for e in self.examples]
        with atomic_write(decisions_path(self.examples_path)) as fh:
            w = csv.writer(fh, lineterminator="\n")
            w.writerow(DECISION_COLUMNS)
            w.writerows(rows)
        self._decisions_file_rows = {(r[0], int(r[1]), int(r[2]), r[3], int(r[4])): r for r in rows}

    def _read_decisions(self) -> dict[tuple, list[str]]:
        import csv

        path = decisions_path(self.examples_path)
        if not path.is_file():
            return {}
        out = {}
        with open(path, newline="", encoding="utf-8") as fh:
            reader = csv.reader(fh)
            header = next(reader, None)
            if header != list(DECISION_COLUMNS):
                raise SoccerdecideError(f"{path}: not a decisions file (header {header!r})")
            for n, r in enumerate(reader, start=2):
                if len(r) != len(DECISION_COLUMNS) or not (r[1].isdigit() and r[2].isdigit() and r[4].isdigit()):
                    raise SoccerdecideError(f"{path}, row {n}: expected {len(DECISION_COLUMNS)} fields "
                                            "(log, cycle, stoppage, side, unum, ...)")
                out[(r[0], int(r[1]), int(r[2]), r[3], int(r[4]))] = r
        return out

    def _apply(self, new_list: list[Example]) -> None:
        """Make `new_list` the examples and save it; on a failed save the old list stays."""
        old = self.examples
        self.examples = new_list
        try:
            self._save()
        except Exception:
            self.examples = old
            raise

    # ------------------------------------------------------------------ commands

    def _need_situation(self) -> int:
        if self.pos is None:
            raise SupervisorError("this log has no situation to label (no kickable ball for the chosen side "
                                  "and play modes)", field="situation")
        return self.pos

    def _check_current(self, situation: object, what: str) -> int:
        """The current situation, if `situation` names it (None: no check); SupervisorConflict if not."""
        i = self._need_situation()
        if situation is None:
            return i
        k = _index(situation, len(self.refs), "situation")
        if k != i:
            raise SupervisorConflict(
                f"{what} refused: situation {k} ({self._who(self.refs[k])}) is not the current one; the session "
                f"is at situation {i} ({self._who(self.refs[i])}), moved there by another tab or script: "
                "nothing was changed, the page now shows the current situation", field="situation")
        return i

    def undo_target(self) -> int | None:
        """The situation whose label `undo` would revert (None: nothing to undo)."""
        if self.history:
            return self._ref_index.get(self.history[-1].key)
        mine = [e for e in self.examples if e.labeller == LABELLER and e.key in self._ref_index]
        return self._ref_index[mine[-1].key] if mine else None

    def label(self, action: object, situation: object = None) -> dict[str, Any]:
        """Label the current situation (replacing a label it had), save, go to the next unlabelled one.

        `situation`: the index the caller shows; when given and not the current one, SupervisorConflict."""
        act = parse_action(action)
        i = self._check_current(situation, "label")
        s = self.situation(i)
        example = example_of(self.replay, s, int(act), LABELLER)
        key = example.key
        at = next((k for k, e in enumerate(self.examples) if e.key == key), None)
        previous = self.examples[at] if at is not None else None
        new_list = [e for e in self.examples if e.key != key] + [example]
        self._apply(new_list)
        self.history.append(_Change(key, previous, at))
        who = self._who(self.refs[i])
        was = f" (was {int(previous.action)} {previous.action.name})" if previous is not None else ""
        nxt = self._first_unlabelled(i + 1)
        self.message = f"{who}: {int(act)} {act.name}{was}; saved"
        if nxt is None:
            self.message += f"; all {len(self.refs)} situations are labelled"
        else:
            self.pos = nxt
        return self.state()

    def accept(self, situation: object = None) -> dict[str, Any]:
        """Label the current situation with the scheme's suggestion."""
        i = self._check_current(situation, "accept")
        return self.label(int(self.suggestion(i).action))

    def undo(self, situation: object = None) -> dict[str, Any]:
        """Revert the last label (restoring what it replaced) and go back to that situation.

        `situation`: the situation whose label the caller means to revert (`undo_situation` of its
        state); when given and not the one undo would revert, SupervisorConflict."""
        if situation is not None:
            target = self.undo_target()
            k = _index(situation, len(self.refs), "situation")
            if target != k:
                now = "nothing is left to undo" if target is None else \
                    f"the last label is now situation {target}'s ({self._who(self.refs[target])})"
                raise SupervisorConflict(f"undo refused: it would not revert situation {k} ({self._who(self.refs[k])}): "
                                         f"{now}, labelled by another tab or script; nothing was changed",
                                         field="situation")
        if self.history:
            change = self.history[-1]
            new_list = [e for e in self.examples if e.key != change.key]
            if change.previous is not None:
                new_list.insert(min(change.previous_at or 0, len(new_list)), change.previous)
            self._apply(new_list)
            self.history.pop()
            key = change.key
        else:
            mine = [k for k, e in enumerate(self.examples)
                    if e.labeller == LABELLER and e.key in self._ref_index]
            if not mine:
                raise SupervisorError("nothing to undo: no human label of this log's situations")
            key = self.examples[mine[-1]].key
            self._apply([e for k, e in enumerate(self.examples) if k != mine[-1]])
        i = self._ref_index.get(key)
        if i is not None:
            self.pos = i
        self.message = f"undone: {self._who(self.refs[i]) if i is not None else key}; saved"
        return self.state()

    def goto(self, situation: object) -> dict[str, Any]:
        self.pos = _index(situation, len(self.refs), "situation")
        self.message = ""
        return self.state()

    def _from_frame(self, from_frame: object) -> int | None:
        if from_frame is None:
            return None
        return _index(from_frame, len(self.replay), "frame")

    def next(self, from_frame: object = None) -> dict[str, Any]:
        """The next situation: after the current one, or after `from_frame` when the replay moved away."""
        i = self._need_situation()
        frame = self._from_frame(from_frame)
        if frame is None or frame == self.refs[i].frame:
            target = i + 1
        else:
            target = next((k for k, r in enumerate(self.refs) if r.frame > frame), len(self.refs))
        if target >= len(self.refs):
            raise SupervisorError("no situation after this one (the end of the log)", field="situation")
        self.pos, self.message = target, ""
        return self.state()

    def prev(self, from_frame: object = None) -> dict[str, Any]:
        i = self._need_situation()
        frame = self._from_frame(from_frame)
        if frame is None or frame == self.refs[i].frame:
            target = i - 1
        else:
            target = max((k for k, r in enumerate(self.refs) if r.frame < frame), default=-1)
        if target < 0:
            raise SupervisorError("no situation before this one (the start of the log)", field="situation")
        self.pos, self.message = target, ""
        return self.state()

    def skip(self) -> dict[str, Any]:
        """Leave this situation as it is and go to the next unlabelled one."""
        i = self._need_situation()
        nxt = self._first_unlabelled(i + 1)
        if nxt is None or nxt == i:
            self.message = f"no other unlabelled situation (all {len(self.refs)} labelled"
            self.message += ")" if nxt is None else " but this one)"
        else:
            self.pos, self.message = nxt, ""
        return self.state()

    def handle(self, message: object) -> dict[str, Any]:
        """One command from the page: {"type": "label", "action": 3}, {"type": "undo"}, ..."""
        if not isinstance(message, dict):
            raise SupervisorError("a command must be a JSON object with a 'type'", field="type")
        kind = message.get("type")
        if kind == "undo" and self.undo_target() is None:
            raise SupervisorError("nothing to undo: no human label of this log's situations")
        if kind == "label":
            if "action" not in message:
                raise SupervisorError("label needs an 'action' (1..15)", field="action")
            parse_action(message["action"])  # a bad action is named before a missing situation
        if kind in ("label", "accept", "undo") and message.get("situation") is None:
            what = "the situation it labels" if kind != "undo" else "the situation whose label it reverts"
            raise SupervisorError(f"{kind} needs a 'situation': {what} (the index the page shows; "
                                  "GET /api/state gives 'position' and 'undo_situation')", field="situation")
        if kind == "label":
            if "action" not in message:
                raise SupervisorError("label needs an 'action' (1..15)", field="action")
            return self.label(message["action"], message["situation"])
        if kind == "accept":
            return self.accept(message["situation"])
        if kind == "undo":
            return self.undo(message["situation"])
        if kind == "goto":
            if "situation" not in message:
                raise SupervisorError("goto needs a 'situation' index", field="situation")
            return self.goto(message["situation"])
        if kind == "next":
            return self.next(message.get("from_frame"))
        if kind == "prev":
            return self.prev(message.get("from_frame"))
        if kind == "skip":
            return self.skip()
        raise SupervisorError(f"unknown command type {kind!r} (known: {', '.join(COMMANDS)})", field="type")

    # ------------------------------------------------------------------ what the page shows

    def _who(self, ref: SituationRef) -> str:
        return f"cycle {ref.time}" + (f".{ref.stoppage}" if ref.stoppage else "") + f" {ref.side}{ref.unum}"

    def hello(self) -> dict[str, Any]:
        """What does not change during the session: the log, the field, the actions and their keys."""
        left, right = self.replay.log.team_names
        sp = self.replay.log.server_param
        return {
            "type": "hello",
            "log": self.replay.name,
            "log_path": str(self.log_path) if self.log_path is not None else self.replay.name,
            "teams": [left, right],
            "frames": len(self.replay),
            "sides": list(self.sides),
            "playmodes": list(self.playmodes) if self.playmodes is not None else None,
            "situations": [{"index": i, "frame": r.frame, "time": r.time, "stoppage": r.stoppage,
                            "side": r.side, "unum": r.unum} for i, r in enumerate(self.refs)],
            "actions": [{"number": int(a), "name": a.name, "description": DESCRIPTIONS[a], "key": ACTION_KEYS[a]}
                        for a in Action],
            "keys": [{"command": c, "keys": list(k), "label": t} for c, k, t in CONTROL_KEYS],
            "features": [{"name": f.name, "unit": f.unit, "kind": f.kind, "values": list(f.values)}
                         for f in FEATURES],
            "field": {"length": PITCH_LENGTH, "width": PITCH_WIDTH,
                      "goal_width": float(sp.get("goal_width", SERVER_DEFAULTS["goal_width"])), "goal_depth": GOAL_DEPTH,
                      "penalty_length": PENALTY_AREA_LENGTH, "penalty_width": PENALTY_AREA_WIDTH,
                      "goal_area_length": GOAL_AREA_LENGTH, "goal_area_width": GOAL_AREA_WIDTH,
                      "centre_circle": KICK_OFF_CLEAR_DISTANCE,
                      "ball_decay": float(sp.get("ball_decay", SERVER_DEFAULTS["ball_decay"]))},
            "examples_file": str(self.examples_path.resolve()),
            "model_file": None if self.model_path is None else str(self.model_path),
            "decisions_file": str(decisions_path(self.examples_path).resolve()),
        }

    def state(self) -> dict[str, Any]:
        """The current situation (attributes, suggestion, label), the counters and the save status."""
        current = None
        if self.pos is not None:
            i = self.pos
            ref = self.refs[i]
            s = self.situation(i)
            d = self.suggestion(i)
            lab = self.label_of(i)
            kick = self.replay.kick_at(ref.frame, ref.side, ref.unum)
            current = {
                "index": i, "frame": ref.frame, "time": ref.time, "stoppage": ref.stoppage, "side": ref.side,
                "unum": ref.unum, "playmode": s.playmode, "who": self._who(ref),
                "attributes": attribute_rows(s.attributes),
                "suggestion": {"action": int(d.action), "name": d.action.name, "rule": d.rule},
                "model": None if (m := self.model_decision(i)) is None else {"action": int(m), "name": m.name},
                "label": None if lab is None else {"action": int(lab.action), "name": lab.action.name,
                                                   "labeller": lab.labeller},
                "kicked": None if kick is None else {
                    "power": kick.power if math.isfinite(kick.power) else None,
                    "direction": kick.direction if math.isfinite(kick.direction) else None},
            }
        mine = sum(1 for e in self.examples if e.log == self.replay.name)
        return {
            "type": "state",
            "position": self.pos,
            "situation": current,
            "labels": self.labels(),
            "labelled": self.labelled,
            "total": len(self.refs),
            "file_rows": len(self.examples),
            "log_rows": mine,
            "examples_file": str(self.examples_path.resolve()),
            "saved": self.examples_path.exists(),
            "saves": self.saves,
            "saved_at": self.saved_at,
            "can_undo": (undo := self.undo_target()) is not None,
            "undo_situation": undo,
            "message": self.message,
        }

    def frame(self, index: object) -> dict[str, Any]:
        """One frame of the replay as the page draws it (every player on the field, the ball, who can kick)."""
        i = _index(index, len(self.replay), "frame")
        show = self.replay.frames[i]
        kickable = set(self.replay.kickable_players(i))
        players = [{"side": p.side, "unum": p.unum, "x": p.x, "y": p.y, "body": p.body, "neck": p.neck,
                    "view_width": p.view_width, "goalie": bool(p.state & GOALIE_FLAG),
                    "kickable": (p.side, p.unum) in kickable}
                   for p in show.players if p.state]
        here = self._at_frame.get(i, [])
        return {"type": "frame", "index": i, "time": show.time, "stoppage": self.replay.stoppage[i],
                "playmode": show.playmode, "score": list(show.score), "ball": list(show.ball),
                "players": players, "situations": here}
