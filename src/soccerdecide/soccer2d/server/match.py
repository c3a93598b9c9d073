"""The embedded simulator: two teams of 11 agents, the server's physics and referee, game logs.

One `Match.cycle()` is one cycle of rcssserver in synch mode: every agent sees the state and sends
its commands (executed as received, players in a random order), then the server step runs
(`Stadium::step`: command flags reset; before kick-off only angles change; with the clock stopped
objects move but time does not; otherwise objects move and time advances; the referees analyse;
stamina is updated; the game log is written), then the automatic kick-off after `kick_off_wait`
cycles of before_kick_off (server `auto_mode`).

The match overrides two server parameters to the rules it referees, and writes them so into the
log: `nr_extra_halfs 0`, `penalty_shoot_outs 0` (a drawn game ends at 6000, like the real recorded
HELIOS game). Offside follows `use_offside` (on by default, as in the server). With `noise=False`,
`ball_rand`, `player_rand` and `kick_rand` are 0.

The .rcg's show lines are formatted and written by a child process (`logs.child`; the same bytes;
a killed game's child keeps every cycle it was sent) with `log_process=True`, and by default
(None) unless the match runs in a process-pool worker (`--jobs N`: the cores are busy already);
`log_process=False` writes in-process. The .rcl is written by the game's process (its lines are the
commands' texts, made as they are executed).
"""

from __future__ import annotations

import contextlib
import os
import re
import time as _time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.server.agent import Commands, Team, TeamView, WorldModel
from soccerdecide.soccer2d.server.commands import CommandExecutor, CommandStats, format_command
from soccerdecide.soccer2d.server.logs.rcg import RcgWriter
from soccerdecide.soccer2d.server.logs.rcl import RclWriter
from soccerdecide.soccer2d.server.params import PlayerParams, ServerParams, generate_player_types
from soccerdecide.soccer2d.server.physics import Physics
from soccerdecide.soccer2d.server.playmodes import BEFORE_KICK_OFF, STOPPED_CLOCK, TIME_OVER
from soccerdecide.soccer2d.server.referee import Referee
from soccerdecide.soccer2d.server.sides import TEAM_SIZE, team_of

#: team (0 left, 1 right) of each player index, for the per-cycle loop
_TEAM_OF: tuple[int, ...] = tuple(team_of(i) for i in range(2 * TEAM_SIZE))
#: (team 0/1, index in the team, side letter) of each player index
_SEATS: tuple[tuple[int, int, str], ...] = tuple((s, i - TEAM_SIZE * s, "lr"[s]) for i, s in enumerate(_TEAM_OF))

_TEAM_NAME = re.compile(r"^[-+_a-zA-Z0-9]{1,15}$")
_NUMERIC = {"dash", "turn", "turn_neck", "kick", "catch", "move", "tackle"}


def _all_numbers(args: tuple) -> bool:
    """Every argument an int or float (not a bool): the plain types are checked first (the common case)."""
    for a in args:
        t = type(a)
        if t is not float and t is not int and (not isinstance(a, int | float) or isinstance(a, bool)):
            return False
    return True


@dataclass
class MatchResult:
    left: str
    right: str
    score: tuple[int, int]
    time: int
    steps: int
    wall_seconds: float
    commands: CommandStats
    agent_errors: int
    rcg: Path | None = None
    rcl: Path | None = None
    referee_log: list[tuple[int, int, str]] = field(default_factory=list)


def _start_time() -> float:
    """When the game started (the result line's date): SOURCE_DATE_EPOCH when set (byte-reproducible
    logs), else now."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    if epoch is not None:
        try:
            return float(int(epoch))
        except ValueError:
            raise SoccerdecideError(f"SOURCE_DATE_EPOCH must be whole seconds, got {epoch!r}") from None
    return _time.time()


def result_stamp(start_time: float) -> str:
    """The date in the result line: local time of the game's start, `%Y%m%d%H%M` as rcssserver writes it."""
    return _time.strftime("%Y%m%d%H%M", _time.localtime(start_time))


def _log_in_child(log_process: bool | None) -> bool:
    """Whether the .rcg is written by a child process: as asked, else (None) unless this process is a
    worker of a process pool (`--jobs N` already keeps the cores busy with games: a writer process
    there only adds its own CPU, ~15 % of a logged game's, measured in BENCHMARKS.md)."""
    if log_process is not None:
        return log_process
    import multiprocessing

    return multiprocessing.parent_process() is None


class Match:
    """A game between two teams (`agent.Team`), seeded, optionally logged to .rcg / .rcl."""

    def __init__(self, left: Team, right: Team, *, seed: int = 0, noise: bool = True,
                 server_params: ServerParams | None = None, player_params: PlayerParams | None = None,
                 rcg: str | Path | None = None, rcl: str | Path | None = None, log_version: int = 6,
                 kick_off_wait: int | None = None, view_cone: bool = False, rcss_types: bool = False,
                 log_process: bool | None = None) -> None:
        """`rcss_types`: the heterogeneous types drawn as rcssserver draws them from `seed` (its
        `player::random_seed`: the UDP server's, so that it plays with the real server's types);
        else from numpy's generator (the in-process seeded games). `log_process`: whether a child
        process writes the .rcg (module docstring; None: unless in a process-pool worker)."""
        for team in (left, right):
            if not _TEAM_NAME.match(str(getattr(team, "name", ""))):
                raise SoccerdecideError(f"team name {getattr(team, 'name', '')!r} is not valid for the server "
                                        "(1-15 characters of letters, digits, - + _)")
        if left.name == right.name:
            raise SoccerdecideError(f"both teams are named {left.name!r}; the server needs two names "
                                    "(use e.g. a different name for the right team)")
        sp = (server_params or ServerParams()).copy(nr_extra_halfs=0,
                                                     penalty_shoot_outs=False, game_log_version=log_version,
                                                     synch_mode=True, auto_mode=True)
        if not noise:
            sp = sp.copy(ball_rand=0.0, player_rand=0.0, kick_rand=0.0)
        pp = (player_params or PlayerParams()).copy(random_seed=int(seed))
        self.sp, self.pp = sp, pp
        self.seed = seed
        self.view_cone = view_cone
        self.player_types = generate_player_types(sp, pp, seed, as_rcssserver=rcss_types)
        self.phys = Physics(sp, self.player_types, noise=noise, rng=np.random.default_rng(seed))
        self.order_rng = np.random.default_rng([seed, 1])
        self.referee_log: list[tuple[int, int, str]] = []
        self.ref = Referee(self.phys, sp, say=self._referee_says)
        self.names = (left.name, right.name)
        self.agents = [list(left.create_agents("l")), list(right.create_agents("r"))]
        for side, agents in zip("lr", self.agents, strict=True):
            if len(agents) != 11:
                raise SoccerdecideError(f"team {self.names[side == 'r']!r} made {len(agents)} agents, need 11")
        self._choose_types(left, right)
        self.stats = CommandStats()
        self.executor = CommandExecutor(self.phys, self.stats)
        self.agent_errors = 0
        self.kick_off_wait = int(sp.kick_off_wait if kick_off_wait is None else kick_off_wait)
        self._wait = self.kick_off_wait
        self.steps = 0
        self.rcg = RcgWriter(rcg, version=log_version, server_params=sp, player_params=pp,
                             player_types=self.player_types, background=_log_in_child(log_process)) \
            if rcg is not None else None
        self.rcl = RclWriter(rcl) if rcl is not None else None
        self.rcg_path = Path(rcg) if rcg is not None else None
        self.rcl_path = Path(rcl) if rcl is not None else None
        self.start_time = _start_time()
        if self.rcl is not None:
            for name in self.names:
                for k in range(11):
                    goalie = " (goalie)" if k == 0 else ""
                    self.rcl.player(0, 0, name, k + 1, f"(init {name} (version 19){goalie})")

    # ------------------------------------------------------------------

    def _choose_types(self, left: Team, right: Team) -> None:
        """Heterogeneous types: a team may define `choose_types(types) -> 11 type ids` (default all 0).

        As in the server, a non-default type may be used at most `pt_max` times per team.
        """
        ids = np.zeros(22, dtype=np.int64)
        for s, team in enumerate((left, right)):
            chooser = getattr(team, "choose_types", None)
            if chooser is None:
                continue
            chosen = [int(t) for t in chooser(list(self.player_types))]
            n_types = len(self.player_types)
            if len(chosen) != 11 or not all(0 <= t < n_types for t in chosen):
                raise SoccerdecideError(f"team {team.name!r} chose player types {chosen}; need 11 ids in "
                                        f"0..{n_types - 1}")
            for t in set(chosen) - {0}:
                if chosen.count(t) > int(self.pp.pt_max):
                    raise SoccerdecideError(f"team {team.name!r} uses player type {t} {chosen.count(t)} times; "
                                            f"the server allows pt_max = {self.pp.pt_max}")
            ids[11 * s:11 * s + 11] = chosen
        if ids.any():
            self.phys.set_types(ids)
            self.phys.effort[:] = self.phys.effort_max

    def _referee_says(self, message: str) -> None:
        self.referee_log.append((self.ref.time, self.ref.stoppage, message))
        if self.rcl is not None:
            self.rcl.referee(self.ref.time, self.ref.stoppage, message)

    @property
    def playmode(self) -> str:
        return self.ref.playmode

    @property
    def time(self) -> int:
        return self.ref.time

    @property
    def score(self) -> tuple[int, int]:
        return self.ref.score[0], self.ref.score[1]

    def team_view(self, side: str) -> TeamView:
        ref = self.ref
        return TeamView(side=side, time=ref.time, stoppage=ref.stoppage, playmode=ref.playmode,
                        score=(ref.score[0], ref.score[1]), sp=self.sp, player_types=self.player_types,
                        phys=self.phys, ball_catcher=self.phys.ball_catcher)

    def _think(self) -> None:
        """Every agent acts once; its commands are executed right away (random player order)."""
        views = (self.team_view("l"), self.team_view("r"))
        ref = self.ref
        rcl = self.rcl  # the commands' texts are made only for the .rcl
        execute, stats, view_cone = self.executor.execute, self.stats, self.view_cone
        execute_one_float = self.executor.execute_one_float
        agents, names = self.agents, self.names
        enabled = self.phys.enabled
        for i in self.order_rng.permutation(22).tolist():
            if not enabled[i]:
                continue  # sent off by the foul referee (a red card): his client is gone
            s, k, side = _SEATS[i]
            commands = Commands()
            try:
                agents[s][k].act(WorldModel(views[s], k, view_cone), commands)
            except Exception:  # an agent's bug must not stop the game: count it, like a silent client
                self.agent_errors += 1
                continue
            queue = commands.queue
            if not queue:
                continue
            texts = []
            for item in queue:
                if type(item) is tuple and len(item) == 2:
                    name, args = item
                    if (name == "dash" or name == "turn") and len(args) == 1 and type(args[0]) is float:
                        # the usual command: one float (the same text and effect as the general path below)
                        value = args[0]
                        if rcl is not None:
                            texts.append(format_command(name, args))
                        execute_one_float(i, side, name, value)
                        continue
                if isinstance(item, str):
                    texts.append(item)
                    self.executor.execute_text(i, side, item)
                    continue
                name, args = item
                if name in _NUMERIC and not _all_numbers(args):
                    texts.append(f"({name} {' '.join(map(str, args))})")
                    stats.total[side] += 1
                    stats.count(side, "unknown")
                    continue
                if rcl is not None:
                    texts.append(format_command(name, args))
                execute(i, side, name, args)
            if rcl is not None:
                rcl.player(ref.time, ref.stoppage, names[s], k + 1, "".join(texts))

    def _step(self) -> None:
        """`Stadium::step` followed by the auto-mode kick-off check."""
        phys, ref = self.phys, self.ref
        if self.rcl is not None:
            self.rcl.flush()  # the players' lines of the cycle, before the step's referee lines
        phys.reset_command_flags()
        pm = ref.playmode
        if pm == BEFORE_KICK_OFF:
            phys.turn_objects()
            ref.stoppage += 1
            ref.analyse()
        elif pm in STOPPED_CLOCK:
            phys.ball_catcher = -1
            phys.inc_objects()
            ref.stoppage += 1
            ref.analyse()
            if ref.playmode != pm:
                ref.time += 1
                ref.stoppage = 0
        elif pm != TIME_OVER:
            phys.inc_objects()
            ref.time += 1
            ref.stoppage = 0
            ref.analyse()
        else:
            ref.stoppage += 1
        phys.update_stamina()
        if self.rcg is not None:
            self.rcg.log_cycle(ref.time, ref.playmode, self.names, self.score, phys)
        phys.reset_state()
        self.steps += 1
        if ref.playmode == BEFORE_KICK_OFF:
            self._wait -= 1
            if self._wait <= 0:
                ref.kick_off()
        else:
            self._wait = self.kick_off_wait

    def cycle(self) -> None:
        self._think()
        self._step()

    def step(self, *, auto_kick_off: bool = True) -> None:
        """One server step without the agents' think, for a server whose clients act on their own
        (`server.udp`: commands arrive over the network). `auto_kick_off=False` holds the automatic
        kick-off (teams still connecting): the kick_off_wait count starts again."""
        if not auto_kick_off:
            self._wait = self.kick_off_wait + 1
        self._step()

    @property
    def over(self) -> bool:
        return self.ref.playmode == TIME_OVER

    def keep_interrupted_logs(self, exc: BaseException) -> None:
        """A game stopped by an exception (Ctrl-C, a bug) keeps what it logged, as rcssserver does on SIGINT:
        each log is closed under its own name with the cycles played (no result line), and `exc` gets a
        note naming them. A log that cannot be closed (the disk is full, its writer died) is dropped
        quietly: the exception that stopped the game is the one to see."""
        kept = []
        for writer, path in ((self.rcg, self.rcg_path), (self.rcl, self.rcl_path)):
            if writer is None:
                continue
            try:
                writer.close()
                kept.append(str(path))
            except Exception:  # noqa: BLE001 - the game's own exception is the one raised
                with contextlib.suppress(Exception):
                    writer.abort()
        if kept:
            # the last cycle the .rcg holds: an interrupt between the step's clock and its show line would
            # otherwise name a cycle one past the log's end
            shown = self.rcg.last_show_time if self.rcg is not None else None
            stopped = shown if shown is not None else self.time
            exc.add_note(f"the game stopped at cycle {stopped}; its logs up to there: {', '.join(kept)}")

    def run(self, cycles: int | None = None, progress: Callable[[int], None] | None = None) -> MatchResult:
        """Play until time over (or until game time `cycles`); close the logs; return the result."""
        limit = cycles if cycles is not None else 10 ** 9
        started = _time.perf_counter()
        try:
            last = -1
            while not self.over and self.ref.time < limit:
                self.cycle()
                if progress is not None and self.ref.time != last:
                    last = self.ref.time
                    progress(last)
        except BaseException as exc:
            self.keep_interrupted_logs(exc)
            raise
        if self.rcg is not None:
            self.rcg.write_result(self.ref.time, result_stamp(self.start_time), self.names, self.score)
        for w in (self.rcg, self.rcl):
            if w is not None:
                w.close()
        return MatchResult(self.names[0], self.names[1], self.score, self.ref.time, self.steps,
                           _time.perf_counter() - started, self.stats, self.agent_errors,
                           self.rcg_path, self.rcl_path, list(self.referee_log))
