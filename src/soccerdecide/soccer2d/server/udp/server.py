"""The embedded simulator as a UDP soccer server: rcssserver's protocol around `match.Match`.

Players connect to `server::port` (6000) with `(init TEAM (version V) [(goalie)])`, the trainer to
`server::coach_port` (6001, needs `server::coach=true`) with `(init (version V))`, online coaches
to `server::olcoach_port` (6002) with `(init TEAM (version V))`. Each client gets its own socket
(the init reply comes from it), then `server_param`, `player_param` and every `player_type`.

One cycle, in `SyncTimer`'s order: `(think)` to every client, then wait until every connected
player (and every coach with its eye on) sent `(done)` (at most 1.25 s: "Someone missed a cycle"),
executing each command when it arrives (`commands.CommandExecutor`, bad ones answered
`(error illegal_command_form)`); then the server step (`Match.step`), referee messages,
`sense_body` to every player, the `hear` messages of the says of the cycle (`audio.Hearing`: in
full one teammate and one opponent per listener within `audio_cut_dist`, the one he attends to
first, the others partially), `see` to each player every 1 / 2 / 3 cycles at narrow /
normal / wide width (synch-see timing; version 18 clients are synch-see from the start and are told
so with `(ok synch_see)` after their init, as `Player::initObservationMode` does), and
`see_global` to coaches with their eye on. Without `server::synch_mode` the cycle is
`simulator_step` ms of wall time and nobody is waited for.

The kick-off is automatic (`auto_mode`): `kick_off_wait` cycles after both teams have all 11
players, or after `connect_wait` cycles of waiting. At the first kick-off every player the coach has
not substituted gets a heterogeneous type (`Team::assignPlayerTypes`: the goalie first, each the
lowest type still under `pt_max`, so types 0-10 with the defaults), announced with
`(change_player_type ...)` to players and coaches. The game logs are the match's (.rcg, .rcl),
named as rcssserver names them (`game_log_fixed_name` or `incomplete.rcg` renamed to
`DATE-LEFT_n-vs-RIGHT_m.rcg` at the end). The server prints rcssserver's connection lines ("A new
(v18) player (TEAM 1) connected.") so that scripts written for the real one work.
"""

from __future__ import annotations

import math
import selectors
import socket
import sys
import time as _time
from collections import Counter
from collections.abc import Callable
from pathlib import Path

import numpy as np

from soccerdecide.errors import SoccerdecideError
from soccerdecide.soccer2d.server.commands import parse_command, split_message
from soccerdecide.soccer2d.server.logs.rcl import RclWriter
from soccerdecide.soccer2d.server.match import Match, result_stamp
from soccerdecide.soccer2d.server.params import PlayerParams, ServerParams
from soccerdecide.soccer2d.server.physics import GOALIE, STAND
from soccerdecide.soccer2d.server.playmodes import BEFORE_KICK_OFF, PLAY_ON
from soccerdecide.soccer2d.server.sides import team_of
from soccerdecide.soccer2d.server.udp.audio import Hearing
from soccerdecide.soccer2d.server.udp.body import (
    fullstate_message,
    hear_referee,
    say_text,
    sense_body_message,
)
from soccerdecide.soccer2d.server.udp.clients import (
    COACH_INIT,
    MAX_DATAGRAM,
    PLAYER_INIT,
    RECONNECT,
    TEAM_NAME,
    Client,
    CoachClient,
    MonitorClient,
    PlayerClient,
    version_of,
)
from soccerdecide.soccer2d.server.udp.monitor import (
    MAX_VERSION,
    MIN_VERSION,
    monitor_init_lines,
    monitor_show,
)
from soccerdecide.soccer2d.server.udp.vision import see_message
from soccerdecide.soccer2d.server.udp.wire import init_messages, num, rad_to_ideg

MAX_WAIT_S = 1.25  # rcssserver's doSendThink: 25 * 50 ms
MAX_CYCLES_MISSED = 20
ILLEGAL = "(error illegal_command_form)"


class _Idle:
    """A placeholder agent: the networked server's players act through their sockets."""

    def act(self, world, commands) -> None:  # pragma: no cover - never called
        pass


class _RemoteTeam:
    def __init__(self, name: str) -> None:
        self.name = name

    def create_agents(self, side: str) -> list[_Idle]:
        return [_Idle() for _ in range(11)]


class UdpServer:
    """One game served over UDP (see the module docstring). `run()` plays it and returns the exit code."""

    def __init__(self, sp: ServerParams, pp: PlayerParams, *, host: str = "127.0.0.1", seed: int = 0,
                 noise: bool = True, out: Callable[[str], None] | None = None) -> None:
        self.sp_in = sp
        self.host = host
        self.synch = bool(sp.synch_mode)
        self.out = out or (lambda line: (print(line), sys.stdout.flush()))
        self.rng = np.random.default_rng([seed, 7])
        self.log_dir_game = Path(str(sp.game_log_dir)).expanduser()
        self.log_dir_text = Path(str(sp.text_log_dir)).expanduser()
        self.rcg_tmp = self._log_path(self.log_dir_game, sp.game_log_fixed, sp.game_log_fixed_name, ".rcg",
                                      sp.game_log_compression) if sp.game_logging else None
        self.rcl_tmp = self._log_path(self.log_dir_text, sp.text_log_fixed, sp.text_log_fixed_name, ".rcl",
                                      sp.text_log_compression) if sp.text_logging else None
        self.match = Match(_RemoteTeam("left_"), _RemoteTeam("right_"), seed=seed, noise=noise,
                           server_params=sp, player_params=pp, rcg=self.rcg_tmp, rcl=None,
                           log_version=int(sp.game_log_version), kick_off_wait=int(sp.kick_off_wait),
                           rcss_types=True)
        self.match.names = ("", "")
        self.match.rcl = RclWriter(self.rcl_tmp) if self.rcl_tmp is not None else None
        self.phys = self.match.phys
        if sp.coach and not sp.coach_w_referee:  # rcssserver's coach mode deletes its referees (`Stadium::init`)
            self.match.ref.referees = ()
        self.phys.enabled[:] = False
        self.phys.two_legs = True  # the real server's dash (server 19's legs)
        self.sp_sent = self.match.sp.copy(synch_mode=self.synch, auto_mode=True)
        self.executor = self.match.executor
        self._states = self.phys.state.copy()
        reset_state = self.phys.reset_state

        def keep_states() -> None:  # the step's state bits (collisions) for the sense_body that follows it
            self._states = self.phys.state.copy()
            reset_state()

        self.phys.reset_state = keep_states
        self.match.ref.before_first_kick_off = self._assign_player_types
        self.substituted: set[int] = set()  # players whose type the coach or trainer changed
        self._subs_count = {"l": 0, "r": 0}  # online coach substitutions after the first kick-off
        self._type_used: dict[str, Counter[int]] = {"l": Counter(), "r": Counter()}  # per type: assigned + substituted in
        self.players: list[PlayerClient | None] = [None] * 22
        self.by_addr: dict[tuple[str, int], PlayerClient] = {}
        self.coaches: list[CoachClient] = []
        self.monitors: list[MonitorClient] = []
        self.hearing = Hearing(self.phys, self.rng)
        self.phys.attention = self.hearing.focus  # the game log's `(f SIDE UNUM)` of each attending player
        self._kicking = np.zeros(22, dtype=bool)  # kicked this cycle: seen with `k` after the step
        self._kicked = np.zeros(22, dtype=bool)
        self._ref_seen = 0
        self.cycles_missed = 0
        self.missed_total = 0
        self.errors_sent = 0
        self.sel = selectors.DefaultSelector()
        self.player_port = self._listen(int(sp.port), "player")
        self.trainer_port = self._listen(int(sp.coach_port), "trainer")
        self.olcoach_port = self._listen(int(sp.olcoach_port), "olcoach")

    # ------------------------------------------------------------------ sockets and logs

    @staticmethod
    def _log_path(folder: Path, fixed: bool, fixed_name: str, suffix: str, compression: int) -> Path:
        folder.mkdir(parents=True, exist_ok=True)
        name = str(fixed_name) if fixed else "incomplete"
        return folder / (name + suffix + (".gz" if int(compression) > 0 else ""))

    def _listen(self, port: int, kind: str) -> int:
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            s.bind((self.host, port))
        except OSError as exc:
            s.close()
            raise SoccerdecideError(f"cannot bind {kind} port {self.host}:{port}: {exc.strerror}") from None
        s.setblocking(False)
        self.sel.register(s, selectors.EVENT_READ, (kind, None))
        return s.getsockname()[1]

    def _client_socket(self, client_kind: str) -> socket.socket:
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        s.bind((self.host, 0))
        s.setblocking(False)
        return s

    def close(self) -> None:
        for key in list(self.sel.get_map().values()):
            self.sel.unregister(key.fileobj)
            key.fileobj.close()
        self.sel.close()

    # ------------------------------------------------------------------ receiving

    def poll(self, timeout: float) -> None:
        """Read and handle every datagram that arrives within `timeout` seconds (at least one pass)."""
        for key, _ in self.sel.select(max(timeout, 0.0)):
            kind, client = key.data
            sock = key.fileobj
            while True:
                try:
                    data, addr = sock.recvfrom(MAX_DATAGRAM)
                except (BlockingIOError, InterruptedError):
                    break
                except OSError:
                    break
                text = data.split(b"\x00", 1)[0].decode("utf-8", "replace").strip()
                if not text:
                    continue
                if client is not None:
                    client.addr = addr
                    client.last_heard = _time.monotonic()
                    if isinstance(client, PlayerClient):
                        self.player_message(client, text)
                    elif isinstance(client, MonitorClient):
                        self.monitor_message(client, text)
                    else:
                        self.coach_message(client, text)
                    self._flush_referee()  # a play mode changed by this message is said now, as rcssserver does
                elif kind == "player":
                    self.player_connect(sock, addr, text)
                else:
                    self.coach_connect(kind, sock, addr, text)

    # ------------------------------------------------------------------ players

    def _team_side(self, team: str) -> str | None:
        names = self.match.names
        if names[0] == team:
            return "l"
        if names[1] == team:
            return "r"
        if not names[0]:
            self.match.names = (team, names[1])
            return "l"
        if not names[1]:
            self.match.names = (names[0], team)
            return "r"
        return None

    def monitor_connect(self, main: socket.socket, addr: tuple[str, int], text: str) -> None:
        words = text.strip("()").split()
        version = version_of(words[2] if len(words) == 3 and words[1] == "version" else None, default=1)
        if not MIN_VERSION <= version <= MAX_VERSION:
            main.sendto(f"(error unsupported_monitor_version {version})".encode() + b"\x00", addr)
            return
        mon = MonitorClient(sock=self._client_socket("monitor"), addr=addr, version=version)
        self.monitors.append(mon)
        self.sel.register(mon.sock, selectors.EVENT_READ, ("monitor", mon))
        for line in monitor_init_lines(self.sp_sent, self.match.pp, self.match.player_types):
            mon.send(line)
        self.out(f"A new (v{version}) monitor connected.")

    def monitor_message(self, mon: MonitorClient, text: str) -> None:
        if text.startswith("(dispbye"):
            mon.alive = False
        elif text.startswith("(dispstart"):
            if self.phys.playmode == BEFORE_KICK_OFF:
                self.match.ref.kick_off()
            mon.send("(ok start)")
        else:
            self._error(mon)

    def player_connect(self, main: socket.socket, addr: tuple[str, int], text: str) -> None:
        if text.startswith("(dispinit"):
            self.monitor_connect(main, addr, text)
            return
        known = self.by_addr.get(addr)
        if known is not None and text.startswith("(init"):  # a retransmitted init: answer it again
            self._send_init(known)
            return
        m = PLAYER_INIT.match(text)
        r = RECONNECT.match(text)
        if m is None and r is None:
            main.sendto(ILLEGAL.encode() + b"\x00", addr)
            self.errors_sent += 1
            return
        if r is not None:
            self._reconnect(main, addr, r.group(1), int(r.group(2)))
            return
        team, version, goalie = m.group(1), version_of(m.group(2)), m.group(3) is not None
        if not TEAM_NAME.match(team):
            main.sendto(b"(error illegal_teamname)\x00", addr)
            return
        side = self._team_side(team) if self.phys.playmode == BEFORE_KICK_OFF or team in self.match.names \
            else None
        if side is None:
            main.sendto(b"(error no_more_team_or_player_or_goalie)\x00", addr)
            return
        base = 0 if side == "l" else 11
        taken = [self.players[base + k] is not None for k in range(11)]
        has_goalie = any(p is not None and p.goalie for p in self.players[base:base + 11])
        if all(taken) or (goalie and has_goalie):
            main.sendto(b"(error no_more_team_or_player_or_goalie)\x00", addr)
            return
        k = taken.index(False)
        i = base + k
        p = PlayerClient(sock=self._client_socket("player"), addr=addr, version=version, index=i, side=side,
                         unum=k + 1, team=team, goalie=goalie, synch_see=version >= 18)
        self.players[i] = p
        self.by_addr[addr] = p
        self.sel.register(p.sock, selectors.EVENT_READ, ("player", p))
        phys = self.phys
        phys.enabled[i] = True
        phys.goalie[i] = goalie
        phys.state[i] = STAND | GOALIE if goalie else STAND
        # `Player::init`: the committed body faces the side's direction, the next one (M_angle_body) is 0,
        # and the next step commits it: a right player that does not turn faces +x, as in rcssserver
        phys.body[i], phys.body_next[i] = (0.0 if side == "l" else math.pi), 0.0
        self.out(f"A new (v{version}) player ({team} {k + 1}) connected.")
        if self.match.rcl is not None:
            self.match.rcl.player(self.match.time, self.match.ref.stoppage, team, k + 1, text)
        self._send_init(p)

    def _send_init(self, p: PlayerClient) -> None:
        p.send(f"(init {p.side} {p.unum} {self.phys.playmode})")
        for msg in init_messages(self.sp_sent, self.match.pp, self.match.player_types, p.version):
            p.send(msg)
        if p.version >= 18:  # `Player::initObservationMode`: synch see from the start, and librcsc waits for this
            p.send("(ok synch_see)")

    def _reconnect(self, main: socket.socket, addr: tuple[str, int], team: str, unum: int) -> None:
        side = "l" if self.match.names[0] == team else ("r" if self.match.names[1] == team else None)
        if side is None or not 1 <= unum <= 11:
            main.sendto(b"(error no_such_team_or_player)\x00", addr)
            return
        i = (0 if side == "l" else 11) + unum - 1
        p = self.players[i]
        if p is None or p.alive:
            main.sendto(b"(error no_such_team_or_player)\x00", addr)
            return
        if self.phys.card_count[i] >= 2:  # `Stadium::reconnectPlayer`: a sent-off player stays off
            main.sendto(b"(error red_carded_player)\x00", addr)
            return
        p.addr, p.alive, p.done = addr, True, False
        self.by_addr[addr] = p
        self.phys.enabled[i] = True
        p.send(f"(reconnect {side} {self.phys.playmode})")
        for msg in init_messages(self.sp_sent, self.match.pp, self.match.player_types, p.version):
            p.send(msg)
        self.out(f"A player reconnected ({team} {unum}).")

    def _disconnect(self, p: PlayerClient) -> None:
        p.alive = False
        self.phys.enabled[p.index] = False
        self.hearing.forget(p.index)
        self.out(f"A player disconnected : ({p.team} {p.unum})")

    def player_message(self, p: PlayerClient, text: str) -> None:
        """A player's message: its commands in order until the first the server rejects."""
        if not p.alive:
            return
        m = self.match
        if m.rcl is not None:
            m.rcl.player(m.time, m.ref.stoppage, p.team, p.unum, text)
        groups = split_message(text)
        if not groups:
            self._error(p, side=p.side)
            return
        for group in groups:
            name = group[1:-1].strip().split(" ", 1)[0]
            if name == "done":
                p.done = True
                continue
            if name == "bye":
                self._disconnect(p)
                return
            if name == "synch_see":
                p.synch_see = True
                p.send("(ok synch_see)")
                continue
            if name == "ear":
                if not self._ear(p, group[1:-1].strip()[3:].strip()):
                    self._error(p)
                    return
                continue
            if name == "clang":
                p.send(f"(ok clang {group[1:-1].strip()[5:].strip()})")
                continue
            if name == "compression":
                p.send("(ok compression 0)")
                continue
            if name == "score":
                p.send(f"(score {m.time} {m.score[0 if p.side == 'l' else 1]} {m.score[1 if p.side == 'l' else 0]})")
                continue
            if name == "sense_body":
                p.send(sense_body_message(self.phys, p.index, m.time, p.version, int(self._states[p.index]),
                                          self.hearing.focus[p.index]))
                continue
            parsed = parse_command(group)
            if parsed is None:
                self.executor.stats.total[p.side] += 1
                self.executor.stats.count(p.side, "unknown")
                self._error(p, side=p.side)
                return
            cmd, args = parsed
            if cmd == "kick" and not self.phys.command_done[p.index]:
                self._kicking[p.index] = True  # Player::kick: kick_cycles = 1, even for a fault
            if cmd == "say":
                said = say_text(args[0])
                if said is None or len(said) > int(self.sp_sent.say_msg_size):
                    self.executor.stats.total[p.side] += 1
                    self.executor.stats.count(p.side, "out_of_range")
                    continue
                self.hearing.said(p.index, said, [q.index for q in self._connected()],
                                  lambda i: self.players[i].ear)
            if cmd == "attentionto":
                target = self._attention_target(p, args[0] if args else "")
                if target is None:
                    self._error(p)
                    return
                if target == -2:
                    continue  # a target the server ignores (himself, a number not in the team)
                self.hearing.attend(p.index, target)
            if cmd == "change_view" and len(group[1:-1].split()) == 3 and group[1:-1].split()[2] == "low" \
                    and p.synch_see:
                continue  # synch-see players keep high quality (Player::change_view)
            self.executor.execute(p.index, p.side, cmd, args)
            if cmd == "tackle":
                self._close_discarded()
                if not p.alive:
                    return

    def _close_discarded(self) -> None:
        """Clients of players the foul referee sent off (a red card disables the player and the
        server closes his connection, `Player::disable`)."""
        for q in self.players:
            if q is not None and q.alive and not self.phys.enabled[q.index]:
                q.alive = False
                self.out(f"A player disconnected : ({q.team} {q.unum})")

    def _ear(self, p: PlayerClient, arg: str) -> bool:
        """`(ear (on|off our|opp|left|right|l|r|TEAM [partial|p|complete|c]))` (`Player::ear`), no reply."""
        words = arg.strip("() ").split()
        modes = ("partial", "p", "complete", "c")
        if not 1 <= len(words) <= 3 or words[0] not in ("on", "off"):
            return False
        if len(words) == 1 or (len(words) == 2 and words[1] in modes):
            sides = ["l", "r"]  # no team named: both sides (`Player::ear` with NEUTRAL)
            mode = words[1] if len(words) == 2 else ""
        else:
            side = self._side_named(p, words[1])
            if side is None:
                return False
            sides = [side]
            mode = words[2] if len(words) == 3 else ""
        if mode not in ("", *modes):
            return False
        on = words[0] == "on"
        for side in sides:
            if mode in ("", "complete", "c"):
                p.ear[side][0] = on
            if mode in ("", "partial", "p"):
                p.ear[side][1] = on
        return True

    def _side_named(self, p: PlayerClient, who: str) -> str | None:
        """The side ('l'/'r') a player's command names: `our`, `opp`, `l`/`left`, `r`/`right` or a
        connected team's name; None for anything else (`Player::ear`, `Player::attentionto`)."""
        if who == "our":
            return p.side
        if who == "opp":
            return "r" if p.side == "l" else "l"
        if who in ("l", "left", "r", "right"):
            return who[0]
        if who and who in self.match.names:
            return "l" if self.match.names[0] == who else "r"
        return None

    def _attention_target(self, p: PlayerClient, arg: str) -> int | None:
        """`Player::attentionto`: `(attentionto off)` -> -1; `(attentionto our|opp|l|left|r|right|TEAM
        UNUM)` -> the player's index; -2 for a target the server silently ignores (himself, a number
        not in the team, a team not connected); None for a malformed command."""
        words = arg.split()
        if words == ["off"]:
            return -1
        if len(words) != 2 or not words[1].lstrip("+-").isdigit():
            return None
        side, unum = self._side_named(p, words[0]), int(words[1])
        if side is None:
            return -2
        if not 1 <= unum <= 11 or (side == p.side and unum == p.unum):
            return -2
        target = self.players[(0 if side == "l" else 11) + unum - 1]
        return target.index if target is not None else -2

    def _error(self, client: Client, *, side: str | None = None) -> None:
        client.send(ILLEGAL)
        self.errors_sent += 1

    # ------------------------------------------------------------------ coaches

    def coach_connect(self, kind: str, main: socket.socket, addr: tuple[str, int], text: str) -> None:
        m = COACH_INIT.match(text)
        if m is None:
            main.sendto(ILLEGAL.encode() + b"\x00", addr)
            return
        version = version_of(m.group(2))
        if kind == "trainer":
            if not self.sp_sent.coach:
                main.sendto(b"(error connected_offline_coach_without_coach_mode)\x00", addr)
                return
            if any(c.side is None and c.alive for c in self.coaches):
                main.sendto(b"(error no_more_coach)\x00", addr)
                return
            c = CoachClient(sock=self._client_socket("trainer"), addr=addr, version=version, side=None)
            reply = "(init ok)"
        else:
            team = m.group(1) or ""
            names = self.match.names
            side = "l" if names[0] == team and team else ("r" if names[1] == team and team else None)
            if side is None or any(c.side == side and c.alive for c in self.coaches):
                main.sendto(b"(error no_such_team_or_already_have_coach)\x00", addr)
                return
            c = CoachClient(sock=self._client_socket("olcoach"), addr=addr, version=version, side=side, team=team)
            reply = f"(init {side} ok)"
        self.coaches.append(c)
        self.sel.register(c.sock, selectors.EVENT_READ, (kind, c))
        self._log_coach(c, text)
        c.send(reply)
        for msg in init_messages(self.sp_sent, self.match.pp, self.match.player_types, version):
            c.send(msg)
        self.out(f"A new (v{version}) {'offline coach' if c.side is None else 'online coach (' + c.team + ')'} "
                 "connected.")

    def _global_view(self, head: str) -> str:
        phys = self.phys
        names = self.match.names
        items = ["((g r) 52.5 0)", "((g l) -52.5 0)",
                 f"((b) {num(float(phys.ball_pos[0]))} {num(float(phys.ball_pos[1]))} "
                 f"{num(float(phys.ball_vel[0]))} {num(float(phys.ball_vel[1]))})"]
        for i in np.flatnonzero(phys.enabled):
            i = int(i)
            goalie = " goalie" if phys.goalie[i] else ""
            items.append(f'((p "{names[team_of(i)]}" {int(phys.unum[i])}{goalie}) '
                         f"{num(float(phys.pos[i, 0]))} {num(float(phys.pos[i, 1]))} "
                         f"{num(float(phys.vel[i, 0]))} {num(float(phys.vel[i, 1]))} "
                         f"{rad_to_ideg(float(phys.body[i]))} {rad_to_ideg(float(phys.neck[i]))})")
        return f"({head} {self.match.time} " + " ".join(items) + ")"

    def _log_coach(self, c: CoachClient, text: str) -> None:
        """The coach's message in the .rcl (`Recv Coach:` for the trainer, `Recv TEAM_Coach:`), as received."""
        m = self.match
        if m.rcl is None:
            return
        if c.side is None:
            m.rcl.coach(m.time, m.ref.stoppage, text)
        else:
            m.rcl.online_coach(m.time, m.ref.stoppage, c.team, text)

    def coach_message(self, c: CoachClient, text: str) -> None:
        self._log_coach(c, text)
        groups = split_message(text)
        if not groups:
            self._error(c)
            return
        for group in groups:
            words = group[1:-1].split()
            name = words[0] if words else ""
            if name == "done":
                c.done = True
            elif name == "bye":
                c.alive = False
            elif name == "eye" and len(words) == 2 and words[1] in ("on", "off"):
                c.eye = words[1] == "on"
                c.send(f"(ok eye {words[1]})")
            elif name == "ear" and len(words) == 2 and words[1] in ("on", "off"):
                c.ear = words[1] == "on"
                c.send(f"(ok ear {words[1]})")
            elif name == "look":
                c.send(self._global_view("ok look"))
            elif name == "team_names":
                names = self.match.names
                teams = "".join(f" (team {s} {n})" for s, n in zip("lr", names, strict=True) if n)
                c.send(f"(ok team_names{teams})")
            elif name == "change_player_type" and self._change_type(c, words[1:]):
                pass
            elif name == "say":
                said = group[1:-1].strip()[3:].strip()
                source = "coach" if c.side is None else f"online_coach_{'left' if c.side == 'l' else 'right'}"
                for p in self.players:
                    if p is not None and p.alive and (c.side is None or p.side == c.side):
                        p.send(f"(hear {self.match.time} {source} {said})")
                c.send("(ok say)")
            elif c.side is None and self._trainer_command(c, name, words[1:]):
                pass
            else:
                self._error(c)
                return

    def _change_type(self, c: CoachClient, args: list[str]) -> bool:
        """`(change_player_type UNUM TYPE)` (online coach) / `(change_player_type TEAM UNUM TYPE)` (trainer)."""
        if c.side is None:
            if len(args) != 3 or args[0] not in self.match.names:
                return False
            side = "l" if self.match.names[0] == args[0] else "r"
            args = args[1:]
        else:
            side = c.side
        try:
            unum, type_id = int(args[0]), int(args[1])
        except (ValueError, IndexError):
            return False
        if c.side is not None:
            refusal = self._online_sub_refusal(side, unum, type_id)
            if refusal is not None:
                c.send(refusal)
                return True
        else:
            if not 1 <= unum <= 11 or not 0 <= type_id < len(self.match.player_types):
                c.send("(error out_of_range_player_type)" if 1 <= unum <= 11 else "(error no_such_player)")
                return True
            team_types = [int(t) for t in self.phys.type_id[(0 if side == "l" else 11):(11 if side == "l" else 22)]]
            team_types[unum - 1] = type_id
            if type_id != 0 and team_types.count(type_id) > int(self.match.pp.pt_max):
                c.send("(error max_of_that_type_on_field)")
                return True
        i = (0 if side == "l" else 11) + unum - 1
        if self.match.time > 0:  # `Team::substitute`: after the first kick-off a substitution counts
            self._subs_count[side] += 1
            self._type_used[side][type_id] += 1
        self._substitute(i, type_id)
        self._broadcast_substitution(side, unum, type_id)  # `Stadium::substitute`, before the coach's ok
        c.send(f"(ok change_player_type {unum} {type_id})" if c.side is not None
               else f"(ok change_player_type {self.match.names[0 if side == 'l' else 1]} {unum} {type_id})")
        return True

    def _type_key(self, i: int) -> int:
        """A player's type as the server's team counts it: -1 until assigned or substituted."""
        return int(self.phys.type_id[i]) if i in self.substituted else -1

    def _online_sub_refusal(self, side: str, unum: int, type_id: int) -> str | None:
        """`OnlineCoach::change_player_type`'s checks, in its order: the warning or error that refuses
        the substitution, or None. Not in play_on, not once normal and extra time are over, at most
        `subs_max` substitutions after the first kick-off, a type used (assigned at kick-off or
        substituted in since) `pt_max` times is used up, at most `pt_max` of a type on the field
        (the default type too unless `allow_mult_default_type`)."""
        sp, pp = self.sp_sent, self.match.pp
        half = int(sp.half_time_cycles)
        if self.phys.playmode == PLAY_ON:
            return "(warning cannot_sub_while_playon)"
        if half >= 0 and self.match.time >= (half * int(sp.nr_normal_halfs)
                                             + int(sp.extra_half_time_cycles) * int(sp.nr_extra_halfs)):
            return "(warning cannot_sub_while_penalty_shootouts)"
        if self._subs_count[side] >= int(pp.subs_max):
            return "(warning no_subs_left)"
        if not 0 <= type_id < len(self.match.player_types):
            return "(error out_of_range_player_type)"
        free_default = type_id == 0 and bool(pp.allow_mult_default_type)
        if not free_default and self._type_used[side][type_id] >= int(pp.pt_max):
            return "(warning no_left_of_that_type)"
        base = 0 if side == "l" else 11
        if not 1 <= unum <= 11 or self.players[base + unum - 1] is None:
            return "(warning no_such_player)"
        i = base + unum - 1
        on_field = sum(self._type_key(j) == type_id for j in range(base, base + 11) if self.players[j] is not None)
        if not free_default and on_field >= int(pp.pt_max) and self._type_key(i) != type_id:
            return "(warning max_of_that_type_on_field)"
        return None

    def _substitute(self, i: int, type_id: int) -> None:
        """`Player::substitute`: the new type, full stamina, no cards."""
        ids = self.phys.type_id.copy()
        ids[i] = type_id
        self.phys.set_types(ids)
        self.phys.stamina[i] = float(self.sp_sent.stamina_max)
        self.phys.effort[i] = self.phys.effort_max[i]
        self.phys.recovery[i] = 1.0
        self.phys.capacity[i] = float(self.sp_sent.stamina_capacity)
        self.phys.card_count[i] = 0
        self.substituted.add(i)

    def _broadcast_substitution(self, side: str, unum: int, type_id: int) -> None:
        """`Stadium::broadcastSubstitution`: the type to the team's players and online coach, only the
        number to the others."""
        ally, enemy = f"(change_player_type {unum} {type_id})", f"(change_player_type {unum})"
        for p in self.players:
            if p is not None and p.alive and p.version >= 7:
                p.send(ally if p.side == side else enemy)
        for c in self.coaches:
            if c.side is not None and c.version >= 7:
                c.send(ally if c.side == side else enemy)

    def _assign_player_types(self) -> None:
        """`Team::assignPlayerTypes` for both teams at the first kick-off: the goalie first, then
        the others by number, each player the coach has not substituted gets the lowest type of
        which fewer than `pt_max` are used (so the defaults give types 0, 1, ..., 10)."""
        try:
            self._assign_types()
        finally:
            for side, base in (("l", 0), ("r", 11)):  # the used counts restart from the assignment
                self._type_used[side] = Counter(self._type_key(i) for i in range(base, base + 11)
                                                if self.players[i] is not None)

    def _assign_types(self) -> None:
        pp, sp = self.match.pp, self.sp_sent
        if pp.allow_mult_default_type or (int(sp.nr_normal_halfs) == 0 and int(sp.nr_extra_halfs) == 0):
            return
        n_types, pt_max = len(self.match.player_types), int(pp.pt_max)
        for side, base in (("l", 0), ("r", 11)):
            team = [i for i in range(base, base + 11) if self.players[i] is not None]
            if not team:
                continue
            used: dict[int, int] = {}
            for i in team:
                key = int(self.phys.type_id[i]) if i in self.substituted else -1
                used[key] = used.get(key, 0) + 1
            order = [i for i in team if self.phys.goalie[i]] + [i for i in team if not self.phys.goalie[i]]
            for i in order:
                old = int(self.phys.type_id[i]) if i in self.substituted else -1
                if old >= 0 and used.get(old, 0) <= pt_max:
                    continue
                for t in range(n_types):
                    if used.get(t, 0) >= pt_max:
                        continue
                    used[t] = used.get(t, 0) + 1
                    used[old] -= 1
                    if int(self.phys.type_id[i]) != t:
                        p = self.players[i]
                        self.out(f"rcssserver changes (player {p.team} {p.unum}) to type {t}")
                        self._substitute(i, t)
                        self._broadcast_substitution(side, p.unum, t)
                    break

    def _trainer_command(self, c: CoachClient, name: str, args: list[str]) -> bool:
        """The trainer's move (ball or a player), change_mode, recover, start, check_ball."""
        phys, ref = self.phys, self.match.ref
        if name == "change_mode" and len(args) == 1:
            if args[0] == "kick_off_l" or args[0] == "kick_off_r":
                ref.place_ball(None, 1 if args[0].endswith("l") else -1, 0.0, 0.0)
            ref.change_play_mode(args[0])
            c.send("(ok change_mode)")
            return True
        if name == "start":
            if phys.playmode == BEFORE_KICK_OFF:
                ref.kick_off()
            c.send("(ok start)")
            return True
        if name == "recover":
            phys.recover_all()
            c.send("(ok recover)")
            return True
        if name == "check_ball":
            x, y = float(phys.ball_pos[0]), float(phys.ball_pos[1])
            where = "in_field" if abs(x) <= 52.5 and abs(y) <= 34.0 else "out_of_field"
            c.send(f"(ok check_ball {self.match.time} {where})")
            return True
        if name == "move" and args:
            text = " ".join(args)
            try:
                if text.startswith("(ball)"):
                    nums = [float(v) for v in text[len("(ball)"):].split()]
                    if len(nums) not in (2, 3, 5):  # x y [angle [vx vy]] (`Coach::parse_move`; the angle unused)
                        return False
                    phys.ball_catcher = -1  # `Coach::parse_move` takes the ball from a goalie who holds it
                    phys.place_ball(nums[0], nums[1], *(nums[3:5] if len(nums) == 5 else (0.0, 0.0)))
                elif text.startswith("(player"):
                    head, _, rest = text.partition(")")
                    team, unum = head[len("(player"):].split()
                    nums = [float(v) for v in rest.split()]
                    side = 0 if self.match.names[0] == team else (1 if self.match.names[1] == team else None)
                    if side is None or not 1 <= int(unum) <= 11 or len(nums) not in (2, 3, 5):
                        return False
                    i = 11 * side + int(unum) - 1
                    phys.trainer_move(i, nums[0], nums[1], nums[2] if len(nums) >= 3 else None,
                                      (nums[3], nums[4]) if len(nums) == 5 else None)
                else:
                    return False
            except ValueError:
                return False
            c.send("(ok move)")
            return True
        return False

    # ------------------------------------------------------------------ one cycle

    def _connected(self) -> list[PlayerClient]:
        return [p for p in self.players if p is not None and p.alive]

    def _think(self, max_wait: float = MAX_WAIT_S, count_missed: bool = True) -> None:
        """Send (think) and wait for every connected player's (done) (synch mode)."""
        players = self._connected()
        coaches = [c for c in self.coaches if c.alive and c.eye]
        for p in players:
            p.done = False
            p.send("(think)")
        for c in coaches:
            c.done = False
            c.send("(think)")
        started = _time.monotonic()
        while True:
            waiting = [p for p in players if p.alive and not p.done] + [c for c in coaches if c.alive and not c.done]
            if not waiting:
                self.cycles_missed = 0
                return
            left = max_wait - (_time.monotonic() - started)
            if left <= 0:
                if self.match.time > 0 and count_missed:
                    self.cycles_missed += 1
                    self.missed_total += 1
                    print(f"Someone missed a cycle at {self.match.time}", file=sys.stderr, flush=True)
                return
            self.poll(min(left, 0.05))

    def _flush_referee(self) -> None:
        """The referee's new messages, sent at once and stamped with the cycle they were called in
        (`Stadium::changePlayMode` -> `sendRefereeAudio`). A change made by a command (the kick that
        takes a free kick or kick-in: play_on) goes out while the cycle's commands are still arriving,
        with that cycle's time; one made in the step with the time the step started the clock at
        (the new cycle), and one that ends a stopped-clock mode (foul_charge -> free_kick) with the
        stopped cycle's time, before the clock moves on. Stamping them all with the time after the
        step told HELIOS that a free kick began, or play went on, one cycle later than it did."""
        log = self.match.referee_log
        if self._ref_seen >= len(log):
            return
        players = self._connected()
        for t, _, message in log[self._ref_seen:]:
            for p in players:
                p.send(hear_referee(t, message))
            for c in self.coaches:
                if c.alive and (c.side is not None or c.ear):
                    c.send(hear_referee(t, message))
        self._ref_seen = len(log)

    def _after_step(self) -> None:
        """Referee messages, sense_body, hear, see, see_global: what the clients get after a step."""
        m, phys = self.match, self.phys
        t = m.time
        players = self._connected()
        self._flush_referee()
        order = list(players)
        self.rng.shuffle(order)
        fullstate = (bool(self.sp_sent.fullstate_l), bool(self.sp_sent.fullstate_r))
        for p in order:
            p.send(sense_body_message(phys, p.index, t, p.version, int(self._states[p.index]),
                                      self.hearing.focus[p.index]))
            if fullstate[team_of(p.index)] and p.version >= 8:
                p.send(fullstate_message(phys, p.index, t, m.score, p.version))
        self.hearing.refill()
        for p in players:
            for message in self.hearing.deliver(p.index, t, p.ear):
                p.send(message)
        for p in order:
            p.see_count += 1
            width = float(phys.view_width[p.index]) / float(self.sp_sent.visible_angle)
            interval = 1 if width < 1.0 else (3 if width > 1.5 else 2)
            if p.see_count >= interval:
                p.see_count = 0
                p.send(see_message(phys, p.index, t, m.names, self.rng,
                                   self._kicked if p.version >= 13 else None))
        for c in self.coaches:
            if c.alive and c.eye:
                c.send(self._global_view("see_global"))
        monitors = [mon for mon in self.monitors if mon.alive]
        if monitors:
            for mon in monitors:
                mon.send(monitor_show(t, phys.playmode, m.names, m.score, phys, mon.version))

    def _kick_off_allowed(self) -> bool:
        full = all(p is not None and p.alive for p in self.players)
        return full or self.match.time > 0 or self.match.ref.stoppage >= int(self.sp_sent.connect_wait)

    def cycle(self, *, after_game: bool = False) -> None:
        """One cycle: think (synch) or one simulator step of wall time (real time), step, send.
        `after_game`: one of the `game_over_wait` cycles after time over (clients are leaving: a short
        wait, no missed cycles counted)."""
        if self.synch:
            if not self._connected():
                self.poll(0.05)  # nobody yet: run slowly, as rcssserver does at time 0
            elif after_game:
                self._think(max_wait=0.1, count_missed=False)
            else:
                self._think()
        else:
            deadline = self._next_step
            while True:
                left = deadline - _time.monotonic()
                if left <= 0:
                    break
                self.poll(left)
            self._next_step = max(deadline + float(self.sp_sent.simulator_step) / 1000.0, _time.monotonic())
        self.match.step(auto_kick_off=self._kick_off_allowed())
        self._kicked, self._kicking = self._kicking, np.zeros(22, dtype=bool)
        self._after_step()

    # ------------------------------------------------------------------ the game

    def run(self, max_wall_seconds: float | None = None) -> int:
        """Serve until time over (or `max_wall_seconds`), close the logs, print the result; 0 if all went well."""
        self.out(f"soccerdecide soccer2d server: players on {self.host}:{self.player_port}, trainer on "
                 f"{self.trainer_port}, online coaches on {self.olcoach_port}, "
                 f"{'synch' if self.synch else 'real-time'} mode")
        if int(self.sp_in.nr_extra_halfs) > 0 or bool(self.sp_in.penalty_shoot_outs):
            # rcssserver 19's defaults (nr_extra_halfs 2, penalty_shoot_outs true) ask for both
            self.out("Note: extra halves and penalty shoot-outs are not played by this server: a drawn game "
                     "ends at full time (clients are told nr_extra_halfs 0, penalty_shoot_outs 0)")
        self.out("Waiting for players to connect")
        self._next_step = _time.monotonic()
        started = _time.monotonic()
        code = 0
        try:
            while not self.match.over:
                if max_wall_seconds is not None and _time.monotonic() - started > max_wall_seconds:
                    self.out("Stopped: the wall-time limit was reached before time over")
                    code = 1
                    break
                if self.synch and self.cycles_missed > MAX_CYCLES_MISSED:
                    print("Waiting too long for clients! Exiting", file=sys.stderr, flush=True)
                    code = 1
                    break
                self.cycle()
            for _ in range(int(self.sp_sent.game_over_wait) if code == 0 else 0):
                if not self._connected():
                    break
                self.cycle(after_game=True)  # rcssserver waits game_over_wait cycles before it quits
        except BaseException as exc:
            self.match.keep_interrupted_logs(exc)
            self.close()
            raise
        self._finish()
        self.close()
        return code

    def _finish(self) -> None:
        m = self.match
        names = m.names
        if m.rcg is not None:
            m.rcg.write_result(m.time, result_stamp(m.start_time), names, m.score)
        for w in (m.rcg, m.rcl):
            if w is not None:
                w.close()
        for tmp, fixed in ((self.rcg_tmp, self.sp_in.game_log_fixed), (self.rcl_tmp, self.sp_in.text_log_fixed)):
            if tmp is not None and not fixed and tmp.exists():
                dated = _time.strftime(str(self.sp_in.log_date_format), _time.localtime(m.start_time)) \
                    if self.sp_in["game_log_dated"] else ""
                final = f"{dated}{names[0] or 'null'}_{m.score[0]}-vs-{names[1] or 'null'}_{m.score[1]}"
                tmp.replace(tmp.with_name(final + tmp.name[len("incomplete"):]))
        left, right = names[0] or "null", names[1] or "null"
        self.out(f"Game over: {left} {m.score[0]} - {m.score[1]} {right} at cycle {m.time} "
                 f"({self.missed_total} cycles a client missed, {self.errors_sent} error replies)")
