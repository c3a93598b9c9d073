"""The egocentric world model of one player: what it sees, in its team's own frame.

Seed B (section 3.3) insists that the attributes of a situation are computed from the player's own
relative world model, both when the agent plays on-line and when a supervisor labels a game log, so
that training and test data come from the same distribution. `EgoWorld` is that model, and it has
one constructor core (`EgoWorld.from_own_frame`) used by both sources:

* `EgoWorld.from_world(world)`: from the live `agent.WorldModel` of the embedded simulator;
* `EgoWorld.from_global(side, unum, ...)`: from plain global data of one cycle (positions, body,
  neck and view width of all 22 players in the server's frame, as a game log holds them);
  `EgoWorld.from_show(show, side, unum)` does this for a parsed `.rcg` show line.

Visibility is the server's view cone: an object is seen when its direction is within half the view
width of the face direction (body + neck), or when it is within `visible_distance` (the server's
"feel" radius, 3 m by default), the same rule as the simulator's view-cone filter. Objects not
seen are unknown (absent from the visible lists; the ball's position NaN).

Frame: the team attacks toward +x and defends the goal at x = -52.5; y grows toward the bottom
touch line, so a positive angle turns clockwise on the monitor, as in the server. Angles in degrees.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from soccerdecide.soccer2d.server._defaults import SERVER_DEFAULTS
from soccerdecide.soccer2d.team.geometry import norm_deg, norm_deg_array

DEFAULT_KICKABLE_AREA = float(SERVER_DEFAULTS["player_size"] + SERVER_DEFAULTS["ball_size"]
                              + SERVER_DEFAULTS["kickable_margin"])
DEFAULT_VISIBLE_DISTANCE = float(SERVER_DEFAULTS["visible_distance"])


def cone_mask(me_x: float, me_y: float, face_deg: float, view_width_deg: float, points: np.ndarray,
              visible_distance: float) -> np.ndarray:
    """Which of `points` (n, 2) are inside the view cone (or within the feel radius); NaN -> False."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    rel = points - (me_x, me_y)
    d = np.hypot(rel[:, 0], rel[:, 1])
    ang = norm_deg_array(np.degrees(np.arctan2(rel[:, 1], rel[:, 0])) - face_deg)
    seen = (np.abs(ang) <= view_width_deg * 0.5) | (d <= visible_distance)
    return seen & np.isfinite(d)


@dataclass(frozen=True)
class Seen:
    """Visible players of one team (teammates exclude the player itself), nearest first."""

    pos: np.ndarray  # (n, 2)
    vel: np.ndarray  # (n, 2)
    unum: np.ndarray  # (n,) int
    goalie: np.ndarray  # (n,) bool
    kickable_area: np.ndarray  # (n,)
    dist: np.ndarray  # (n,) distance to me

    def __len__(self) -> int:
        return int(self.pos.shape[0])


@dataclass(frozen=True)
class EgoWorld:
    """One player's view of one cycle (team's own frame). Build it with the class methods."""

    unum: int
    goalie: bool
    x: float
    y: float
    vx: float
    vy: float
    body: float  # global body direction in the own frame, (-180, 180]
    neck: float  # relative to the body
    view_width: float
    kickable_area: float
    ball_x: float  # NaN when not seen
    ball_y: float
    ball_vx: float
    ball_vy: float
    mates: Seen
    opponents: Seen
    time: int = 0

    # ------------------------------------------------------------------ constructors

    @classmethod
    def from_own_frame(cls, index: int, pos: np.ndarray, body: np.ndarray, neck: np.ndarray,
                       view_width: np.ndarray, ball_pos, *, vel: np.ndarray | None = None, ball_vel=None,
                       goalie: np.ndarray | None = None, kickable_area: np.ndarray | None = None,
                       visible_distance: float = DEFAULT_VISIBLE_DISTANCE, time: int = 0,
                       full_view: bool = False) -> EgoWorld:
        """The one constructor core: 22 players in the own frame, ours first (0..10 = unum 1..11).

        `index` is the player (0..10); `body` global degrees in the own frame, `neck` relative to the
        body, `view_width` degrees. `full_view=True` skips the cone (everything is seen).
        """
        pos = np.asarray(pos, dtype=float).reshape(22, 2)
        vel = np.zeros((22, 2)) if vel is None else np.asarray(vel, dtype=float).reshape(22, 2)
        body = np.asarray(body, dtype=float).reshape(22)
        neck = np.asarray(neck, dtype=float).reshape(22)
        width = np.broadcast_to(np.asarray(view_width, dtype=float), (22,))
        goalie = np.zeros(22, dtype=bool) if goalie is None else np.asarray(goalie, dtype=bool).reshape(22).copy()
        if not goalie.any():  # no flags given: unum 1 keeps goal, as in the server's convention
            goalie[[0, 11]] = True
        ka = np.full(22, DEFAULT_KICKABLE_AREA) if kickable_area is None else \
            np.broadcast_to(np.asarray(kickable_area, dtype=float), (22,))
        bpos = np.asarray(ball_pos, dtype=float).reshape(2)
        bvel = np.zeros(2) if ball_vel is None else np.asarray(ball_vel, dtype=float).reshape(2)
        mx, my = float(pos[index, 0]), float(pos[index, 1])
        face = float(body[index] + neck[index])
        if full_view:
            seen = np.isfinite(pos).all(axis=1)
            ball_seen = bool(np.isfinite(bpos).all())
        else:
            seen = cone_mask(mx, my, face, float(width[index]), pos, visible_distance)
            ball_seen = bool(cone_mask(mx, my, face, float(width[index]), bpos[None, :], visible_distance)[0])
        seen[index] = False

        def team(ks: np.ndarray) -> Seen:
            ks = ks[seen[ks]]
            d = np.hypot(pos[ks, 0] - mx, pos[ks, 1] - my)
            order = np.argsort(d, kind="stable")
            ks, d = ks[order], d[order]
            return Seen(pos=pos[ks].copy(), vel=vel[ks].copy(), unum=(ks % 11 + 1).astype(int),
                        goalie=goalie[ks].copy(), kickable_area=np.array(ka[ks], dtype=float), dist=d)

        if not ball_seen:
            bpos = np.array([math.nan, math.nan])
            bvel = np.array([math.nan, math.nan])
        return cls(unum=index + 1, goalie=bool(goalie[index]), x=mx, y=my, vx=float(vel[index, 0]),
                   vy=float(vel[index, 1]), body=norm_deg(float(body[index])), neck=float(neck[index]),
                   view_width=float(width[index]), kickable_area=float(ka[index]),
                   ball_x=float(bpos[0]), ball_y=float(bpos[1]), ball_vx=float(bvel[0]), ball_vy=float(bvel[1]),
                   mates=team(np.arange(11)), opponents=team(np.arange(11, 22)), time=int(time))

    @classmethod
    def from_global(cls, side: str, unum: int, pos: np.ndarray, body: np.ndarray, neck: np.ndarray,
                    view_width: np.ndarray, ball_pos, *, vel: np.ndarray | None = None, ball_vel=None,
                    goalie: np.ndarray | None = None, kickable_area: np.ndarray | None = None,
                    visible_distance: float = DEFAULT_VISIBLE_DISTANCE, time: int = 0,
                    full_view: bool = False) -> EgoWorld:
        """From one cycle of global data in the server's frame (as in a game log).

        Arrays hold the 22 players in server order (left 1..11, then right 1..11); `body` is the
        global body direction, `neck` relative to the body (degrees, as the rcg writes them). The
        player is (`side` 'l' or 'r', `unum`). For the right team the frame is mirrored (positions
        negated, body + 180), as the server does for what it sends to right-side players.
        """
        if side not in ("l", "r"):
            raise ValueError(f"side must be 'l' or 'r', got {side!r}")
        if not 1 <= unum <= 11:
            raise ValueError(f"unum must be 1..11, got {unum}")
        pos = np.asarray(pos, dtype=float).reshape(22, 2)
        body = np.asarray(body, dtype=float).reshape(22)
        vel = None if vel is None else np.asarray(vel, dtype=float).reshape(22, 2)
        bpos = np.asarray(ball_pos, dtype=float).reshape(2)
        bvel = None if ball_vel is None else np.asarray(ball_vel, dtype=float).reshape(2)
        neck = np.asarray(neck, dtype=float).reshape(22)
        width = np.broadcast_to(np.asarray(view_width, dtype=float), (22,))
        gk = None if goalie is None else np.asarray(goalie, dtype=bool).reshape(22)
        ka = None if kickable_area is None else np.broadcast_to(np.asarray(kickable_area, dtype=float), (22,))
        if side == "r":
            order = np.r_[11:22, 0:11]
            pos, body, neck, width = -pos[order], body[order] + 180.0, neck[order], width[order]
            vel = None if vel is None else -vel[order]
            bpos = -bpos
            bvel = None if bvel is None else -bvel
            gk = None if gk is None else gk[order]
            ka = None if ka is None else ka[order]
        return cls.from_own_frame(unum - 1, pos, body, neck, width, bpos, vel=vel, ball_vel=bvel, goalie=gk,
                                  kickable_area=ka, visible_distance=visible_distance, time=time,
                                  full_view=full_view)

    @classmethod
    def from_show(cls, show, side: str, unum: int, *, kickable_area: np.ndarray | None = None,
                  visible_distance: float = DEFAULT_VISIBLE_DISTANCE, full_view: bool = False) -> EgoWorld:
        """From one `(show ...)` of a game log (`logs.rcg.Show`, ours or the real server's)."""
        players = {(p.side, p.unum): p for p in show.players}
        keys = [("l", u) for u in range(1, 12)] + [("r", u) for u in range(1, 12)]
        nan = float("nan")
        rows = [players.get(k) for k in keys]
        pos = np.array([(p.x, p.y) if p is not None and p.state else (nan, nan) for p in rows])
        vel = np.array([(p.vx, p.vy) if p is not None and p.state else (0.0, 0.0) for p in rows])
        body = np.array([p.body if p is not None else 0.0 for p in rows])
        neck = np.array([p.neck if p is not None else 0.0 for p in rows])
        width = np.array([p.view_width if p is not None else 120.0 for p in rows])
        goalie = np.array([bool(p is not None and p.state & 0x8) for p in rows])
        bx, by, bvx, bvy = show.ball
        return cls.from_global(side, unum, pos, body, neck, width, (bx, by), vel=vel, ball_vel=(bvx, bvy),
                               goalie=goalie, kickable_area=kickable_area, visible_distance=visible_distance,
                               time=show.time, full_view=full_view)

    @classmethod
    def from_world(cls, world, *, full_view: bool = False) -> EgoWorld:
        """From the simulator's `agent.WorldModel` (its full state, filtered here by the view cone)."""
        v = world.view
        return cls.from_own_frame(world.index, v.pos, v.body, v.neck, v.view_width, v.ball_pos, vel=v.vel,
                                  ball_vel=v.ball_vel, goalie=v.goalie, kickable_area=v.kickable_area,
                                  visible_distance=float(v.sp.visible_distance), time=v.time,
                                  full_view=full_view)

    # ------------------------------------------------------------------ convenience

    @property
    def ball_known(self) -> bool:
        return math.isfinite(self.ball_x)

    @property
    def face(self) -> float:
        return norm_deg(self.body + self.neck)

    def distance_to(self, x: float, y: float) -> float:
        return math.hypot(x - self.x, y - self.y)

    def angle_to(self, x: float, y: float) -> float:
        """Direction of (x, y) relative to my body, (-180, 180]; NaN for an unknown point."""
        if not (math.isfinite(x) and math.isfinite(y)):
            return math.nan
        if x == self.x and y == self.y:
            return 0.0
        return norm_deg(math.degrees(math.atan2(y - self.y, x - self.x)) - self.body)

    def relative_angle(self, global_deg: float) -> float:
        """A global direction as seen from my body."""
        return norm_deg(global_deg - self.body)

    @property
    def kickable(self) -> bool:
        return self.ball_known and math.hypot(self.ball_x - self.x, self.ball_y - self.y) <= self.kickable_area

    @property
    def opponent_goalie(self) -> np.ndarray | None:
        """Position of the opponent goalie if seen."""
        k = np.flatnonzero(self.opponents.goalie)
        return self.opponents.pos[int(k[0])].copy() if len(k) else None
