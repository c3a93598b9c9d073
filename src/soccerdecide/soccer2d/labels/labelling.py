"""Automatic labelling of a game log's situations into seed B examples.

A labeller takes a `Replay` and the situations to label and returns `Example`s. Two work without
a person: `scheme` (the supervision scheme's choice, the "ground truth" of seed B's Table 3) and
`observed` (what the player actually did next, from the kick and the ball's path; see
`observed.py`). The web supervisor (`web/supervisor_app.py`) is the third way, a person choosing.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.labels.examples import Example
from soccerdecide.soccer2d.labels.replay import SIDES, Replay, Situation
from soccerdecide.soccer2d.team.scheme import decide

Labeller = Callable[..., list[Example]]  # (replay, situations, **options) -> examples


def example_of(replay: Replay, s: Situation, action: int, labeller: str) -> Example:
    from soccerdecide.soccer2d.team.actions import Action

    return Example(s.attributes, Action(int(action)), replay.name, s.time, s.stoppage, s.side, s.unum, labeller)


def label_with_scheme(replay: Replay, situations: Sequence[Situation]) -> list[Example]:
    """Every situation labelled with the supervision scheme's decision."""
    return [example_of(replay, s, decide(s.ego).action, "scheme") for s in situations]


def _observed(replay: Replay, situations: Sequence[Situation], *, stats=None) -> list[Example]:
    from soccerdecide.soccer2d.labels.observed import label_observed

    return label_observed(replay, situations, stats=stats)


LABELLER_FUNCTIONS: dict[str, Labeller] = {"scheme": label_with_scheme, "observed": _observed}


def label_log(path: str, by: str, sides: tuple[str, ...], playmodes: tuple[str, ...] | None,
              with_stats: bool) -> tuple[list[Example], Any]:
    """The examples of one log (and, with `with_stats`, the observed labeller's counts): one task of `label_logs`."""
    options: dict[str, Any] = {}
    if with_stats:
        from soccerdecide.soccer2d.labels.observed import ObservedStats

        options["stats"] = ObservedStats()
    replay = Replay.open(path)
    situations = list(replay.situations(sides=sides, playmodes=playmodes))
    return LABELLER_FUNCTIONS[by](replay, situations, **options), options.get("stats")


def label_logs(paths: Iterable[str | Path], by: str, *, sides: tuple[str, ...] = SIDES,
               playmodes: tuple[str, ...] | None = ("play_on",), jobs: int = 1, stats=None) -> list[Example]:
    """Label the situations of every log with the labeller named `by`, in log order.

    `stats=ObservedStats()` collects the `observed` labeller's counts. Logs are labelled by `jobs`
    worker processes (or on the active cluster, `--cluster`), one task per log; the examples are the
    same, in the same order, for any `jobs`."""
    from soccerdecide.parallel import ordered_map

    if by not in LABELLER_FUNCTIONS:
        raise SoccerdecideError(f"unknown labeller {by!r} (choose from {', '.join(LABELLER_FUNCTIONS)})")
    calls = [(label_log, (str(path), by, tuple(sides), None if playmodes is None else tuple(playmodes),
                          stats is not None)) for path in paths]
    out: list[Example] = []
    for examples, log_stats in ordered_map(jobs, calls):
        out.extend(examples)
        if stats is not None:
            stats.merge(log_stats)
    return out
