"""Automatic labelling of a game log's situations into seed B examples.

A labeller takes a `Replay` and the situations to label and returns `Example`s. Two work without
a person: `scheme` (the supervision scheme's choice, the "ground truth" of seed B's Table 3) and
`observed` (what the player actually did next, from the kick and the ball's path; see
`observed.py`). The web supervisor (`web/supervisor_app.py`) is the third way, a person choosing.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from pathlib import Path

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


def label_logs(paths: Iterable[str | Path], by: str, *, sides: tuple[str, ...] = SIDES,
               playmodes: tuple[str, ...] | None = ("play_on",), **options) -> list[Example]:
    """Label the situations of every log with the labeller named `by`, in log order.

    `options` go to the labeller (e.g. `stats=ObservedStats()` for `observed`)."""
    try:
        labeller = LABELLER_FUNCTIONS[by]
    except KeyError:
        raise SoccerdecideError(f"unknown labeller {by!r} (choose from {', '.join(LABELLER_FUNCTIONS)})") from None
    out: list[Example] = []
    for path in paths:
        replay = Replay.open(path)
        situations = list(replay.situations(sides=sides, playmodes=playmodes))
        out.extend(labeller(replay, situations, **options))
    return out
