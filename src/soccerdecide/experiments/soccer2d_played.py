"""Table 4's finished real-server games kept on disk, so a re-run of the same experiment skips them.

A full Table 4 against HELIOS-base is 40-60 real games of several minutes each, one at a time: hours.
A run that stops (a crash, a reboot, Ctrl-C) must not lose the games it finished. Every game a serial
runner (one that must not run in parallel: the real server) finishes is appended to
`OUT/table4_played.jsonl` as one JSON line and flushed to disk before the next game starts; a re-run
into the same folder reads the file and plays only the games it lacks. A game is known by everything
that fixes it (`game_key`): runner, pairing, team, index, seed, side, cycles, kick-off wait, opponent
and the policy, a model file by its SHA-256, so a changed tree or configuration plays its games again
instead of reusing another run's. A line cut short by a crash mid-write is ignored (that game is played
again); any other bad line is one error naming the file and the line.

The embedded simulator's games are not kept: they are seeded (a re-run gives the same bytes) and cost
seconds, so a re-run simply plays them.
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

from soccerdecide.errors import SoccerdecideError

PLAYED_FILE = "table4_played.jsonl"


def policy_identity(policy: str) -> str:
    """`scheme` as it is; `model:PATH` as the SHA-256 of the model file (the same tree under any path)."""
    if not policy.startswith("model:"):
        return policy
    path = Path(policy[len("model:"):])
    try:
        return "model:sha256:" + hashlib.sha256(path.read_bytes()).hexdigest()
    except OSError as exc:
        raise SoccerdecideError(f"{path}: cannot read the model file ({exc.strerror})") from None


def game_key(runner: str, pairing_name: str, game: int, spec: Any) -> str:
    """Everything that fixes one Table 4 game, as one canonical JSON string."""
    return json.dumps([runner, pairing_name, spec.team, int(game), int(spec.seed), spec.side, int(spec.cycles),
                       spec.kick_off_wait, spec.opponent, policy_identity(spec.policy)], separators=(",", ":"))


class PlayedGames:
    """The finished games of one output folder: key -> the game's row, appended one line per game."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.rows: dict[str, dict[str, Any]] = {}
        if not self.path.exists():
            return
        lines = self.path.read_text(encoding="utf-8").split("\n")
        for number, line in enumerate(lines, start=1):
            if not line.strip():
                continue
            try:
                entry = json.loads(line)
                key, row = entry["key"], entry["game"]
            except (ValueError, KeyError, TypeError):
                if number == len(lines):  # the last line, cut short by a crash mid-write: play it again
                    continue
                raise SoccerdecideError(f"{self.path}: line {number} is not a finished game "
                                        "(delete the file to play every game again)") from None
            self.rows[key] = row

    def get(self, key: str) -> dict[str, Any] | None:
        return self.rows.get(key)

    def add(self, key: str, row: dict[str, Any]) -> None:
        """Append one finished game and flush it to disk before returning."""
        line = json.dumps({"key": key, "game": row}, separators=(",", ":"), allow_nan=False)
        with open(self.path, "a", encoding="utf-8") as fh:
            if fh.tell() > 0 and not self._ends_with_newline():
                fh.write("\n")  # after a line cut short by a crash
            fh.write(line + "\n")
            fh.flush()
            os.fsync(fh.fileno())
        self.rows[key] = row

    def _ends_with_newline(self) -> bool:
        with open(self.path, "rb") as fh:
            fh.seek(-1, os.SEEK_END)
            return fh.read(1) == b"\n"


def play_resumable(calls: Sequence[tuple[Callable, tuple]], store: PlayedGames,
                   on_skip: Callable[[dict[str, Any]], None] | None = None) -> Iterator[dict[str, Any]]:
    """The rows of `calls` (`play_pairing_game` calls) in order: a game in `store` is not played again,
    every other one is played and appended to `store` as soon as it ends."""
    for fn, args in calls:
        runner, _target, name, game, spec = args
        key = game_key(runner, name, game, spec)
        row = store.get(key)
        if row is not None:
            if on_skip is not None:
                on_skip(row)
            yield dict(row)
            continue
        row = fn(*args)
        store.add(key, row)
        yield row
