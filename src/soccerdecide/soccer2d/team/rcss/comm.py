"""Team-mates tell each other where the ball is, through the server's `say` / `hear`.

A player who saw the ball this cycle and believes he is the team-mate nearest to it says where it is
and how it moves: `(say "bXXXXXX")`, 7 characters of the server's say alphabet (v19 allows 10).
Position (own frame, 0.1 m) and velocity (0.05 m/cycle) are packed into one integer written in
base 62. Team-mates hear it the next cycle (`(hear T DIR our UNUM "b...")`, at most one team-mate
message per cycle, `hear_max`) and, if their own sight of the ball is older, take it, advanced by
one step of the ball's decay. So a player looking elsewhere still knows where the ball is, as in
every librcsc team (whose say messages do the same with their own codec).

Written by hand: a codec for a 10-character channel is specific to this server.
"""

from __future__ import annotations

import math

ALPHABET = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
BALL_TAG = "b"
_X, _Y, _V = 1160, 800, 121  # 0.1 m over -58..58, -40..40; 0.05 m/cycle over -3..3
_DIGITS = 6


def _q(value: float, lo: float, step: float, n: int) -> int:
    return max(0, min(n - 1, int(round((value - lo) / step))))


def encode_ball(x: float, y: float, vx: float, vy: float) -> str:
    """The say message for a ball at (x, y) moving (vx, vy) (own frame)."""
    code = _q(x, -58.0, 0.1, _X)
    code = code * _Y + _q(y, -40.0, 0.1, _Y)
    code = code * _V + _q(vx, -3.0, 0.05, _V)
    code = code * _V + _q(vy, -3.0, 0.05, _V)
    digits = []
    for _ in range(_DIGITS):
        code, r = divmod(code, len(ALPHABET))
        digits.append(ALPHABET[r])
    return BALL_TAG + "".join(reversed(digits))


def decode_ball(text: str) -> tuple[float, float, float, float] | None:
    """(x, y, vx, vy) of a ball message, or None when the text is not one (never raises)."""
    text = text.strip().strip('"')
    if len(text) != 1 + _DIGITS or not text.startswith(BALL_TAG):
        return None
    code = 0
    for ch in text[1:]:
        k = ALPHABET.find(ch)
        if k < 0:
            return None
        code = code * len(ALPHABET) + k
    code, vy = divmod(code, _V)
    code, vx = divmod(code, _V)
    code, y = divmod(code, _Y)
    if code >= _X:
        return None
    return -58.0 + 0.1 * code, -40.0 + 0.1 * y, -3.0 + 0.05 * vx, -3.0 + 0.05 * vy


def ball_message(world) -> str | None:
    """What this player should say now: the ball, if he saw it this cycle and is the team-mate
    nearest to it as far as he knows; else None."""
    if world.ball_count != 0 or math.isnan(world.ball_pos[0]) or world.playmode == "before_kick_off":
        return None
    me = world.me
    bx, by = world.ball_pos
    mine = math.hypot(world.pos[me, 0] - bx, world.pos[me, 1] - by)
    for k in range(11):
        if k == me or math.isnan(world.pos[k, 0]) or world.count[k] > 10:
            continue
        if math.hypot(world.pos[k, 0] - bx, world.pos[k, 1] - by) < mine - 0.5:
            return None
    return encode_ball(bx, by, *world.ball_vel)
