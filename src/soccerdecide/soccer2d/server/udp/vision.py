"""A player's `see` message, as rcssserver 19 builds it (`VisualSenderPlayerV18`, serializer v8+).

For every landmark (flags, goals), the ball and every other player on the field: the direction from
the player's face (body + neck, committed angles), visible when inside half the view width and
within the type's maximal observation length; behind the player only what is within
`visible_distance` is seen, by its "close" name (`(F)`, `(G)`, `(B)`, `(P)`) without detail.
Distances are quantised in log space (`quantize_step` for movable objects, `quantize_step_l` for
landmarks) then to 0.1; the distance and direction changes are given with probability falling from
1 at the type's far length to 0 at its too-far length (landmarks, ball, players' numbers); players
beyond `unum_far_length`... lose their number, then their team. Lines: the one (in the pitch) or up to
two (outside) touch or goal lines the line of sight crosses. The focus point is the player himself
(no `change_focus` model), which makes the quantisation the classic one.

Written by hand: the server's vision model is ours to reproduce; no library has it.
"""

from __future__ import annotations

import math

import numpy as np

from soccerdecide.angles import server_normalize_angle as normalize_angle
from soccerdecide.soccer2d.server.params import EPS, PITCH_LENGTH, PITCH_WIDTH, PlayerType
from soccerdecide.soccer2d.server.physics import Physics
from soccerdecide.soccer2d.server.sides import team_of
from soccerdecide.soccer2d.server.udp.wire import num, quantize, rad_to_ideg

HALF_L, HALF_W = PITCH_LENGTH / 2.0, PITCH_WIDTH / 2.0
_PEN_X, _PEN_Y, _GOAL_Y, _OUT_X, _OUT_Y = 36.0, 20.16, 7.01, 57.5, 39.0


def _landmarks() -> list[tuple[str, str, float, float]]:
    """(name, close name, x, y) in the server's order (`LandmarkReader`'s defaults, as it adds them)."""
    out: list[tuple[str, str, float, float]] = []

    def flag(name: str, x: float, y: float) -> None:
        out.append((f"(f {name})", "(F)", float(x), float(y)))

    for name, x, y in (("c", 0, 0), ("c t", 0, -HALF_W), ("c b", 0, HALF_W), ("r t", HALF_L, -HALF_W),
                       ("r b", HALF_L, HALF_W), ("l t", -HALF_L, -HALF_W), ("l b", -HALF_L, HALF_W)):
        flag(name, x, y)
    for side, x in (("r", HALF_L), ("l", -HALF_L)):
        flag(f"g {side} b", x, _GOAL_Y)
        out.append((f"(g {side})", "(G)", x, 0.0))
        flag(f"g {side} t", x, -_GOAL_Y)
    for side, x in (("r", _PEN_X), ("l", -_PEN_X)):
        flag(f"p {side} b", x, _PEN_Y)
        flag(f"p {side} c", x, 0.0)
        flag(f"p {side} t", x, -_PEN_Y)
    for edge, y in (("t", -_OUT_Y), ("b", _OUT_Y)):
        flag(f"{edge} 0", 0, y)
        for side, sign in (("r", 1), ("l", -1)):
            for d in (10, 20, 30, 40, 50):
                flag(f"{edge} {side} {d}", sign * d, y)
    for side, x in (("r", _OUT_X), ("l", -_OUT_X)):
        flag(f"{side} 0", x, 0)
        for edge, sign in (("t", -1), ("b", 1)):
            for d in (10, 20, 30):
                flag(f"{side} {edge} {d}", x, sign * d)
    return out


LANDMARKS = _landmarks()
_LM_XY = np.array([(x, y) for _, _, x, y in LANDMARKS])


def _prob(dist: float, far: float, too_far: float) -> float:
    """Probability of losing a detail at `dist` (server: (dist - far) / (too_far - far))."""
    if too_far <= far:
        return 1.0 if dist > far else 0.0
    return (dist - far) / (too_far - far)


def _quant_dist(actual: float, qstep: float) -> float:
    """`QuantizeObservation::calcDistImpl` with the focus point at the observer."""
    quant = math.exp(quantize(math.log(actual + EPS), qstep))
    observed = max(0.0, actual - ((actual - quant) + (actual - quant)) / 2.0)
    return quantize(observed, 0.1)


class VisionContext:
    """What one see message needs to know of the observer."""

    def __init__(self, phys: Physics, i: int, rng: np.random.Generator) -> None:
        self.phys, self.i, self.rng = phys, i, rng
        self.px, self.py = float(phys.pos[i, 0]), float(phys.pos[i, 1])
        self.vx, self.vy = float(phys.vel[i, 0]), float(phys.vel[i, 1])
        self.body, self.neck = float(phys.body[i]), float(phys.neck[i])
        self.half_view = math.radians(float(phys.view_width[i])) * 0.5
        self.ptype: PlayerType = phys.player_types[int(phys.type_id[i])]
        sp = phys.sp
        self.qstep, self.qstep_l = float(sp.quantize_step), float(sp.quantize_step_l)
        self.visible_distance = float(sp.visible_distance)

    def decide(self, prob: float) -> bool:
        if prob >= 1.0:
            return True
        if prob <= 0.0:
            return False
        return bool(self.rng.random() < prob)

    def direction(self, x: float, y: float) -> float:
        """`calcRadDir`: angle from the body, normalised, minus the neck, normalised."""
        from_body = normalize_angle(math.atan2(y - self.py, x - self.px) - self.body)
        return normalize_angle(from_body - self.neck)

    def changes(self, ovx: float, ovy: float, ox: float, oy: float, actual: float,
                noisy: float) -> tuple[float, float]:
        """`QuantizeObservation::calcVel`: (dist_chg, dir_chg)."""
        if actual == 0.0:
            return 0.0, 0.0
        rvx, rvy = ovx - self.vx, ovy - self.vy
        ex, ey = (ox - self.px) / actual, (oy - self.py) / actual
        dist_chg = rvx * ex + rvy * ey
        dir_chg = math.degrees((rvy * ex - rvx * ey) / actual)
        dir_chg = 0.0 if dir_chg == 0.0 else quantize(dir_chg, self.qstep)
        return noisy * quantize(dist_chg / actual, 0.02), dir_chg


def _landmark_items(c: VisionContext) -> list[str]:
    """Flags and goals (the hot loop of a see: the same equations as `direction` / `_quant_dist`,
    inlined, and the distance quantised only for what is seen)."""
    t = c.ptype
    out = []
    px, py, body, neck = c.px, c.py, c.body, c.neck
    half, max_len, close_len = c.half_view, t.flag_max_observation_length, c.visible_distance
    far, too_far, qstep = t.flag_chg_far_length, t.flag_chg_too_far_length, c.qstep_l
    atan2, hypot, log, exp, fmod = math.atan2, math.hypot, math.log, math.exp, math.fmod
    pi, two_pi = math.pi, 2.0 * math.pi
    for name, close, x, y in LANDMARKS:
        # normalize_angle(normalize_angle(atan2(...) - body) - neck), inlined (3 million calls a game)
        ang = atan2(y - py, x - px) - body
        if ang > two_pi or ang < -two_pi:
            ang = fmod(ang, two_pi)
        if ang < -pi:
            ang += two_pi
        if ang > pi:
            ang -= two_pi
        ang -= neck
        if ang > two_pi or ang < -two_pi:
            ang = fmod(ang, two_pi)
        if ang < -pi:
            ang += two_pi
        if ang > pi:
            ang -= two_pi
        actual = hypot(x - px, y - py)
        seen = abs(ang) < half and actual < max_len
        if not seen and actual > close_len:
            continue
        quant = exp(round(log(actual + EPS) / qstep) * qstep)
        noisy = round(max(0.0, actual - ((actual - quant) + (actual - quant)) / 2.0) / 0.1) * 0.1
        d = round(math.degrees(ang))
        if not seen:
            out.append(f"({close} {format(noisy, 'g')} {d})")
        elif c.decide(_prob(noisy, far, too_far)):
            out.append(f"({name} {format(noisy, 'g')} {d})")
        else:
            dchg, achg = c.changes(0.0, 0.0, x, y, actual, noisy)
            out.append(f"({name} {format(noisy, 'g')} {d} {format(dchg, 'g')} {format(achg, 'g')})")
    return out


def _ball_items(c: VisionContext) -> list[str]:
    phys, t = c.phys, c.ptype
    bx, by = float(phys.ball_pos[0]), float(phys.ball_pos[1])
    ang = c.direction(bx, by)
    actual = math.hypot(bx - c.px, by - c.py)
    noisy = _quant_dist(actual, c.qstep)
    if abs(ang) < c.half_view and actual < t.ball_max_observation_length:
        d = rad_to_ideg(ang)
        if c.decide(_prob(noisy, t.ball_vel_far_length, t.ball_vel_too_far_length)):
            return [f"((b) {num(noisy)} {d})"]
        dchg, achg = c.changes(float(phys.ball_vel[0]), float(phys.ball_vel[1]), bx, by, actual, noisy)
        return [f"((b) {num(noisy)} {d} {num(dchg)} {num(achg)})"]
    if actual <= c.visible_distance:
        return [f"((B) {num(noisy)} {rad_to_ideg(ang)})"]
    return []


def _player_items(c: VisionContext, names: tuple[str, str], kicked) -> list[str]:
    phys, t = c.phys, c.ptype
    out = []
    face = c.body + c.neck
    pos = phys.pos.tolist()
    for j in np.flatnonzero(phys.enabled):
        j = int(j)
        if j == c.i:
            continue
        ox, oy = pos[j]
        ang = c.direction(ox, oy)
        actual = math.hypot(ox - c.px, oy - c.py)
        if actual > c.visible_distance and not (abs(ang) < c.half_view and actual < t.player_max_observation_length):
            continue
        noisy = _quant_dist(actual, c.qstep)
        tackle = " t" if phys.tackle_cycles[j] > 0 else (" k" if kicked is not None and kicked[j] else "")
        if abs(ang) < c.half_view and actual < t.player_max_observation_length:
            d = rad_to_ideg(ang)
            team = names[team_of(j)]
            if c.decide(_prob(noisy, t.team_far_length, t.team_too_far_length)):
                out.append(f"((p) {num(noisy)} {d}{tackle})")
                continue
            if c.decide(_prob(noisy, t.unum_far_length, t.unum_too_far_length)):
                out.append(f'((p "{team}") {num(noisy)} {d}{tackle})')
                continue
            goalie = " goalie" if phys.goalie[j] else ""
            dchg, achg = c.changes(float(phys.vel[j, 0]), float(phys.vel[j, 1]), ox, oy, actual, noisy)
            body = rad_to_ideg(normalize_angle(float(phys.body[j]) - face))
            head = rad_to_ideg(normalize_angle(float(phys.body[j]) + float(phys.neck[j]) - face))
            out.append(f'((p "{team}" {int(phys.unum[j])}{goalie}) {num(noisy)} {d} {num(dchg)} {num(achg)} '
                       f"{body} {head}{tackle})")
        elif actual <= c.visible_distance:
            out.append(f"((P) {num(noisy)} {rad_to_ideg(ang)})")
    return out


def _line(c: VisionContext, name: str, where: float) -> str | None:
    """`VisualSenderPlayerV1::sendLine` (`where`: the line's x, or y for a touch line)."""
    px, py = c.px, c.py
    if name in ("l", "r"):
        normal = (0.0 if px < where else math.pi) if where < 0 else math.pi if px > where else 0.0
        to_line, start, stop, vert = where - px, -HALF_W, HALF_W, True
    else:
        if where < 0:
            normal = math.pi * 0.5 if py < where else -math.pi * 0.5
        else:
            normal = -math.pi * 0.5 if py > where else math.pi * 0.5
        to_line, start, stop, vert = where - py, -HALF_L, HALF_L, False
    sight = normalize_angle(normal - c.body - c.neck)
    if abs(sight) >= math.pi * 0.5:
        return None
    cross = to_line * math.tan(sight)
    cross = py - cross if vert else cross + px
    if cross < start or cross > stop:
        return None
    d = rad_to_ideg(sight - math.pi * 0.5) if sight > 0 else rad_to_ideg(sight + math.pi * 0.5)
    dist = quantize(math.exp(quantize(math.log(abs(to_line / math.cos(sight)) + EPS), c.qstep_l)), 0.1)
    return f"((l {name}) {num(dist)} {d})"


def _line_items(c: VisionContext) -> list[str]:
    inside = abs(c.px) < HALF_L and abs(c.py) < HALF_W
    max_count = 1 if inside else 2
    out: list[str] = []
    for name, where in (("l", -HALF_L), ("r", HALF_L), ("t", -HALF_W), ("b", HALF_W)):
        if len(out) >= max_count:
            break
        item = _line(c, name, where)
        if item is not None:
            out.append(item)
    return out


def see_message(phys: Physics, i: int, time: int, names: tuple[str, str], rng: np.random.Generator,
                kicked: np.ndarray | None = None) -> str:
    """`(see TIME ...)` for player index `i`: landmarks, ball, players, lines (server order). A seen
    player is marked `t` while tackling, else `k` in the cycle after a kick (`kicked`, protocol 13+)."""
    c = VisionContext(phys, i, rng)
    items = _landmark_items(c) + _ball_items(c) + _player_items(c, names, kicked) + _line_items(c)
    return f"(see {time} " + " ".join(items) + ")"
