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


# ---- players too (`TeamTalk`): who is where, for the holder who cannot see behind him
PLAYERS_TAG = "p"  # "p" + 3 players (3 characters each): 10 characters
BALL_AND_PLAYER_TAG = "B"  # "B" + the ball's 6 + one player's 3: 10 characters
_SLOTS, _PX, _PY = 22, 106, 102  # 0-10 the speaker's team-mates, 11-21 opponents; 1.01 m x 0.69 m cells
_PX0, _PY0, _PXS, _PYS = -53.0, -34.845, 1.01, 0.69
_PLAYER_DIGITS = 3
MESSAGE_CHARS = 10  # rcssserver 19's say_msg_size


def _digits(code: int, n: int) -> str:
    out = []
    for _ in range(n):
        code, r = divmod(code, len(ALPHABET))
        out.append(ALPHABET[r])
    return "".join(reversed(out))


def _number(text: str) -> int | None:
    code = 0
    for ch in text:
        k = ALPHABET.find(ch)
        if k < 0:
            return None
        code = code * len(ALPHABET) + k
    return code


def encode_player(slot: int, x: float, y: float) -> str:
    """Three characters for player `slot` (0-10 our unum - 1, 11-21 opponents) at (x, y), own frame;
    the cell (1.01 m by 0.69 m) of the position, clipped to the field and a little beyond."""
    if not 0 <= slot < _SLOTS:
        raise ValueError(f"player slot {slot} is not 0..21")
    code = (slot * _PX + _q(x, _PX0, _PXS, _PX)) * _PY + _q(y, _PY0, _PYS, _PY)
    return _digits(code, _PLAYER_DIGITS)


def decode_player(text: str) -> tuple[int, float, float] | None:
    """(slot, x, y) of three characters of `encode_player`, or None (never raises)."""
    code = _number(text) if len(text) == _PLAYER_DIGITS else None
    if code is None:
        return None
    code, y = divmod(code, _PY)
    slot, x = divmod(code, _PX)
    if slot >= _SLOTS:
        return None
    return slot, _PX0 + _PXS * x, _PY0 + _PYS * y


def decode_message(text: str) -> tuple[tuple[float, float, float, float] | None, list[tuple[int, float, float]]]:
    """(the ball or None, [players]) of any of our messages: a ball message, "B" ball + player, or
    "p" + players. Anything else gives (None, []) (never raises)."""
    text = text.strip().strip('"')
    if text.startswith(BALL_TAG):
        return decode_ball(text), []
    if text.startswith(BALL_AND_PLAYER_TAG) and len(text) == 1 + _DIGITS + _PLAYER_DIGITS:
        ball = decode_ball(BALL_TAG + text[1:1 + _DIGITS])
        player = decode_player(text[1 + _DIGITS:])
        return ball, [player] if ball is not None and player is not None else []
    if text.startswith(PLAYERS_TAG) and len(text) > 1 and (len(text) - 1) % _PLAYER_DIGITS == 0:
        players = [decode_player(text[k:k + _PLAYER_DIGITS]) for k in range(1, len(text), _PLAYER_DIGITS)]
        return None, [p for p in players if p is not None]
    return None, []


def round_robin_sender(time: int) -> int:
    """The unum (2-11: the field players in turn) whose cycle it is to tell what he sees, as
    HELIOS-base's `SampleCommunication::updateCurrentSender` does for its field players."""
    return 2 + time % 10


def nearest_mate_to_ball(world) -> int | None:
    """The index (0-10) of the team-mate nearest the ball in this player's world (himself too), or None."""
    if math.isnan(world.ball_pos[0]):
        return None
    bx, by = world.ball_pos
    best, best_d = None, math.inf
    for k in range(11):
        if math.isnan(world.pos[k, 0]) or (k != world.me and world.count[k] > 10):
            continue
        d = math.hypot(world.pos[k, 0] - bx, world.pos[k, 1] - by)
        if d < best_d:
            best, best_d = k, d
    return best


def players_to_tell(world, n: int, said: dict[int, int]) -> list[str]:
    """Up to `n` player records of the players this player saw this cycle, the ones nearest the
    ball first (opponents count as 0.7 of their distance: they are what a passer misses), each
    skipped when he said it in the last 3 cycles (`said`: slot -> time, updated)."""
    if math.isnan(world.ball_pos[0]):
        return []
    bx, by = world.ball_pos
    me = world.me
    ranked = []
    for k in range(22):
        if k == me or world.count[k] != 0 or math.isnan(world.pos[k, 0]):
            continue
        if world.time - said.get(k, -100) < 3:
            continue
        d = math.hypot(world.pos[k, 0] - bx, world.pos[k, 1] - by) * (0.7 if k >= 11 else 1.0)
        if d < 40.0:
            ranked.append((d, k))
    out = []
    for _, k in sorted(ranked)[:n]:
        said[k] = world.time
        out.append(encode_player(k, float(world.pos[k, 0]), float(world.pos[k, 1])))
    return out


class TeamTalk:
    """What one player says and whom he listens to, cycle by cycle (`RemotePlayer(talk="players")`).

    Each cycle one field player in turn (`round_robin_sender`) tells three players he sees near the
    ball; the team-mate nearest the ball who saw it tells the ball and one player. The player
    nearest the ball (usually the holder, who kicks within a cycle or two and sees only his narrow
    view) listens to the sender of the cycle; the others listen to the team-mate nearest the ball.
    So the holder learns, over a few cycles, where the opponents he cannot see are: in #18's lost
    passes the passer's world did not hold the interceptor where he was in 8 of 20. A server hears
    one team-mate message a cycle (`hear_max`); `attentionto` picks whose (rcssserver's
    `AudioSenderPlayerv8::Focused`). HELIOS-base's `SampleCommunication` is the model, written here
    from its idea, not its code."""

    def __init__(self) -> None:
        self.said: dict[int, int] = {}

    def message(self, world) -> str | None:
        """The say message for this cycle, or None."""
        if world.playmode == "before_kick_off" or math.isnan(world.pos[world.me, 0]):
            return None
        ball = ball_message(world)
        if ball is not None:
            players = players_to_tell(world, 1, self.said)
            return BALL_AND_PLAYER_TAG + ball[1:] + players[0] if players else ball
        if world.unum == round_robin_sender(world.time):
            players = players_to_tell(world, 3, self.said)
            return PLAYERS_TAG + "".join(players) if players else None
        return None

    def attention(self, world) -> int | None:
        """The unum to listen to this cycle (`(attentionto our UNUM)`), or None to leave it."""
        nearest = nearest_mate_to_ball(world)
        if nearest is None:
            return None
        if nearest == world.me:
            sender = round_robin_sender(world.time)  # his say and my attention act in the same step
            return sender if sender != world.unum else None
        return nearest + 1
