"""Checking the observed labeller against known decisions: games of a team whose choices are recorded.

The scheme team (and the base team) execute a known meta-level action every time their ball holder
decides. `play_recorded` plays a game in the embedded simulator with the teams' `action_selector`
wrapped so that each choice is recorded per (time, side, unum), together with the action really
executed after the actions' own fallbacks (`DecisionRecorder`); `agreement` labels the same log with
`label_observed` and compares, giving the confusion matrix (true action x observed label, plus the
skipped situations).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

from soccerdecide.soccer2d.labels.observed import ObservedLabeller
from soccerdecide.soccer2d.labels.replay import Replay
from soccerdecide.soccer2d.team.actions import Action

SKIP = "skipped"
DecisionKey = tuple[int, str, int]  # (time, side, unum)


class DecisionRecorder:
    """Records, per ball-holder decision (time, side, unum), the action chosen and the one executed.

    The executed action differs when the chosen one falls back (seed B's actions do: a pass with no
    receiver holds the ball or dribbles, an outplay with nobody to outplay dribbles, ...). It is read
    from the actions really run: while recording, the action functions of `soccer2d.team.actions` are
    wrapped, and the innermost action run by `actions.execute` for the decision is the executed one.
    Use as a context manager around the match; `wrap(team, side)` before the match creates the agents.
    """

    def __init__(self) -> None:
        self.chosen: dict[DecisionKey, int] = {}
        self.executed: dict[DecisionKey, int] = {}
        self._key: DecisionKey | None = None
        self._chain: list[int] | None = None
        self._saved: dict[str, object] = {}

    def wrap(self, team, side: str) -> None:
        selector = team.action_selector

        def recording(attributes, ego) -> int:
            action = int(selector(attributes, ego))
            key = (int(ego.time), side, int(ego.unum))
            self.chosen[key] = action
            self._key = key
            return action

        team.action_selector = recording

    def __enter__(self) -> DecisionRecorder:
        from soccerdecide.soccer2d.team import actions as A

        def traced(action: int, fn):
            def run(ctx, c):
                if self._chain is not None:
                    self._chain.append(action)
                return fn(ctx, c)
            return run

        for action, fn in A.ACTIONS.items():
            self._saved[fn.__name__] = fn
            setattr(A, fn.__name__, traced(int(action), fn))
        execute = A.execute
        self._saved["execute"] = execute

        def run_execute(action, ctx, c):
            key, self._chain = self._key, []
            try:
                return execute(action, ctx, c)
            finally:
                chain, self._chain, self._key = self._chain, None, None
                if key is not None and key[0] == int(ctx.ego.time) and key[2] == int(ctx.ego.unum):
                    self.executed[key] = chain[-1] if chain else int(action)

        A.execute = run_execute
        return self

    def __exit__(self, *exc) -> None:
        from soccerdecide.soccer2d.team import actions as A

        for name, fn in self._saved.items():
            setattr(A, name, fn)
        self._saved.clear()


def play_recorded(seed: int, cycles: int, folder: str | Path, *, left: str = "scheme", right: str = "base",
                  name: str | None = None) -> tuple[Path, DecisionRecorder]:
    """Play `left` against `right` for `cycles`, logging .rcg/.rcl into `folder`; both teams' decisions.

    Base-family teams play with `defend=False` (and the base team with seed B's holder, not the
    offence planner, whose kicks are not the 15 actions): against pressing and tackling teams (the default
    since issue #18) a decision is often cut short by the opponent, and the observed labeller then
    reads another outcome (agreement 0.70 instead of 0.90 on the same set-up, measured in #18)."""
    from soccerdecide.soccer2d.server.match import Match
    from soccerdecide.soccer2d.team.teams import make_team

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    stem = name or f"{left}_vs_{right}_{seed}"
    lt, rt = make_team(left, "S"), make_team(right, "B")
    for team in (lt, rt):  # decisions run to their outcome: no pressing or tackles cutting them short
        if hasattr(team, "defend"):
            team.defend = False
        if hasattr(team, "offence"):
            team.offence = False  # the base team's planner chooses kicks, not the 15 actions recorded here
    rec = DecisionRecorder()
    rec.wrap(lt, "l")
    rec.wrap(rt, "r")
    rcg, rcl = folder / f"{stem}.rcg", folder / f"{stem}.rcl"
    with rec:
        Match(lt, rt, seed=seed, rcg=rcg, rcl=rcl, kick_off_wait=2).run(cycles)
    return rcg, rec


@dataclass
class Agreement:
    """Per-situation comparison of recorded decisions with the observed labels."""

    confusion: Counter = field(default_factory=Counter)  # (true name, label name or SKIP) -> count

    def add(self, other: Agreement) -> None:
        self.confusion.update(other.confusion)

    def labelled(self, true: str | None = None) -> int:
        return sum(n for (t, p), n in self.confusion.items() if p != SKIP and (true is None or t == true))

    def total(self, true: str | None = None) -> int:
        return sum(n for (t, _), n in self.confusion.items() if true is None or t == true)

    def overall(self) -> float:
        """Share of labelled situations whose label is the action the team chose."""
        ok = sum(n for (t, p), n in self.confusion.items() if t == p)
        return ok / max(self.labelled(), 1)

    def recall(self, true: str) -> float:
        """Share of the labelled situations of a true action that got that label."""
        return self.confusion[(true, true)] / max(self.labelled(true), 1)

    def precision(self, label: str) -> float:
        got = sum(n for (_, p), n in self.confusion.items() if p == label)
        return self.confusion[(label, label)] / max(got, 1)

    def grouped(self, groups: dict[str, tuple[str, ...]]) -> float:
        """Agreement when actions are merged into groups (e.g. all passes); unlisted ones stay themselves."""
        of = {a: g for g, members in groups.items() for a in members}
        ok = sum(n for (t, p), n in self.confusion.items() if p != SKIP and of.get(t, t) == of.get(p, p))
        return ok / max(self.labelled(), 1)

    def table(self) -> str:
        """The confusion matrix as Markdown: rows = the recorded (true) action, columns = observed label."""
        names = [a.name for a in Action]
        rows = [n for n in names if self.total(n)]
        cols = [n for n in names if any(p == n for (_, p) in self.confusion)] + [SKIP]
        short = {n: "".join(w[0] for w in n.split("_")) if n != SKIP else "skip" for n in cols}
        head = "| true \\ observed | " + " | ".join(short[c] for c in cols) + " | n | agree |"
        out = [head, "|" + "---|" * (len(cols) + 3)]
        for r in rows:
            cells = [str(self.confusion[(r, c)]) if self.confusion[(r, c)] else "." for c in cols]
            out.append(f"| {r} | " + " | ".join(cells) + f" | {self.total(r)} | {self.recall(r):.2f} |")
        out.append("")
        out.append("Columns: " + ", ".join(f"{short[c]} = {c}" for c in cols) + ".")
        return "\n".join(out)


def agreement(replay: Replay, truth: dict[DecisionKey, int], sides: tuple[str, ...] = ("l", "r")) -> Agreement:
    """Label every situation (of the teams on `sides`) that has a recorded decision and compare."""
    lab = ObservedLabeller(replay)
    out = Agreement()
    for ref in replay.situation_refs(sides=sides):
        chosen = truth.get((ref.time, ref.side, ref.unum))
        if chosen is None:
            continue
        v = lab.verdict(ref.frame, ref.side, ref.unum)
        out.confusion[(Action(chosen).name, v.action.name if v.action is not None else SKIP)] += 1
    return out
