"""The player's world model built from the real server's messages, behind the embedded simulator's
agent interface (`soccer2d.server.agent.WorldModel`), so skills, actions, attributes and teams run unchanged.

It holds between sensations, as librcsc's `WorldModel` does. In synch mode with `(synch_see)` the
server sends, every cycle, `sense_body` then (when due) `see`, then `(think)`: a `see` every cycle at
the narrow view width (60 deg), every second cycle at normal (120 deg), every third at wide (180
deg). So each step:

1. **prediction** (on `sense_body`, the first message of a step): the commands this player sent last
   cycle, if the server's counters say it executed them, move its own state (`prediction.step_self`:
   turn with inertia, dash, turn_neck, move; the kick accelerates the ball), the ball rolls with
   `ball_decay`, other players drift with their velocity and `player_decay`; every object's
   confidence counter (`count`, cycles since seen) goes up by one;
2. **sense_body** corrects the own state: neck, view mode, stamina and effort are exact; the
   velocity comes from `speed` (relative to the face = body + neck); the position advances by that
   velocity over the decay (`pos += vel / player_decay`, what the server moved the player by), unless
   a collision was sensed; its variance grows a little;
3. **see** (when it comes) corrects the pose: self-localisation from the seen flags (a
   least-squares rigid fit of their known positions to their polar observations gives position and
   facing at once) is fused with the dead-reckoned position by their variances; the ball and players
   are placed from their relative polar data (also the close `(B)`/`(P)` ones, seen only by touch
   within `visible_distance`), their velocity from `dist_chg`/`dir_chg` when given; unidentified
   players (too far for their number) are matched to the nearest known player of their team; the
   ball and players that should have been in view but were not are forgotten (NaN);
4. **hear**: a team-mate who saw the ball says where it is (`comm.py`); a player whose own sight
   of it is older takes that, advanced by one step;
5. `fullstate` (when the server has `fullstate_l/r` on) replaces everything with the exact state.

Heterogeneous types (`change_player_type`) are tracked for team-mates and the player itself. A
right-side player's own frame is the mirror of the server's (as librcsc does it). Objects never
seen, or unseen for longer than their stale limit, are unknown (NaN).
"""

from __future__ import annotations

import contextlib
import functools
import math

import numpy as np

from soccerdecide.soccer2d.server.agent import TeamView, WorldModel
from soccerdecide.soccer2d.server.params import PlayerParams, PlayerType, ServerParams, default_player_type
from soccerdecide.soccer2d.team.rcss.comm import decode_message
from soccerdecide.soccer2d.team.rcss.landmarks import landmark
from soccerdecide.soccer2d.team.rcss.messages import (
    GlobalView,
    Hear,
    InitReply,
    Message,
    Ok,
    Other,
    Params,
    See,
    SeenObject,
    SenseBody,
)
from soccerdecide.soccer2d.team.rcss.prediction import (
    SelfState,
    SentCommands,
    kick_accel,
    norm_deg,
    step_ball,
    step_self,
)

_D2R = math.pi / 180.0
NEVER = 1000  # confidence counter of an object never seen
BALL_STALE = 30  # cycles: an unseen ball's estimate is dropped after this
PLAYER_STALE = 30
SEE_POS_VAR_MIN = 0.01  # m^2: variance of a self-localisation from many near flags
DEAD_RECKON_VAR = 0.0004  # m^2 per step added to the own position between sees
COLLISION_VAR = 1.0
MAX_PLAYER_TYPES = 64  # more than any server sends (18 by default): a bound on what a datagram can grow
_BALL_PLACED = {"kick_off": (0.0, 0.0)}  # modes that put the ball at a known spot (own frame)


def localise(flags: list[tuple[tuple[float, float], float, float]]) -> tuple[float, float, float] | None:
    """Own position and facing (deg) from seen landmarks [(known position, distance, direction deg)].

    Solves f_i = p + R(face) g_i with g_i the seen polar offsets, in least squares (2-D Procrustes);
    needs two landmarks.
    """
    fit = localise_with_error(flags)
    return None if fit is None else fit[:3]


def localise_with_error(flags: list[tuple[tuple[float, float], float, float]]
                        ) -> tuple[float, float, float, float] | None:
    """`localise` plus the variance (m^2) of the position, from the fit's residuals.

    Remembered by its input (a player standing still sees the same flags the same way for many
    cycles; the fit is a pure function of them)."""
    if len(flags) < 2:
        return None
    return _fit(tuple(flags))


_sum = np.add.reduce  # what ndarray.sum / np.sum / np.mean call, without their Python wrappers


@functools.lru_cache(maxsize=4096)
def _fit(flags: tuple[tuple[tuple[float, float], float, float], ...]) -> tuple[float, float, float, float]:
    n = len(flags)
    rows = np.array([(f[0][0], f[0][1], f[1], f[2]) for f in flags], dtype=np.float64)
    F = rows[:, :2]
    d = rows[:, 2]
    a = rows[:, 3] * _D2R
    G = np.empty((n, 2))
    G[:, 0] = d * np.cos(a)
    G[:, 1] = d * np.sin(a)
    w = 1.0 / np.maximum(d, 1.0)  # near flags are measured more precisely
    w_sum = _sum(w)
    fc = _sum(w[:, None] * F, 0) / w_sum
    gc = _sum(w[:, None] * G, 0) / w_sum
    Fc, Gc = F - fc, G - gc
    s_cos = float(_sum(w * (Gc[:, 0] * Fc[:, 0] + Gc[:, 1] * Fc[:, 1])))
    s_sin = float(_sum(w * (Gc[:, 0] * Fc[:, 1] - Gc[:, 1] * Fc[:, 0])))
    face = math.atan2(s_sin, s_cos)
    c, s = math.cos(face), math.sin(face)
    p = fc - np.array([c * gc[0] - s * gc[1], s * gc[0] + c * gc[1]])
    # the measurement error of each flag: distance noise (quantised logarithm, 0.1 m) and 1 deg of direction
    sigma2 = (0.006 * d) ** 2 + 0.03 ** 2 + (d * 0.5 * _D2R) ** 2
    var = float(1.0 / _sum(1.0 / sigma2)) * 2.0
    if len(flags) >= 3:
        turned = np.empty((n, 2))
        turned[:, 0] = c * G[:, 0] - s * G[:, 1]
        turned[:, 1] = s * G[:, 0] + c * G[:, 1]
        pred = p + turned
        resid = float(_sum(_sum((pred - F) ** 2, 1)) / n)  # np.mean's sum, then its division
        var = max(var, resid / len(flags))
    return float(p[0]), float(p[1]), math.degrees(face), max(var, SEE_POS_VAR_MIN)


#: command text -> what the server will execute (a pure function; a cycle's commands repeat often:
#: turn_neck 0, the same say...)
_sent_from_text = functools.lru_cache(maxsize=4096)(SentCommands.from_text)


# What `RemoteWorld(oracle=...)` may take from fullstate: parts of the world (ball ... types), or decisions
# made on a true world while everything else uses the built one. "plan": the team's plan (`TeamBrain.plan`:
# who has the ball, the races, the chaser and pressers) on the whole true world; "hold" (the holder's kick)
# and "defend" (the tackle, press and mark) on a world whose ball and opponents are true, the rest built.
ORACLE_PARTS = ("ball", "mates", "opponents", "self", "types", "plan", "hold", "defend")
DECISION_PARTS = frozenset({"hold", "defend"})


class RemoteWorld:
    """Everything one player knows, updated message by message (see the module docstring)."""

    def __init__(self, team: str, *, use_fullstate: bool = True, oracle: frozenset[str] = frozenset()) -> None:
        self.team = team
        self.use_fullstate = use_fullstate  # False: build the model from see/sense_body even with fullstate
        unknown = set(oracle) - set(ORACLE_PARTS)
        if unknown:
            raise ValueError(f"unknown oracle part {sorted(unknown)[0]!r} (known: {', '.join(ORACLE_PARTS)})")
        self.oracle = frozenset(oracle)  # parts taken from fullstate, the rest built (see `_overlay`)
        self._truth: GlobalView | None = None
        self.side = "l"
        self.unum = 1
        self.time = 0
        self.playmode = "before_kick_off"
        self.score = (0, 0)
        self.sp = ServerParams()
        self.pp = PlayerParams()
        self.player_types: list[PlayerType] = [default_player_type(self.sp)]
        self.pos = np.full((22, 2), np.nan)
        self.vel = np.zeros((22, 2))
        self.body = np.zeros(22)
        self.neck = np.zeros(22)
        self.stamina = np.full(22, float(self.sp.stamina_max))
        self.effort = np.ones(22)
        self.recovery = np.ones(22)
        self.capacity = np.full(22, float(self.sp.stamina_capacity))
        self.type_id = np.zeros(22, dtype=np.int64)
        self.goalie = np.zeros(22, dtype=bool)
        self.seen_time = np.full(22, -1)
        self.count = np.full(22, NEVER)  # cycles since each player's position was seen
        self.ball_pos = np.array([np.nan, np.nan])
        self.ball_vel = np.zeros(2)
        self.ball_seen_time = -1
        self.last_ball_pos = np.array([np.nan, np.nan])  # where the ball was believed before it was lost
        self.ball_count = NEVER
        self.ball_vel_count = NEVER
        self.synch_see = False
        self.view_width_name = "normal"
        self.view_width_deg = self._view_width("normal")
        self.has_fullstate = False
        self.pos_var = 100.0  # variance (m^2) of the own position estimate
        self.sent = SentCommands()
        self.steps = 0  # sense_body messages handled (one per simulation step)
        self.see_steps = -1  # the step of the last see
        self._counts: dict[str, int] | None = None
        self._last_ball_seen: tuple[int, float, float] | None = None  # (step, x, y)
        self._last_player_seen: dict[int, tuple[int, float, float]] = {}
        self.heard_ball = 0  # ball messages from team-mates taken
        self.heard_players = 0  # player places from team-mates' messages taken
        self._per_type: tuple | None = None  # see _type_arrays
        self._types_version = 0  # goes up whenever _params changes player_types in place
        # the oracle's "plan": a world that reads fullstate, fed every message, whose view the plan uses
        self._plan_truth = RemoteWorld(team) if "plan" in self.oracle else None
        # the oracle's "hold" / "defend": a world with the true ball and opponents for those decisions
        self._decisions = self.oracle & DECISION_PARTS
        self._shadow = RemoteWorld(team, use_fullstate=False, oracle=frozenset({"ball", "opponents"})) \
            if self._decisions else None
        self._shadows = tuple(w for w in (self._plan_truth, self._shadow) if w is not None)  # fed every message

    @property
    def me(self) -> int:
        return self.unum - 1

    @property
    def my_type(self) -> PlayerType:
        return self.player_types[min(int(self.type_id[self.me]), len(self.player_types) - 1)]

    # ---- updates
    def update(self, msg: Message) -> None:
        for shadow in self._shadows:
            shadow.team = self.team
            shadow.update(msg)
        if isinstance(msg, InitReply) and msg.side is not None:
            self.side, self.unum = msg.side, int(msg.unum or 1)
            if msg.playmode:
                self._set_playmode(msg.playmode)
        elif isinstance(msg, Params):
            self._params(msg)
        elif isinstance(msg, SenseBody):
            self._sense_body(msg)
            self._overlay()
        elif isinstance(msg, See):
            if not self.has_fullstate:
                self._see(msg)
                self._overlay()
        elif isinstance(msg, GlobalView) and msg.kind == "fullstate" and self.oracle:
            self._truth = msg
            self._overlay()
        elif isinstance(msg, GlobalView) and msg.kind == "fullstate" and self.use_fullstate:
            self._fullstate(msg)
        elif isinstance(msg, Hear) and msg.sender == "referee":
            self._referee(msg.message)
        elif isinstance(msg, Hear) and msg.sender.startswith("our ") and not self.has_fullstate:
            self._hear_mate(msg)
            self._overlay()
        elif isinstance(msg, Ok) and msg.command == "synch_see":
            self.synch_see = True
            self.view_width_deg = self._view_width(self.view_width_name)
        elif isinstance(msg, Other) and msg.head in ("change_player_type", "player_type_change"):
            self._change_type(msg.args)

    def sent_commands(self, text: str) -> None:
        """The commands the player sent this cycle (they act in the step to the next cycle)."""
        self.sent = _sent_from_text(text)
        for shadow in self._shadows:
            shadow.sent_commands(text)

    def _params(self, msg: Params) -> None:
        self._types_version += 1
        target = {"server_param": self.sp, "player_param": self.pp}.get(msg.kind)
        if target is not None:
            known = {name for name, _ in target.items()}
            for k, v in msg.values.items():
                if k in known:
                    with contextlib.suppress(ValueError):
                        target.set(k, v)
            if msg.kind == "server_param":
                self.player_types[0] = default_player_type(self.sp)
            return
        values = dict(msg.values)
        with contextlib.suppress(ValueError, TypeError, OverflowError):
            tid = int(values.pop("id", 0))
            if not 0 <= tid < self._type_count():  # an id the server's player_types does not allow
                return
            known = {f for f, _ in default_player_type(self.sp).items()}
            ptype = PlayerType(id=tid, **{k: float(v) for k, v in values.items() if k in known})
            if all(math.isfinite(v) for _, v in ptype.items()):
                while len(self.player_types) <= tid:
                    self.player_types.append(self.player_types[0])
                self.player_types[tid] = ptype

    def _type_count(self) -> int:
        """How many player types the server said it has (player_param's player_types), at most 64."""
        try:
            return max(1, min(int(self.pp.player_types), MAX_PLAYER_TYPES))
        except (TypeError, ValueError, OverflowError):
            return 1

    def _change_type(self, args: tuple) -> None:
        """`(change_player_type UNUM TYPE)` for a team-mate or me; `(change_player_type UNUM)` for an
        opponent (his new type is not told)."""
        with contextlib.suppress(ValueError, TypeError, IndexError, OverflowError):
            unum = int(args[0])
            if not 1 <= unum <= 11:
                return
            if len(args) >= 2:
                tid = int(args[1])
                if 0 <= tid < len(self.player_types):
                    self.type_id[unum - 1] = tid

    # ---- the step: prediction, then sense_body
    def _sense_body(self, sb: SenseBody) -> None:
        me = self.me
        executed = self._executed(sb.counts)
        sent = self.sent if executed else SentCommands()
        ptype = self.my_type
        known = not math.isnan(self.pos[me, 0])
        state = SelfState(float(self.pos[me, 0]) if known else 0.0, float(self.pos[me, 1]) if known else 0.0,
                          float(self.vel[me, 0]), float(self.vel[me, 1]), float(self.body[me]),
                          float(self.neck[me]), float(self.stamina[me]), float(self.effort[me]))
        if self.steps > 0 and not self.has_fullstate:
            self._predict_ball(state, sent, ptype)
            nxt = step_self(state, sent, ptype, self.sp)
            self.body[me] = nxt.body
            moved = sent.body is not None and sent.body[0] == "move"
            if moved:
                self.pos[me] = (nxt.x, nxt.y)
                self.pos_var = 0.05
            self._predict_others()
        self.sent = SentCommands()
        self.steps += 1
        self.time = sb.time
        self.stamina[me], self.effort[me] = sb.stamina, sb.effort
        if sb.capacity is not None:
            self.capacity[me] = sb.capacity
        self.neck[me] = sb.head_angle
        self.view_width_name = sb.view_width
        self.view_width_deg = self._view_width(sb.view_width)
        if self.has_fullstate:
            return
        # speed is relative to the face; the server truncates its direction to whole degrees
        sd = sb.speed_dir + (0.5 if sb.speed_dir > 0 else -0.5 if sb.speed_dir < 0 else 0.0)
        heading = (self.body[me] + self.neck[me] + sd) * _D2R
        self.vel[me] = (sb.speed * math.cos(heading), sb.speed * math.sin(heading))
        collided = any(c != "none" for c in sb.collision)
        if self.steps > 1 and known and not (sent.body is not None and sent.body[0] == "move"):
            if collided:
                self.pos_var += COLLISION_VAR
            else:
                self.pos[me] += self.vel[me] / max(ptype.player_decay, 1e-6)
                self.pos_var += DEAD_RECKON_VAR + (0.005 * sb.speed) ** 2

    def _executed(self, counts: dict[str, int]) -> bool:
        """Did the server execute last cycle's body command (its counter went up)?"""
        prev, self._counts = self._counts, dict(counts)
        if prev is None or self.sent.body is None:
            return prev is not None
        name = self.sent.body[0]
        return counts.get(name, 0) > prev.get(name, 0)

    def _predict_ball(self, me: SelfState, sent: SentCommands, ptype: PlayerType) -> None:
        if math.isnan(self.ball_pos[0]):
            return
        ax = ay = 0.0
        if sent.body is not None and sent.body[0] == "kick":
            ax, ay = kick_accel(float(sent.body[1][0]), float(sent.body[1][1]), me, float(self.ball_pos[0]),
                                float(self.ball_pos[1]), ptype, self.sp)
        x, y, vx, vy = step_ball(*self.ball_pos, *self.ball_vel, ax, ay, self.sp)
        self.ball_pos[:] = (x, y)
        self.ball_vel[:] = (vx, vy)
        self.ball_count = min(NEVER, self.ball_count + 1)
        self.ball_vel_count = min(NEVER, self.ball_vel_count + 1)
        if self.ball_count > BALL_STALE:
            self.last_ball_pos[:] = self.ball_pos
            self.ball_pos[:] = np.nan
            self.ball_vel[:] = 0.0

    def _predict_others(self) -> None:
        known = ~np.isnan(self.pos[:, 0])
        known[self.me] = False
        if not known.any():
            return
        rows = known[:, None]  # the same element-wise steps as masked assignment, without the copies
        np.add(self.pos, self.vel, out=self.pos, where=rows)
        np.multiply(self.vel, self._decays()[:, None], out=self.vel, where=rows)
        np.minimum(NEVER, self.count + 1, out=self.count, where=known)
        stale = known & (self.count > PLAYER_STALE)
        if stale.any():
            self.pos[stale] = np.nan
            self.vel[stale] = 0.0

    def _type_arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """Each player's (player_decay, kickable_area) from his type, kept until a type changes."""
        key = (self.type_id.tobytes(), self._types_version)
        types = self.player_types
        cached = self._per_type
        if cached is None or cached[0] != key or cached[1] is not types:
            own = [types[min(int(t), len(types) - 1)] for t in self.type_id]
            cached = (key, types, np.array([t.player_decay for t in own]),
                      np.array([t.kickable_area for t in own]))
            self._per_type = cached
        return cached[2], cached[3]

    def _decays(self) -> np.ndarray:
        return self._type_arrays()[0]

    def _view_width(self, name: str) -> float:
        """Degrees of a view width name, as the server computes it from visible_angle: x 2/3, 4/3, 2 in
        synch_see mode (what the embedded simulator uses), x 1/2, 1, 2 otherwise."""
        base = float(self.sp.visible_angle)
        factors = {"narrow": 2 / 3, "normal": 4 / 3, "wide": 2.0} if self.synch_see else \
            {"narrow": 0.5, "normal": 1.0, "wide": 2.0}
        return base * factors.get(name, factors["normal"])

    # ---- see
    def _see(self, see: See) -> None:
        me = self.me
        flags = []
        for obj in see.objects:
            if obj.kind in ("flag", "goal") and not obj.close and obj.distance is not None:
                pos = landmark(obj.name, self.side)
                if pos is not None:
                    flags.append((pos, obj.distance, obj.direction))
        fix = localise_with_error(flags)
        if fix is None:
            return
        x, y, face, var = fix
        if math.isnan(self.pos[me, 0]) or self.pos_var > 25.0:
            self.pos[me] = (x, y)
            self.pos_var = var
        else:
            dx, dy = x - self.pos[me, 0], y - self.pos[me, 1]
            if dx * dx + dy * dy > 9.0 * (self.pos_var + var) + 0.25:  # the prediction broke: trust the see
                self.pos[me] = (x, y)
                self.pos_var = var
            else:
                k = self.pos_var / (self.pos_var + var)
                self.pos[me] += k * np.array([dx, dy])
                self.pos_var = (1.0 - k) * self.pos_var
        self.body[me] = norm_deg(face - self.neck[me])
        face = float(self.body[me] + self.neck[me])
        self.seen_time[me] = see.time
        self.count[me] = 0
        self.see_steps = self.steps
        mx, my = float(self.pos[me, 0]), float(self.pos[me, 1])
        ball_seen = False
        seen_players: set[int] = set()
        unknown: list[tuple[SeenObject, float, float]] = []
        for obj in see.objects:
            if obj.distance is None or obj.kind not in ("ball", "player"):
                continue
            ang = (face + obj.direction) * _D2R
            px, py = mx + obj.distance * math.cos(ang), my + obj.distance * math.sin(ang)
            if obj.kind == "ball":
                self._see_ball(obj, px, py, ang)
                ball_seen = True
            elif obj.unum is not None and obj.team is not None and not obj.close:
                k = (obj.unum - 1) + (0 if obj.team == self.team else 11)
                if k != me and 0 <= k < 22:
                    self._see_player(k, obj, px, py, ang, face)
                    seen_players.add(k)
            else:
                unknown.append((obj, px, py))
        # the estimates as floats, once: placing a player changes only his slot, which is then taken
        estimates = (self.pos.tolist(), self.count.tolist()) if unknown else None
        for obj, px, py in unknown:
            k = self._match_player(obj, px, py, seen_players, estimates)
            if k is not None:
                self._see_player(k, obj, px, py, None, face)
                seen_players.add(k)
        self._forget_unseen(face, ball_seen, seen_players)

    def _see_ball(self, obj: SeenObject, px: float, py: float, ang: float) -> None:
        me = self.me
        step = self.steps
        if obj.dist_change is not None and obj.dir_change is not None:
            erx, ery = math.cos(ang), math.sin(ang)
            vr = obj.dist_change
            vt = obj.dir_change * _D2R * obj.distance
            self.ball_vel[:] = (vr * erx - vt * ery + self.vel[me, 0], vr * ery + vt * erx + self.vel[me, 1])
            self.ball_vel_count = 0
        elif not math.isnan(self.ball_pos[0]) and self.ball_count <= 3:
            # no velocity seen: keep the predicted one unless the ball is not where it should be
            err = math.hypot(px - self.ball_pos[0], py - self.ball_pos[1])
            if err > 0.3 + 0.05 * (obj.distance or 0.0) and self._last_ball_seen is not None:
                s0, x0, y0 = self._last_ball_seen
                n = max(1, step - s0)
                decay = float(self.sp.ball_decay)
                travel = (1.0 - decay ** n) / (1.0 - decay)
                v0x, v0y = (px - x0) / travel, (py - y0) / travel
                self.ball_vel[:] = (v0x * decay ** n, v0y * decay ** n)
                self.ball_vel_count = n
        elif self._last_ball_seen is not None and step - self._last_ball_seen[0] <= 3:
            s0, x0, y0 = self._last_ball_seen
            n = max(1, step - s0)
            decay = float(self.sp.ball_decay)
            travel = (1.0 - decay ** n) / (1.0 - decay)
            self.ball_vel[:] = ((px - x0) / travel * decay ** n, (py - y0) / travel * decay ** n)
            self.ball_vel_count = n
        else:
            self.ball_vel[:] = 0.0
            self.ball_vel_count = NEVER
        self.ball_pos[:] = (px, py)
        self.ball_seen_time = self.time
        self.ball_count = 0
        self._last_ball_seen = (step, px, py)

    def _see_player(self, k: int, obj: SeenObject, px: float, py: float, ang: float | None, face: float) -> None:
        me = self.me
        if obj.dist_change is not None and obj.dir_change is not None and ang is not None:
            erx, ery = math.cos(ang), math.sin(ang)
            vt = obj.dir_change * _D2R * (obj.distance or 0.0)
            self.vel[k] = (obj.dist_change * erx - vt * ery + self.vel[me, 0],
                           obj.dist_change * ery + vt * erx + self.vel[me, 1])
        else:
            last = self._last_player_seen.get(k)
            if last is not None and 0 < self.steps - last[0] <= 2:
                n = self.steps - last[0]
                self.vel[k] = ((px - last[1]) / n * 0.4, (py - last[2]) / n * 0.4)
            else:
                self.vel[k] = 0.0
        self.pos[k] = (px, py)
        if obj.goalie:
            self.goalie[k] = True
        if obj.body_dir is not None:
            self.body[k] = norm_deg(face + obj.body_dir)
        if obj.head_dir is not None and obj.body_dir is not None:
            self.neck[k] = norm_deg(obj.head_dir - obj.body_dir)
        self.seen_time[k] = self.time
        self.count[k] = 0
        self._last_player_seen[k] = (self.steps, px, py)

    def _match_player(self, obj: SeenObject, px: float, py: float, taken: set[int],
                      estimates: tuple[list, list] | None = None) -> int | None:
        """The slot of a player seen without his number: the nearest estimate of his team (or of
        either team when the team is not told) that this see has not placed yet, within reach.
        `estimates`: (positions, counts) as lists, when the caller has them."""
        pos, count = estimates if estimates is not None else (self.pos.tolist(), self.count.tolist())
        me = self.me
        slots = range(22) if obj.team is None else range(0, 11) if obj.team == self.team else range(11, 22)
        best, best_d = None, math.inf
        for k in slots:
            if k == me or k in taken:
                continue
            x, y = pos[k]
            if math.isnan(x):
                continue
            d = math.hypot(x - px, y - py)
            gate = 2.0 + 1.2 * min(count[k], 30)
            if d < gate and d < best_d:
                best, best_d = k, d
        if best is None and obj.team is not None:
            # a player not tracked yet: only a slot never seen (or long lost) may take him
            free = [k for k in slots if k != me and k not in taken and math.isnan(pos[k][0])]
            if free:
                best = max(free, key=lambda k: (count[k], -k))
        return best

    def _forget_unseen(self, face: float, ball_seen: bool, seen_players: set[int]) -> None:
        """Objects whose estimate lies well inside the view cone but were not seen are not there."""
        me = self.me
        pos, count = self.pos.tolist(), self.count.tolist()
        mx, my = pos[me]
        half = self.view_width_deg * 0.5 - 5.0
        vd = float(self.sp.visible_distance)

        def in_view(x: float, y: float) -> bool:
            d = math.hypot(x - mx, y - my)
            if d < vd - 0.5:
                return True
            rel = abs(norm_deg(math.degrees(math.atan2(y - my, x - mx)) - face))
            return rel < half and d < 40.0

        if not ball_seen and not math.isnan(self.ball_pos[0]) and in_view(*self.ball_pos):
            self.last_ball_pos[:] = self.ball_pos
            self.ball_pos[:] = np.nan
            self.ball_vel[:] = 0.0
            self.ball_count = NEVER
        for k in range(22):
            if k == me or k in seen_players:
                continue
            x, y = pos[k]
            if math.isnan(x) or count[k] == 0:
                continue
            if in_view(x, y) and math.hypot(x - mx, y - my) < 20.0:
                self.pos[k] = np.nan
                self.vel[k] = 0.0
                self.count[k] = NEVER

    # ---- fullstate
    def _fullstate(self, fs: GlobalView) -> None:
        self.has_fullstate = True
        self.time = fs.time
        if fs.playmode:
            self._set_playmode(fs.playmode)
        if fs.score:
            self.score = fs.score  # already (ours, theirs) for a right-side player
        if fs.view_mode:
            self.view_width_deg = self._view_width(fs.view_mode[1])
        s = 1.0 if self.side == "l" else -1.0
        for obj in fs.objects:
            if obj.kind == "ball":
                self._take_true_ball(obj, s, fs.time)
                continue
            k = self._slot(obj)
            if k is None:
                continue
            self._take_true_player(k, obj, s, fs.time)
            self._take_true_type(k, obj)
            if len(obj.stamina) >= 4:
                self.stamina[k], self.effort[k], self.recovery[k], self.capacity[k] = obj.stamina[:4]

    def _overlay(self) -> None:
        """The oracle's parts (`ORACLE_PARTS`) of this cycle's fullstate laid over the built world.

        A diagnostic, not a way to play: with `oracle={"ball"}` a player knows the ball exactly and
        builds everything else from see, sense_body and hear, so a game says what the ball's
        estimate costs (#18: a full fullstate saved about four goals a game against HELIOS-base).
        Applied again after each see, hear and sense_body of the same cycle, whatever their order."""
        fs = self._truth
        if fs is None or fs.time != self.time:
            return
        s = 1.0 if self.side == "l" else -1.0
        me = self.me
        for obj in fs.objects:
            if obj.kind == "ball":
                if "ball" in self.oracle:
                    self._take_true_ball(obj, s, fs.time)
                    self.ball_vel_count = 0
                continue
            k = self._slot(obj)
            if k is None:
                continue
            if "types" in self.oracle:
                self._take_true_type(k, obj)
            if ("self" if k == me else "mates" if k < 11 else "opponents") in self.oracle:
                self._take_true_player(k, obj, s, fs.time)
                if k == me:
                    self.pos_var = 0.0

    def _slot(self, obj) -> int | None:
        """The index (0-10 ours, 11-21 theirs) of a fullstate player, None for anything else."""
        if obj.kind != "player" or obj.unum is None or not 1 <= obj.unum <= 11:
            return None
        return (obj.unum - 1) + (0 if obj.team == self.side else 11)

    def _take_true_ball(self, obj, s: float, time: int) -> None:
        """The ball of a fullstate (`s`: -1 mirrors a right-side player's frame)."""
        self.ball_pos[:] = (s * obj.x, s * obj.y)
        self.ball_vel[:] = (s * obj.vx, s * obj.vy)
        self.ball_seen_time = time
        self.ball_count = 0

    def _take_true_player(self, k: int, obj, s: float, time: int) -> None:
        """Player `k`'s place, velocity, body, neck and goalie flag from a fullstate."""
        self.pos[k] = (s * obj.x, s * obj.y)
        self.vel[k] = (s * obj.vx, s * obj.vy)
        self.body[k] = norm_deg((obj.body or 0.0) + (0.0 if s > 0 else 180.0))
        self.neck[k] = obj.neck or 0.0
        self.goalie[k] = obj.goalie
        self.seen_time[k] = time
        self.count[k] = 0

    def _take_true_type(self, k: int, obj) -> None:
        """Player `k`'s type from a fullstate's player name (`(p l 2 TYPE)`)."""
        if len(obj.name) > 3 and obj.name[-1].isdigit():
            self.type_id[k] = min(int(obj.name[-1]), len(self.player_types) - 1)

    # ---- team-mates
    def _hear_mate(self, msg: Hear) -> None:
        """A team-mate's message (`comm.py`), said last cycle: the ball taken when my own sight is older,
        each player he tells where he is taken when I have not seen him this cycle or last."""
        ball, players = decode_message(msg.message)
        if players and msg.unum is not None and 1 <= msg.unum <= 11:
            self._heard_players(players)
        if ball is None or (self.ball_count < 2 and not math.isnan(self.ball_pos[0])):
            return
        x, y, vx, vy = ball
        x, y, vx, vy = step_ball(x, y, vx, vy, 0.0, 0.0, self.sp)
        self.ball_pos[:] = (x, y)
        self.ball_vel[:] = (vx, vy)
        self.ball_count = 1
        self.ball_vel_count = 1
        self.heard_ball += 1

    def _heard_players(self, players: list[tuple[int, float, float]]) -> None:
        """Players a team-mate saw last cycle: a slot is his frame's and mine alike
        (both teams' slots are by unum); velocity is not told, so it is taken as zero."""
        me = self.me
        for slot, x, y in players:
            if slot == me or self.count[slot] < 2:
                continue
            self.pos[slot] = (x, y)
            self.vel[slot] = 0.0
            self.count[slot] = 1
            self.heard_players += 1

    # ---- referee
    def _referee(self, text: str) -> None:
        if text.startswith("goal_"):
            parts = text.split("_")  # goal_l_1
            if len(parts) == 3 and parts[2].isdigit():
                ours = parts[1] == self.side
                n = int(parts[2])
                self.score = (n, self.score[1]) if ours else (self.score[0], n)
            self._set_playmode(f"goal_{parts[1]}" if len(parts) >= 2 else text)
        else:
            self._set_playmode(text)

    def _set_playmode(self, mode: str) -> None:
        changed = mode != self.playmode
        self.playmode = mode
        if not changed or mode == "play_on" or self.has_fullstate:
            return
        base = mode[:-2] if mode.endswith(("_l", "_r")) else mode
        self.ball_vel[:] = 0.0  # the referee stops the ball and places it
        if base in _BALL_PLACED or mode == "before_kick_off":
            self.ball_pos[:] = _BALL_PLACED.get(base, (0.0, 0.0))
            self.ball_count = min(self.ball_count, 1)

    # ---- the agent interface
    def team_view(self) -> TeamView:
        """A `TeamView` in the own frame, as the embedded simulator builds one."""
        view = TeamView.__new__(TeamView)
        view.side = self.side
        view.time = self.time
        view.stoppage = 0
        view.playmode = self.playmode
        view.sp = self.sp
        view.player_types = self.player_types
        view.pos = self.pos.copy()
        view.vel = self.vel.copy()
        view.body = self.body.copy()
        view.neck = self.neck.copy()
        view.stamina, view.effort = self.stamina.copy(), self.effort.copy()
        view.recovery, view.capacity = self.recovery.copy(), self.capacity.copy()
        view.type_id = self.type_id.copy()
        view.goalie = self.goalie.copy()
        view.kickable_area = self._type_arrays()[1].copy()
        view.view_width = np.full(22, self._view_width("normal"))
        view.view_width[self.me] = self.view_width_deg
        view.ball_pos = self.ball_pos.copy()
        view.ball_vel = self.ball_vel.copy()
        view.score_ours, view.score_theirs = self.score
        view.ball_catcher = -1
        view.cache = {"counts": self.count.copy(), "ball_count": self.ball_count, "remote": True,
                      "last_ball": self.last_ball_pos.copy()}
        return view

    def world_model(self) -> WorldModel:
        view = self.team_view()
        if self._plan_truth is not None and self._plan_truth.has_fullstate:
            view.cache["plan_view"] = self._plan_truth.team_view()
        if self._shadow is not None and self._shadow._truth is not None:
            view.cache["oracle_view"] = self._shadow.team_view()
            view.cache["oracle_decisions"] = self._decisions
        return WorldModel(view, self.me)
