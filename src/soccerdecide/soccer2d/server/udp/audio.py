"""What each player hears of the others' says, as rcssserver 19's `AudioSenderPlayerv8` decides it.

A say is cached, when it arrives, by every enabled listener within `audio_cut_dist` of the speaker
whose ear is on (complete or partial) for the speaker's side. After the step (after sense_body), each
listener empties his cache one message at a time: first a message of the player he attends to
(`(attentionto our 7)`; one of them at random if there are several), else one at random. A message
is heard in full (`(hear T DIR our 7 "msg")`) while his hearing capacity for the speaker's team
(`hear_max`, refilled by `hear_inc` each step, each full message costs `hear_decay`) lasts and his
ear is on complete for that side; once the capacity is spent, only who spoke (`(hear T our 7)`), if
his ear is on partial (off by default: rcssserver sends no partial message until the player asks
with `(ear (on our partial))`). With the default parameters: one teammate and one opponent heard in
full per cycle, the attended teammate first; the others in range not at all. His own says come back
first (`(hear T self "msg")`).

Written by hand: the server's hearing model is ours to reproduce; no library has it.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from soccerdecide.angles import server_normalize_angle as normalize_angle
from soccerdecide.soccer2d.server.physics import Physics
from soccerdecide.soccer2d.server.sides import SIDE_CHARS, same_team
from soccerdecide.soccer2d.server.udp.body import hear_player, hear_player_short, hear_self
from soccerdecide.soccer2d.server.udp.wire import rad_to_ideg_trunc

TEAMMATE, OPPONENT = 0, 1


class Hearing:
    """The listeners' caches, hearing capacities and attention targets (player indices 0..21)."""

    def __init__(self, phys: Physics, rng: np.random.Generator) -> None:
        sp = phys.sp
        self.phys, self.rng = phys, rng
        self.cut2 = float(sp.audio_cut_dist) ** 2
        self.hear_max, self.hear_inc, self.hear_decay = int(sp.hear_max), int(sp.hear_inc), int(sp.hear_decay)
        n = len(phys.enabled)
        self.capacity = np.full((n, 2), self.hear_max, dtype=np.int64)
        self.focus: list[int] = [-1] * n  # the attended player's index, or -1
        self.cached: list[list[tuple[int, str]]] = [[] for _ in range(n)]
        self.own: list[list[str]] = [[] for _ in range(n)]

    def attend(self, listener: int, target: int) -> None:
        """`(attentionto ...)`: `target` a player index, or -1 for off."""
        self.focus[listener] = target

    def forget(self, listener: int) -> None:
        """A listener who left: nothing cached, no attention (a reconnected player starts afresh)."""
        self.cached[listener], self.own[listener], self.focus[listener] = [], [], -1

    def said(self, speaker: int, text: str, listeners: list[int], ears: Callable[[int], dict]) -> None:
        """`Stadium::sendPlayerAudio`: a say, cached now by each listener in range (positions of now)."""
        phys = self.phys
        sx, sy = float(phys.pos[speaker, 0]), float(phys.pos[speaker, 1])
        side = SIDE_CHARS[speaker]
        for i in listeners:
            if not phys.enabled[i]:
                continue
            if i == speaker:
                self.own[i].append(text)
                continue
            dx, dy = sx - float(phys.pos[i, 0]), sy - float(phys.pos[i, 1])
            if dx * dx + dy * dy > self.cut2:
                continue
            complete, partial = ears(i)[side]
            if complete or partial:
                self.cached[i].append((speaker, text))

    def refill(self) -> None:
        """`Player::updateCapacity`, every step, for the enabled players."""
        on = self.phys.enabled
        self.capacity[on] = np.minimum(self.capacity[on] + self.hear_inc, self.hear_max)

    def _pick(self, listener: int, msgs: list[tuple[int, str]]) -> tuple[int, str]:
        """`Focused::getMsg` / `Unfocused::getMsg`: the attended speaker's message first."""
        target = self.focus[listener]
        mine = [k for k, (speaker, _) in enumerate(msgs) if speaker == target] if target >= 0 else []
        pool = mine or range(len(msgs))
        k = pool[int(self.rng.integers(len(pool)))] if len(pool) > 1 else pool[0]
        return msgs.pop(k)

    def deliver(self, listener: int, time: int, ear: dict) -> list[str]:
        """`AudioSenderPlayerv8::newCycle` for one listener: the hear messages, in sending order."""
        out = [hear_self(time, text) for text in self.own[listener]]
        self.own[listener] = []
        msgs, self.cached[listener] = self.cached[listener], []
        phys = self.phys
        while msgs:
            speaker, text = self._pick(listener, msgs)
            ally = same_team(speaker, listener)
            kind = TEAMMATE if ally else OPPONENT
            complete, partial = ear[SIDE_CHARS[speaker]]
            if self.capacity[listener, kind] >= self.hear_decay:
                if complete:
                    dx = float(phys.pos[speaker, 0] - phys.pos[listener, 0])
                    dy = float(phys.pos[speaker, 1] - phys.pos[listener, 1])
                    direction = rad_to_ideg_trunc(normalize_angle(math.atan2(dy, dx) - float(phys.body[listener])))
                    out.append(hear_player(time, direction, ally, int(phys.unum[speaker]), text))
                    self.capacity[listener, kind] -= self.hear_decay
            elif partial:
                out.append(hear_player_short(time, ally, int(phys.unum[speaker])))
        return out
