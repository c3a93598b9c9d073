"""Run one of our agents as a player on rcssserver: messages in, one set of commands per cycle out.

Synch mode: the server sends `(think)` when a cycle's sensing is complete and waits for `(done)`;
we act then, and send the cycle's commands and `(done)` in ONE datagram, as librcsc does
(`ActionEffector::makeCommand`): the server reads both in the same cycle or both in the next, never
the commands in time and the `(done)` late (a late `(done)` would count as the next cycle's, so the
server would not wait for that cycle's answer, which could then land a cycle later beside the next
one). The server waits at most about a second (rcssserver's "Someone missed a cycle"; it says so only
after kick-off); if it has moved on before our answer is sent (the next cycle's messages are already
waiting), the stale answer is dropped, not sent: sent late it would be executed in the next cycle
beside that cycle's own commands (two body commands in one step). Looking is not enough near the
deadline (the server may give up between our look and our send), so an answer not ready within
`ANSWER_DEADLINE_S` of the `(think)` is dropped too: the server then misses this player for one cycle,
which is what a late answer costs anyway. A dropped cycle is counted (`late_cycles`). Real-time mode: we act on each new `sense_body` (it opens the cycle). Either way at
most one command set is sent per simulation cycle, with at most one body command in it (an agent that
queued more has the extra ones dropped and counted, `extra_body_commands`: the server would execute
only the first), and the world model is told what was sent (its prediction of the next step uses it).

The view width is this layer's choice (`view.choose_view_width`) unless the agent sent its own
`change_view`; so is the ball message to team-mates (`comm.ball_message`) unless the agent says
something itself. A `SessionRecorder` can keep every message received and sent (`r TEXT` / `s TEXT`
lines, gzip) for replaying the world model offline.
"""

from __future__ import annotations

import contextlib
import time
from collections.abc import Callable
from dataclasses import dataclass

from soccerdecide.soccer2d.server.agent import Agent, Commands
from soccerdecide.soccer2d.server.commands import format_command, keep_one_body_command
from soccerdecide.soccer2d.team.rcss.client import ServerLost, UdpClient, player_init
from soccerdecide.soccer2d.team.rcss.comm import TeamTalk, ball_message
from soccerdecide.soccer2d.team.rcss.messages import Other, SenseBody
from soccerdecide.soccer2d.team.rcss.session import SessionRecorder
from soccerdecide.soccer2d.team.rcss.view import choose_view_width
from soccerdecide.soccer2d.team.rcss.world import RemoteWorld


def render_commands(commands: Commands) -> str:
    """The queued commands in the server's syntax, in order."""
    return "".join(item if isinstance(item, str) else format_command(*item) for item in commands.queue)


@dataclass
class PlayerResult:
    cycles: int
    reason: str


# rcssserver waits 25 * 50 ms for the (done)s after sending (think) (`Stadium::doSendThink`); an answer
# ready later than this is dropped rather than risk it landing in the next cycle
ANSWER_DEADLINE_S = 1.0
TALKS = ("ball", "players")  # what players say: the ball (the default), or the ball and players (`comm.TeamTalk`)


class RemotePlayer:
    """One agent connected to the server. `answer_deadline_s`: see the module docstring (None: no
    deadline, for offline replays, where no server waits)."""

    def __init__(self, client: UdpClient, team: str, agent_factory: Callable[[RemoteWorld], Agent], *,
                 version: int = 19, goalie: bool = False, recorder: SessionRecorder | None = None,
                 auto_view: bool = True, use_fullstate: bool = True, auto_say: bool = True,
                 answer_deadline_s: float | None = ANSWER_DEADLINE_S, oracle: frozenset[str] = frozenset(),
                 talk: str = "ball") -> None:
        self.client = client
        self.answer_deadline_s = answer_deadline_s
        self.team = team
        self.version = version
        self.goalie = goalie
        self.world = RemoteWorld(team, use_fullstate=use_fullstate, oracle=oracle)
        if talk not in TALKS:
            raise ValueError(f"unknown talk {talk!r} (known: {', '.join(TALKS)})")
        self.talk = TeamTalk() if talk == "players" else None  # "ball": `comm.ball_message` alone
        self._attending: int | None = None
        self._agent_factory = agent_factory
        self.agent: Agent | None = None
        self.cycles = 0
        self.late_cycles = 0  # synch mode: thinks answered too late (the server had moved on), dropped
        self.extra_body_commands = 0  # body commands the agent queued beyond a cycle's first, not sent
        self.recorder = recorder
        self.auto_view = auto_view
        self.auto_say = auto_say
        if recorder is not None:
            client.on_receive = recorder.received

    def connect(self) -> None:
        init = player_init(self.team, self.version, self.goalie)
        if self.recorder is not None:
            self.recorder.sent(init)
        reply = self.client.wait_init(init)
        self.world.update(reply)
        if self.version >= 18:  # see every cycle, as librcsc clients ask (view widths 60/120/180)
            self._send("(synch_see)")
        self.agent = self._agent_factory(self.world)

    def _send(self, text: str) -> None:
        if self.recorder is not None:
            self.recorder.sent(text)
        self.client.send(text)

    @property
    def synch(self) -> bool:
        """The server runs in synch mode (server_param synch_mode): act on (think), answer (done)."""
        return bool(self.world.sp.synch_mode)

    def _server_moved_on(self) -> bool:
        """Synch mode: the next cycle's messages are waiting, so this think's answer would come too late;
        then nothing is sent for it (`_drop`)."""
        return self.client.new_cycle_waiting() and self._drop()

    def _too_late(self, think_at: float | None) -> bool:
        """Synch mode: the answer is ready past the deadline after its (think) arrived (`_drop`)."""
        if think_at is None or self.answer_deadline_s is None:
            return False
        return time.monotonic() - think_at > self.answer_deadline_s and self._drop()

    def _drop(self) -> bool:
        """This cycle's answer is not sent: the world model is told nothing was sent, `late_cycles` counts it."""
        self.world.sent_commands("")
        self.late_cycles += 1
        return True

    def _act(self, *, synch: bool = False, think_at: float | None = None) -> None:
        """Decide and send this cycle's commands (synch: `(done)` in the same datagram), unless the
        server moved on or the answer came too late (`think_at`: when the (think) arrived)."""
        if self.agent is None:
            if synch:
                self._send("(done)")
            return
        if synch and self._server_moved_on():  # the next cycle is already here: this think is stale
            return
        commands = Commands()
        wm = self.world.world_model()
        self.agent.act(wm, commands)
        text = render_commands(commands)
        if self.auto_view and "(change_view" not in text:
            width = choose_view_width(self.world, wm, text)
            if width is not None:
                text += f"(change_view {width} high)"
        if self.auto_say and "(say" not in text:
            said = ball_message(self.world) if self.talk is None else self.talk.message(self.world)
            if said is not None:
                text += f'(say "{said}")'
        attend = self.talk.attention(self.world) if self.talk is not None and "(attentionto" not in text else None
        if attend is not None and attend != self._attending:
            text += f"(attentionto our {attend})"
        else:
            attend = None
        text, extra = keep_one_body_command(text)
        self.extra_body_commands += extra
        if synch and (self._server_moved_on() or self._too_late(think_at)):  # moved on while we decided
            return
        self.world.sent_commands(text)
        message = text + "(done)" if synch else text
        if message:
            self._send(message)
        if attend is not None:
            self._attending = attend  # the server keeps the focus until it is changed
        self.cycles += 1

    def step(self, max_cycles: int | None = None) -> PlayerResult | None:
        """Handle one message; a result when the game is over, the server is gone, or enough cycles."""
        try:
            msg = self.client.receive()
        except ServerLost as exc:
            return PlayerResult(self.cycles, str(exc))
        if msg is None:
            return None
        arrived = time.monotonic()
        self.world.update(msg)
        if self.synch:
            if isinstance(msg, Other) and msg.head == "think":
                self._act(synch=True, think_at=arrived)
        elif isinstance(msg, SenseBody):  # real time: sense_body opens each cycle
            self._act()
        if self.world.playmode == "time_over":
            return PlayerResult(self.cycles, "the game is over (time_over)")
        if max_cycles is not None and self.cycles >= max_cycles:
            return PlayerResult(self.cycles, f"played {self.cycles} cycles")
        return None

    def report(self) -> dict:
        """What this player saw of the server: messages by kind, errors, warnings, unparsed ones."""
        st = self.client.stats
        return {"unum": self.world.unum, "side": self.world.side, "cycles": self.cycles,
                "late_cycles": self.late_cycles, "heard_ball": self.world.heard_ball,
                "heard_players": self.world.heard_players,
                "extra_body_commands": self.extra_body_commands, "received": dict(st.received), "sent": st.sent, "errors": dict(st.errors),
                "warnings": dict(st.warnings), "unparsed": st.unparsed, "foreign": st.foreign,
                "unparsed_examples": st.unparsed_examples[:5]}

    def bye(self) -> None:
        with contextlib.suppress(OSError):
            self._send("(bye)")
        self.client.close()
        if self.recorder is not None:
            self.recorder.close()
