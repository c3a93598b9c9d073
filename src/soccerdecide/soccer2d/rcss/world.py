"""The player's world model built from the real server's messages, behind the embedded simulator's
agent interface (`soccer2d.agent.WorldModel`), so skills, actions, attributes and teams run unchanged.

Two sources, as on a real team:
- `fullstate` (when the server has `fullstate_l/r` on): exact global state, mirrored into the own
  frame for a right-side player (the server sends raw field coordinates);
- otherwise `see` + `sense_body`: self-localisation from the seen flags (a least-squares rigid fit of
  the flags' known positions to their seen polar positions gives position and facing at once), then
  the ball and players from their relative polar data; objects not seen keep their last estimate,
  players never seen are unknown (NaN).
"""

from __future__ import annotations

import contextlib
import math

import numpy as np

from soccerdecide.soccer2d.agent import TeamView, WorldModel
from soccerdecide.soccer2d.params import PlayerParams, PlayerType, ServerParams, default_player_type
from soccerdecide.soccer2d.rcss.landmarks import landmark
from soccerdecide.soccer2d.rcss.messages import (
    GlobalView,
    Hear,
    InitReply,
    Message,
    Ok,
    Params,
    See,
    SenseBody,
)

_D2R = math.pi / 180.0
_PLAYMODES_WITH_SIDE = ("kick_off", "kick_in", "corner_kick", "goal_kick", "free_kick", "goal",
                        "indirect_free_kick", "offside", "foul_charge", "back_pass", "free_kick_fault",
                        "catch_fault", "penalty_kick", "goalie_catch_ball", "illegal_defense")


def localise(flags: list[tuple[tuple[float, float], float, float]]) -> tuple[float, float, float] | None:
    """Own position and facing (deg) from seen landmarks [(known position, distance, direction deg)].

    Solves f_i = p + R(face) g_i with g_i the seen polar offsets, in least squares (2-D Procrustes);
    needs two landmarks.
    """
    if len(flags) < 2:
        return None
    F = np.array([f[0] for f in flags], dtype=np.float64)
    d = np.array([f[1] for f in flags], dtype=np.float64)
    a = np.array([f[2] for f in flags], dtype=np.float64) * _D2R
    G = np.c_[d * np.cos(a), d * np.sin(a)]
    w = 1.0 / np.maximum(d, 1.0)  # near flags are measured more precisely
    fc = (w[:, None] * F).sum(0) / w.sum()
    gc = (w[:, None] * G).sum(0) / w.sum()
    Fc, Gc = F - fc, G - gc
    s_cos = float((w * (Gc[:, 0] * Fc[:, 0] + Gc[:, 1] * Fc[:, 1])).sum())
    s_sin = float((w * (Gc[:, 0] * Fc[:, 1] - Gc[:, 1] * Fc[:, 0])).sum())
    face = math.atan2(s_sin, s_cos)
    c, s = math.cos(face), math.sin(face)
    p = fc - np.array([c * gc[0] - s * gc[1], s * gc[0] + c * gc[1]])
    return float(p[0]), float(p[1]), math.degrees(face)


def _norm_deg(a: float) -> float:
    return (a + 180.0) % 360.0 - 180.0


class RemoteWorld:
    """Everything one player knows, updated message by message."""

    def __init__(self, team: str) -> None:
        self.team = team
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
        self.ball_pos = np.array([np.nan, np.nan])
        self.ball_vel = np.zeros(2)
        self.ball_seen_time = -1
        self.synch_see = False
        self.view_width_deg = self._view_width("normal")
        self.has_fullstate = False

    @property
    def me(self) -> int:
        return self.unum - 1

    # ---- updates
    def update(self, msg: Message) -> None:
        if isinstance(msg, InitReply) and msg.side is not None:
            self.side, self.unum = msg.side, int(msg.unum or 1)
            if msg.playmode:
                self.playmode = msg.playmode
        elif isinstance(msg, Params):
            self._params(msg)
        elif isinstance(msg, SenseBody):
            self._sense_body(msg)
        elif isinstance(msg, See):
            if not self.has_fullstate:
                self._see(msg)
        elif isinstance(msg, GlobalView) and msg.kind == "fullstate":
            self._fullstate(msg)
        elif isinstance(msg, Hear) and msg.sender == "referee":
            self._referee(msg.message)
        elif isinstance(msg, Ok) and msg.command == "synch_see":
            self.synch_see = True
            self.view_width_deg = self._view_width("normal")

    def _params(self, msg: Params) -> None:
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
        tid = int(values.pop("id", 0))
        known = {f for f, _ in default_player_type(self.sp).items()}
        ptype = PlayerType(id=tid, **{k: float(v) for k, v in values.items() if k in known})
        while len(self.player_types) <= tid:
            self.player_types.append(self.player_types[0])
        self.player_types[tid] = ptype

    def _sense_body(self, sb: SenseBody) -> None:
        self.time = sb.time
        me = self.me
        self.stamina[me], self.effort[me] = sb.stamina, sb.effort
        if sb.capacity is not None:
            self.capacity[me] = sb.capacity
        self.neck[me] = sb.head_angle
        self.view_width_deg = self._view_width(sb.view_width)
        if not self.has_fullstate:
            # speed is relative to the facing direction (body + neck)
            heading = (self.body[me] + self.neck[me] + sb.speed_dir) * _D2R
            self.vel[me] = (sb.speed * math.cos(heading), sb.speed * math.sin(heading))

    def _view_width(self, name: str) -> float:
        """Degrees of a view width name, as the server computes it from visible_angle: x 2/3, 4/3, 2 in
        synch_see mode (what the embedded simulator uses), x 1/2, 1, 2 otherwise."""
        base = float(self.sp.visible_angle)
        factors = {"narrow": 2 / 3, "normal": 4 / 3, "wide": 2.0} if self.synch_see else \
            {"narrow": 0.5, "normal": 1.0, "wide": 2.0}
        return base * factors.get(name, factors["normal"])

    def _see(self, see: See) -> None:
        me = self.me
        flags = []
        for obj in see.objects:
            if obj.kind in ("flag", "goal") and not obj.close and obj.distance is not None:
                pos = landmark(obj.name, self.side)
                if pos is not None:
                    flags.append((pos, obj.distance, obj.direction))
        fix = localise(flags)
        if fix is None:
            return
        x, y, face = fix
        self.pos[me] = (x, y)
        self.body[me] = _norm_deg(face - self.neck[me])
        self.seen_time[me] = see.time
        for obj in see.objects:
            if obj.distance is None or obj.close:
                continue
            ang = (face + obj.direction) * _D2R
            px, py = x + obj.distance * math.cos(ang), y + obj.distance * math.sin(ang)
            if obj.kind == "ball":
                self.ball_pos[:] = (px, py)
                self.ball_seen_time = see.time
                if obj.dist_change is not None and obj.dir_change is not None:
                    erx, ery = math.cos(ang), math.sin(ang)
                    vr = obj.dist_change
                    vt = obj.dir_change * _D2R * obj.distance
                    self.ball_vel[:] = (vr * erx - vt * ery + self.vel[me, 0], vr * ery + vt * erx + self.vel[me, 1])
            elif obj.kind == "player" and obj.unum is not None and obj.team is not None:
                k = (obj.unum - 1) + (0 if obj.team == self.team else 11)
                if k == me:
                    continue
                self.pos[k] = (px, py)
                self.goalie[k] = obj.goalie or self.goalie[k]
                if obj.body_dir is not None:
                    self.body[k] = _norm_deg(face + obj.body_dir)
                if obj.head_dir is not None and obj.body_dir is not None:
                    self.neck[k] = _norm_deg(obj.head_dir - obj.body_dir)
                self.seen_time[k] = see.time

    def _fullstate(self, fs: GlobalView) -> None:
        self.has_fullstate = True
        self.time = fs.time
        if fs.playmode:
            self.playmode = fs.playmode
        if fs.score:
            self.score = fs.score  # already (ours, theirs) for a right-side player
        if fs.view_mode:
            self.view_width_deg = self._view_width(fs.view_mode[1])
        s = 1.0 if self.side == "l" else -1.0
        for obj in fs.objects:
            if obj.kind == "ball":
                self.ball_pos[:] = (s * obj.x, s * obj.y)
                self.ball_vel[:] = (s * obj.vx, s * obj.vy)
                self.ball_seen_time = fs.time
            elif obj.kind == "player" and obj.unum is not None:
                k = (obj.unum - 1) + (0 if obj.team == self.side else 11)
                self.pos[k] = (s * obj.x, s * obj.y)
                self.vel[k] = (s * obj.vx, s * obj.vy)
                self.body[k] = _norm_deg((obj.body or 0.0) + (0.0 if s > 0 else 180.0))
                self.neck[k] = obj.neck or 0.0
                self.goalie[k] = obj.goalie
                if len(obj.name) > 3 and obj.name[-1].isdigit():
                    self.type_id[k] = int(obj.name[-1])
                if len(obj.stamina) >= 4:
                    self.stamina[k], self.effort[k], self.recovery[k], self.capacity[k] = obj.stamina[:4]
                self.seen_time[k] = fs.time

    def _referee(self, text: str) -> None:
        if text.startswith("goal_"):
            parts = text.split("_")  # goal_l_1
            if len(parts) == 3 and parts[2].isdigit():
                ours = parts[1] == self.side
                n = int(parts[2])
                self.score = (n, self.score[1]) if ours else (self.score[0], n)
            self.playmode = f"goal_{parts[1]}" if len(parts) >= 2 else text
        else:
            self.playmode = text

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
        view.kickable_area = np.array([self.player_types[min(int(t), len(self.player_types) - 1)].kickable_area
                                       for t in self.type_id])
        view.view_width = np.full(22, self._view_width("normal"))
        view.view_width[self.me] = self.view_width_deg
        view.ball_pos = self.ball_pos.copy()
        view.ball_vel = self.ball_vel.copy()
        view.score_ours, view.score_theirs = self.score
        view.ball_catcher = -1
        view.cache = {}
        return view

    def world_model(self) -> WorldModel:
        return WorldModel(self.team_view(), self.me)
