"""Table 4 of seed B's evaluation: games that decide something.

A *pairing* is an opponent and the teams of ours that play it on the same list of seeds (the same
seed and side for every team in game k, sides alternating with k): by default the tree team against
`base`, and the tree team against `scheme` (the teacher that labelled the tree's examples) head to head. Each team's games give a mean goal difference with a confidence interval and
tests; two teams of one pairing are compared seed by seed (`gamestats.paired_comparison`).

Games are played by a *runner*, named in the pairing: `embedded` (our simulator, `Match`) is built
in. A runner is a function `GameSpec -> {"score": [ours, theirs], "cycles": int, "agent_errors":
int}` registered by dotted path (so worker processes can import it) with `register_runner`; one
that must not run in parallel (a real server on fixed ports) says `parallel=False` and its games run
one at a time in the main process. `helios` is such a pairing: HELIOS-base on the real rcssserver
(`experiments/soccer2d_realserver.py`); `GameSpec.policy` is what `soccerdecide soccer2d play --policy`
takes (`model:PATH`, `scheme`).
"""

from __future__ import annotations

import importlib
import math
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from soccerdecide.errors import SoccerdecideError
from soccerdecide.experiments import gamestats

TREE, SCHEME = "tree", "scheme"
TREE_LANES = "tree_lanes"  # the `seedb+lanes` extension's tree team (experiments.soccer2d_lanes)
#: extension team -> the learned team whose pairings it joins
EXTENSION_TEAMS: dict[str, str] = {TREE_LANES: TREE}
#: extension team -> the opponents of the pairings it joins: only its teacher, the scheme team (head to
#: head). Its games against base cost 20 of the default run's 100 Table 4 games and decided little (nearly
#: every game 0 : 0); docs/experiment2d.md, "Ten minutes".
EXTENSION_OPPONENTS: dict[str, tuple[str, ...]] = {TREE_LANES: (SCHEME,)}
FULL_SIZE_GAMES = 20  # games per pairing at full size (fewer: a reduced run, and the report says so)
# which of our teams is the teacher that labelled the examples, by the examples' labeller
TEACHER_TEAMS: dict[str, str] = {"scheme": SCHEME}


@dataclass(frozen=True)
class GameSpec:
    """One game of one of our teams against a pairing's opponent."""

    team: str  # which of our teams: 'tree' or 'scheme'
    policy: str  # its ball-holder policy as `soccer2d play --policy` takes it: 'model:PATH' or 'scheme'
    opponent: str  # the opponent's team name (embedded: a registered team kind)
    seed: int
    cycles: int
    side: str  # our side, 'l' or 'r'
    kick_off_wait: int | None = None
    rcg: str | None = None  # write the game log here (and the command log to `rcl`), or not at all
    rcl: str | None = None


@dataclass(frozen=True)
class Runner:
    name: str
    target: str  # 'package.module:function'
    parallel: bool = True


@dataclass(frozen=True)
class Pairing:
    """An opponent, who plays it (our teams, on the same seeds), and which runner plays the games."""

    opponent: str
    runner: str = "embedded"
    teams: tuple[str, ...] = (TREE, SCHEME)


RUNNERS: dict[str, Runner] = {}
PAIRINGS: dict[str, Pairing] = {}


def register_runner(name: str, target: str, *, parallel: bool = True) -> None:
    """Make runner `name` available to pairings; `target` is 'module:function' taking a GameSpec."""
    if ":" not in target:
        raise SoccerdecideError(f"runner target must be 'module:function' (got '{target}')")
    RUNNERS[name] = Runner(name, target, parallel)


def register_pairing(pairing: Pairing, name: str | None = None) -> None:
    """Make a pairing selectable by name (`--opponents NAME`); the name defaults to the opponent."""
    PAIRINGS[name or pairing.opponent] = pairing


register_runner("embedded", "soccerdecide.experiments.soccer2d_matches:embedded_game")
# The teacher no longer plays base by default (issue 19, the 10-minute run): its 20 games there were nearly all
# 0 : 0 and cost a fifth of the run; the teacher check reads the head to head against it instead
# (docs/experiment2d.md, "Ten minutes"). `register_pairing(Pairing("base", teams=(TREE, SCHEME)))` brings them back.
register_pairing(Pairing("base", teams=(TREE,)))
register_pairing(Pairing("scheme", teams=(TREE,)))
# HELIOS-base on the real rcssserver 19 (the shared stack, in a private network namespace): one game at a time
register_runner("rcssserver", "soccerdecide.experiments.soccer2d_realserver:real_server_game", parallel=False)
register_pairing(Pairing("helios", runner="rcssserver", teams=(TREE, SCHEME)))


def pairing(name: str) -> Pairing:
    try:
        return PAIRINGS[name]
    except KeyError:
        raise SoccerdecideError(f"unknown opponent '{name}' for Table 4 (choose from {', '.join(PAIRINGS)})") from None


def _resolve(target: str):
    module, _, fn = target.partition(":")
    return getattr(importlib.import_module(module), fn)


_SELECTORS: dict[tuple[str, int, int], Any] = {}  # per process: (path, mtime, size) -> the loaded ModelSelector


def selector_for(path: str | Path):
    """A `ModelSelector` for the model file at `path` with no history, the file read and its tree rebuilt
    once per worker process (a rewritten file, new mtime or size, is read again)."""
    from soccerdecide.engine.soccer2d import ModelSelector

    st = Path(path).stat()
    key = (str(Path(path).resolve()), st.st_mtime_ns, st.st_size)
    loaded = _SELECTORS.get(key)
    if loaded is None:
        loaded = _SELECTORS[key] = ModelSelector(path)
    return loaded.fresh()


def embedded_game(spec: GameSpec) -> dict[str, Any]:
    """A game in our simulator: the tree team (`model:PATH`) or the scheme team against `spec.opponent`."""
    from soccerdecide.soccer2d.server.match import Match
    from soccerdecide.soccer2d.team.teams import make_team
    from soccerdecide.soccer2d.team.teams.base import BaseTeam

    if spec.policy.startswith("model:"):
        ours = BaseTeam(spec.team, action_selector=selector_for(spec.policy[len("model:"):]))
    else:
        ours = make_team(spec.policy, spec.team)
    other = make_team(spec.opponent, spec.opponent if spec.opponent != spec.team else f"{spec.opponent}2")
    left, right = (ours, other) if spec.side == "l" else (other, ours)
    result = Match(left, right, seed=spec.seed, rcg=Path(spec.rcg) if spec.rcg else None,
                   rcl=Path(spec.rcl) if spec.rcl else None, kick_off_wait=spec.kick_off_wait).run(spec.cycles)
    ours_goals, theirs = result.score if spec.side == "l" else result.score[::-1]
    return {"score": [int(ours_goals), int(theirs)], "cycles": int(result.time), "agent_errors": int(result.agent_errors)}


def play_pairing_game(runner: str, target: str, pairing_name: str, game: int, spec: GameSpec) -> dict[str, Any]:
    """One Table 4 game through its runner (a pure function of its arguments for the embedded one)."""
    t0, c0 = time.perf_counter(), time.process_time()
    out = _resolve(target)(spec)
    return {"pairing": pairing_name, "opponent": spec.opponent, "team": spec.team, "game": game, "seed": spec.seed,
            "side": spec.side, "runner": runner, "score": [int(v) for v in out["score"]],
            "cycles": int(out.get("cycles", spec.cycles)), "agent_errors": int(out.get("agent_errors", 0)),
            "rcg": Path(spec.rcg).name if spec.rcg else None, "total_s": time.perf_counter() - t0,
            "cpu_s": time.process_time() - c0}  # this process's CPU (a real server's processes are not in it)


def teams_of(p: Pairing, policies: dict[str, str] | None = None) -> tuple[str, ...]:
    """The pairing's teams, then the extension teams that join it (those with a policy, when given)."""
    extra = tuple(e for e, base in EXTENSION_TEAMS.items()
                  if base in p.teams and p.opponent in EXTENSION_OPPONENTS.get(e, ())
                  and (policies is None or e in policies))
    return (*p.teams, *extra)


def game_calls(names: Sequence[str], seeds: Sequence[int], cycles: int, policies: dict[str, str],
               kick_off_wait: int | None, logs: str | None, gz: bool) -> tuple[list, list]:
    """(parallel calls, serial calls) of every pairing's games; game k of every team: seeds[k], side by k.

    The extension teams (`EXTENSION_TEAMS`) with a policy in `policies` play after the pairing's own teams,
    in the pairings of `EXTENSION_OPPONENTS`."""
    parallel, serial = [], []
    for name in names:
        p = pairing(name)
        try:
            runner = RUNNERS[p.runner]
        except KeyError:
            raise SoccerdecideError(f"opponent '{name}' needs runner '{p.runner}', which is not registered") from None
        for team in teams_of(p, policies):
            for k, seed in enumerate(seeds):
                rcg = rcl = None
                if logs is not None:
                    suffix = ".gz" if gz else ""
                    stem = Path(logs) / f"match_{name}_{team}_{k:02d}"
                    rcg, rcl = f"{stem}.rcg{suffix}", f"{stem}.rcl{suffix}"
                spec = GameSpec(team, policies[team], p.opponent, int(seed), cycles, "l" if k % 2 == 0 else "r",
                                kick_off_wait, rcg, rcl)
                (parallel if runner.parallel else serial).append(
                    (play_pairing_game, (runner.name, runner.target, name, k, spec)))
    return parallel, serial


def _paired(name: str, a: list[dict[str, Any]], b: list[dict[str, Any]], who: str, other: str) -> dict[str, Any]:
    if [g["seed"] for g in a] != [g["seed"] for g in b] or [g["side"] for g in a] != [g["side"] for g in b]:
        raise SoccerdecideError(f"pairing '{name}': {who} and {other} did not play the same seeds and sides")
    d = gamestats.paired_comparison([g["score"] for g in a], [g["score"] for g in b])
    d["verdict"] = gamestats.verdict(d)
    return d


def summarise(names: Sequence[str], games: list[dict[str, Any]], teacher: str | None) -> dict[str, Any]:
    """Per pairing: each team's summary, the tree against every other team paired by seed; the teacher check.

    An extension team that played (`EXTENSION_TEAMS`) gets its own summary, its paired comparisons with
    every other team of the pairing (`paired_extension`) and its own teacher check (`teacher_extension`)."""
    pairings = []
    extensions_played: list[str] = []
    for name in names:
        p = pairing(name)
        mine = [g for g in games if g["pairing"] == name]
        present = [t for t in teams_of(p) if t in p.teams or any(g["team"] == t for g in mine)]
        by_team = {t: sorted((g for g in mine if g["team"] == t), key=lambda g: g["game"]) for t in present}
        teams = {t: gamestats.team_summary([g["score"] for g in gs]) for t, gs in by_team.items()}
        paired = {}
        if TREE in by_team:
            for other in p.teams:
                if other == TREE:
                    continue
                paired[other] = _paired(name, by_team[TREE], by_team[other], TREE, other)
        for t in teams.values():
            t["goal_difference"]["verdict"] = gamestats.verdict(t["goal_difference"])
        entry = {"name": name, **asdict(p), "teams": teams, "paired": paired,
                 "seeds": [g["seed"] for g in by_team[p.teams[0]]]}
        extension = {e: {other: _paired(name, by_team[e], by_team[other], e, other) for other in p.teams}
                     for e in present if e not in p.teams}
        if extension:
            entry["paired_extension"] = extension
            extensions_played += [e for e in extension if e not in extensions_played]
        pairings.append(entry)
    out = {"pairings": pairings, "teacher": teacher_check(pairings, teacher)}
    if extensions_played:
        out["teacher_extension"] = {e: teacher_check(pairings, teacher, learned=e) for e in extensions_played}
    return out


def teacher_check(pairings: list[dict[str, Any]], teacher: str | None, learned: str = TREE) -> dict[str, Any]:
    """The learned team's goal: not worse than the teacher that labelled it.

    Evidence: every pairing where the teacher played the same opponent on the same seeds (the paired
    difference of goal differences, learned - teacher), and every pairing where the teacher was the
    opponent (the learned team's goal difference). Met when no check finds the learned team worse (its
    interval below 0); `worst_low` is the lowest interval bound: a deficit larger than that is excluded.
    `learned` is the tree team (seed B's attributes) or an extension team.
    """
    if teacher is None:
        return {"teacher": None, "checks": [], "met": None}
    checks = []
    for p in pairings:
        paired = p["paired"] if learned == TREE else p.get("paired_extension", {}).get(learned, {})
        if teacher in paired:
            d = paired[teacher]
            checks.append({"pairing": p["name"], "kind": "paired", "what": f"{learned} - {teacher} vs {p['opponent']}",
                           "mean": d["mean"], "ci": d["ci"], "t_p": d["t_p"], "wilcoxon_p": d["wilcoxon_p"],
                           "n": d["n"], "verdict": d["verdict"]})
        elif p["opponent"] == teacher and learned in p["teams"]:
            d = p["teams"][learned]["goal_difference"]
            checks.append({"pairing": p["name"], "kind": "head-to-head", "what": f"{learned} vs {teacher}",
                           "mean": d["mean"], "ci": d["ci"], "t_p": d["t_p"], "wilcoxon_p": d["wilcoxon_p"],
                           "n": d["n"], "verdict": d["verdict"]})
    if not checks:
        return {"teacher": teacher, "checks": [], "met": None}
    decided = [c for c in checks if c["verdict"] != "undecided"]
    met = (not any(c["verdict"] == "worse" for c in checks)) if decided else None
    lows = [c["ci"][0] for c in decided if not math.isnan(c["ci"][0])]
    return {"teacher": teacher, "checks": checks, "met": met, "worst_low": min(lows) if lows else float("nan")}
