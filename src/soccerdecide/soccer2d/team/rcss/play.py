"""`soccerdecide soccer2d play`: a team of our agents on a real rcssserver, one thread per player.

Each player speaks UDP on its own; the agents come from the same team registry as the embedded
simulator (`soccer2d.team.teams`), so `base`, `scheme` and `model:PATH` play unchanged. Each player gets
the agent of its own team instance (`create_agents` once per player): players share no memory, as
separate programs would; all they know comes from the server. Ctrl-C and a server that goes away
both end every player cleanly (each sends `(bye)` or notices the silence).
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from soccerdecide.soccer2d.team.rcss.client import ServerLost, UdpClient
from soccerdecide.soccer2d.team.rcss.coach import CoachReport, run_coach
from soccerdecide.soccer2d.team.rcss.player import PlayerResult, RemotePlayer
from soccerdecide.soccer2d.team.rcss.session import SessionRecorder
from soccerdecide.soccer2d.team.rcss.world import RemoteWorld
from soccerdecide.soccer2d.team.teams import make_team


@dataclass
class TeamRun:
    results: dict[int, PlayerResult] = field(default_factory=dict)
    errors: dict[int, str] = field(default_factory=dict)
    reports: dict[int, dict] = field(default_factory=dict)
    coach: CoachReport | None = None


def _agent_factory(policy: str, team_name: str) -> tuple[Callable[[RemoteWorld], object], str]:
    """The agent maker of a policy, and what its players say (`talk`, a team's attribute; "ball"
    unless the team says otherwise)."""
    team = make_team(policy, team_name)
    lock = threading.Lock()

    def make(world: RemoteWorld):
        with lock:  # one team instance (brain) per player: no shared memory between players
            return team.create_agents(world.side)[world.unum - 1]

    return make, getattr(team, "talk", "ball")


def play_team(host: str, port: int, team: str, policy: str, *, players: int = 11, goalie: bool = True,
              version: int = 19, loss_timeout: float = 2.0, max_cycles: int | None = None,
              stop: threading.Event | None = None, record_dir: str | Path | None = None,
              use_fullstate: bool = True, coach: bool = False, coach_port: int | None = None,
              oracle: frozenset[str] = frozenset(), talk: str | None = None) -> TeamRun:
    """Connect `players` agents (the first as goalie when `goalie`) and play until the game ends;
    `coach`: our online coach on `coach_port` (default `port + 2`, as rcssserver's 6000 / 6002);
    `oracle`: parts of the world taken from the server's fullstate (a diagnostic, `RemoteWorld`);
    `talk`: what the players say (`player.TALKS`: the ball, or the ball and players, `comm.TeamTalk`;
    None: the team's own, "players" for the `talk` team, else "ball")."""
    stop = stop or threading.Event()
    factory, team_talk = _agent_factory(policy, team)
    talk = talk or team_talk
    run = TeamRun()
    remote: list[RemotePlayer] = []
    for i in range(players):
        client = UdpClient(host, port, loss_timeout=loss_timeout)
        recorder = SessionRecorder(Path(record_dir) / f"{team}_{i + 1}.session.gz") if record_dir else None
        p = RemotePlayer(client, team, factory, version=version, goalie=goalie and i == 0, recorder=recorder,
                         use_fullstate=use_fullstate, oracle=oracle, talk=talk)
        try:
            p.connect()
        except ServerLost as exc:
            for q in remote:
                q.bye()
            client.close()
            run.errors[i + 1] = str(exc)
            return run
        remote.append(p)

    def loop(p: RemotePlayer) -> None:
        try:
            while not stop.is_set():
                result = p.step(max_cycles)
                if result is not None:
                    run.results[p.world.unum] = result
                    return
            run.results[p.world.unum] = PlayerResult(p.cycles, "stopped")
        except Exception as exc:  # a player's crash must not take the others down silently
            run.errors[p.world.unum] = f"{exc.__class__.__name__}: {exc}"
        finally:
            run.reports[p.world.unum] = p.report()
            p.bye()

    threads = [threading.Thread(target=loop, args=(p,), daemon=True) for p in remote]
    for t in threads:
        t.start()
    if coach:  # the players answer their thinks meanwhile: the server does not wait for a coach without eye
        run.coach = run_coach(host, coach_port if coach_port is not None else port + 2, team,
                              players=tuple(int(p.world.unum) for p in remote), version=version)
    try:
        for t in threads:
            while t.is_alive():
                t.join(0.2)
    except KeyboardInterrupt:
        stop.set()
        for t in threads:
            t.join(loss_timeout + 1.0)
        raise
    return run
