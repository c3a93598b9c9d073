"""sense_body and the audio messages a player receives (rcssserver 19, `BodySenderPlayerV18`).

`sense_body_message` prints the player's view mode, stamina / effort / capacity, speed (amount and
direction relative to the face), neck angle, command counters, arm, focus, tackle, collisions,
foul and focus point in the v18 order (older protocols get a prefix of it: v13-17 without the
focus point, v12 without foul, v8-11 without collisions). The foul field is the foul referee's
(cycles left frozen after an intentional foul, the card); there is no arm or focus model in the
embedded simulator: those fields are the server's idle values.
"""

from __future__ import annotations

import math

from soccerdecide.angles import server_normalize_angle as normalize_angle
from soccerdecide.soccer2d.server.physics import (
    BALL_COLLIDE,
    C_ATTENTIONTO,
    C_CATCH,
    C_CHANGE_FOCUS,
    C_CHANGE_VIEW,
    C_DASH,
    C_KICK,
    C_MOVE,
    C_POINTTO,
    C_SAY,
    C_TACKLE,
    C_TURN,
    C_TURN_NECK,
    PLAYER_COLLIDE,
    POST_COLLIDE,
    TACKLE,
    Physics,
)
from soccerdecide.soccer2d.server.sides import FIRST_TEAM, SIDE_CHARS
from soccerdecide.soccer2d.server.udp.wire import num, quantize, rad_to_ideg_trunc


def view_width_name(phys: Physics, i: int) -> str:
    factor = float(phys.view_width[i]) / float(phys.sp.visible_angle)
    return "narrow" if factor < 1.0 else ("wide" if factor > 1.5 else "normal")


def _focus_name(phys: Physics, focus: int) -> str:
    """`none`, or the attended player as `l 3` / `r 7` (`PlayerBodySender`)."""
    if focus < 0:
        return "none"
    return f"{SIDE_CHARS[focus]} {int(phys.unum[focus])}"


def sense_body_message(phys: Physics, i: int, time: int, version: int, state: int, focus: int = -1) -> str:
    """`(sense_body TIME ...)`; `state` is the player's state bits of the step just done (collisions);
    `focus` the index of the player he attends to (`(attentionto ...)`), -1 for none."""
    c = phys.counts[i]
    vx, vy = float(phys.vel[i, 0]), float(phys.vel[i, 1])
    speed = quantize(math.hypot(vx, vy), 0.01)
    face = float(phys.body[i]) + float(phys.neck[i])
    head = rad_to_ideg_trunc(normalize_angle(math.atan2(vy, vx) - face))
    parts = [f"(view_mode {'high' if phys.high_quality[i] else 'low'} {view_width_name(phys, i)})",
             f"(stamina {num(float(phys.stamina[i]))} {num(float(phys.effort[i]))} {num(float(phys.capacity[i]))})",
             f"(speed {num(speed)} {head})", f"(head_angle {rad_to_ideg_trunc(float(phys.neck[i]))})",
             f"(kick {c[C_KICK]})", f"(dash {c[C_DASH]})", f"(turn {c[C_TURN]})", f"(say {c[C_SAY]})",
             f"(turn_neck {c[C_TURN_NECK]})", f"(catch {c[C_CATCH]})", f"(move {c[C_MOVE]})",
             f"(change_view {c[C_CHANGE_VIEW]})"]
    if version >= 18:
        parts.append(f"(change_focus {c[C_CHANGE_FOCUS]})")
    if version >= 8:
        parts += [f"(arm (movable 0) (expires 0) (target 0 0) (count {c[C_POINTTO]}))",
                  f"(focus (target {_focus_name(phys, focus)}) (count {c[C_ATTENTIONTO]}))",
                  f"(tackle (expires {int(phys.tackle_cycles[i])}) (count {c[C_TACKLE]}))"]
    if version >= 12:
        hits = [name for bit, name in ((BALL_COLLIDE, "(ball)"), (PLAYER_COLLIDE, "(player)"),
                                       (POST_COLLIDE, "(post)")) if state & bit]
        parts.append(f"(collision {' '.join(hits) if hits else 'none'})")
    if version >= 14:
        cards = int(phys.card_count[i])
        card = "red" if cards >= 2 else "yellow" if cards == 1 else "none"
        parts.append(f"(foul (charged {int(phys.foul_cycles[i])}) (card {card}))")
    if version >= 18:
        parts.append("(focus_point 0 0)")
    return f"(sense_body {time} " + " ".join(parts) + ")"


def hear_referee(time: int, message: str) -> str:
    return f"(hear {time} referee {message})"


def hear_self(time: int, text: str) -> str:
    return f'(hear {time} self "{text}")'


def hear_player(time: int, direction: int, ally: bool, unum: int, text: str) -> str:
    """A player's say as heard by another (v8+: full message for allies and opponents); `direction`
    is from the listener's body (`angleFromBody`, truncated as v8's `Rad2IDeg`)."""
    if ally:
        return f'(hear {time} {direction} our {unum} "{text}")'
    return f'(hear {time} {direction} opp "{text}")'


def hear_player_short(time: int, ally: bool, unum: int) -> str:
    """A say heard only partially (the listener's ear is on partial for that team): who, not what."""
    return f"(hear {time} our {unum})" if ally else f"(hear {time} opp)"


def say_text(arg: str) -> str | None:
    """The text of a `(say ...)` argument (quoted or not); None if it is empty or has a quote inside."""
    text = arg.strip()
    if len(text) >= 2 and text[0] == '"' and text[-1] == '"':
        text = text[1:-1]
    if not text or '"' in text:
        return None
    return text


def fullstate_message(phys: Physics, i: int, time: int, score: tuple[int, int], version: int) -> str:
    """`(fullstate TIME ...)` (`FullStateSenderPlayerV8`-`V18`): the exact state in global coordinates
    for a player of a side with `server::fullstate_l/r`; the score is the player's side first."""
    c = phys.counts[i]
    mode = phys.playmode
    if mode in ("free_kick_l", "free_kick_r") and phys.ball_catcher >= 0:
        mode = "goalie_catch_ball_" + mode[-1]
    counts = [c[C_KICK], c[C_DASH], c[C_TURN], c[C_CATCH], c[C_MOVE], c[C_TURN_NECK], c[C_CHANGE_VIEW], c[C_SAY]]
    if version >= 18:
        counts.append(c[C_CHANGE_FOCUS])
    own, other = (score[0], score[1]) if FIRST_TEAM[i] else (score[1], score[0])
    parts = [f"(pmode {mode})", f"(vmode {'high' if phys.high_quality[i] else 'low'} {view_width_name(phys, i)})",
             "(count " + " ".join(str(int(n)) for n in counts) + ")",
             f"(arm (movable 0) (expires 0) (target 0 0) (count {c[C_POINTTO]}))", f"(score {own} {other})",
             f"((b) {num(float(phys.ball_pos[0]))} {num(float(phys.ball_pos[1]))} "
             f"{num(float(phys.ball_vel[0]))} {num(float(phys.ball_vel[1]))})"]
    for j in range(len(phys.enabled)):
        if not phys.enabled[j]:
            continue
        goalie = " g" if phys.goalie[j] else ""
        item = (f"((p {SIDE_CHARS[j]} {int(phys.unum[j])}{goalie} {int(phys.type_id[j])}) "
                f"{num(float(phys.pos[j, 0]))} {num(float(phys.pos[j, 1]))} {num(float(phys.vel[j, 0]))} "
                f"{num(float(phys.vel[j, 1]))} {num(math.degrees(float(phys.body[j])))} "
                f"{num(math.degrees(float(phys.neck[j])))}")
        if version >= 18:
            item += " (focus_point 0 0)"
        item += (f" (stamina {num(float(phys.stamina[j]))} {num(float(phys.effort[j]))} "
                 f"{num(float(phys.recovery[j]))} {num(float(phys.capacity[j]))})")
        if phys.state[j] & TACKLE:
            item += " t"
        elif version >= 14 and phys.foul_cycles[j] > 0:
            item += " f"  # frozen after an intentional foul (`serializeFSPlayerState`)
        if version >= 14 and phys.card_count[j]:
            item += " r" if phys.card_count[j] >= 2 else " y"
        parts.append(item + ")")
    return f"(fullstate {time} " + " ".join(parts) + ")"
