"""Pictures of a game log: a PNG of one cycle, a GIF of a stretch of cycles (matplotlib, Agg).

The field is drawn as the monitor shows it (y grows downward, so the top touch line is y = -34),
players as circles of their size scaled up for legibility with the body direction as a line, the
goalies darker, the ball white with a black edge.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.animation import FuncAnimation, PillowWriter  # noqa: E402
from matplotlib.patches import Arc, Circle, Rectangle  # noqa: E402

from soccerdecide.atomicio import atomic_write_path  # noqa: E402
from soccerdecide.errors import SoccerdecideError  # noqa: E402
from soccerdecide.soccer2d.server.logs.rcg import RcgLog, Show, read_rcg  # noqa: E402
from soccerdecide.soccer2d.server.params import (  # noqa: E402
    GOAL_AREA_LENGTH,
    GOAL_AREA_WIDTH,
    GOAL_DEPTH,
    PENALTY_AREA_LENGTH,
    PENALTY_AREA_WIDTH,
    PITCH_LENGTH,
    PITCH_WIDTH,
)

COLORS = {"l": ("#f2d024", "#a68a00"), "r": ("#d03c3c", "#7a1010")}
HL, HW = PITCH_LENGTH / 2, PITCH_WIDTH / 2


def draw_field(ax) -> None:
    ax.set_facecolor("#2e8b3a")
    ax.add_patch(Rectangle((-HL - 3, -HW - 3), PITCH_LENGTH + 6, PITCH_WIDTH + 6, color="#2e8b3a", zorder=0))
    line = {"color": "white", "lw": 1.2, "fill": False, "zorder": 1}
    ax.add_patch(Rectangle((-HL, -HW), PITCH_LENGTH, PITCH_WIDTH, **line))
    ax.plot([0, 0], [-HW, HW], color="white", lw=1.2, zorder=1)
    ax.add_patch(Circle((0, 0), 9.15, **line))
    for s in (-1, 1):
        x0 = s * HL
        ax.add_patch(Rectangle((x0 if s < 0 else x0 - PENALTY_AREA_LENGTH, -PENALTY_AREA_WIDTH / 2),
                               PENALTY_AREA_LENGTH, PENALTY_AREA_WIDTH, **line))
        ax.add_patch(Rectangle((x0 if s < 0 else x0 - GOAL_AREA_LENGTH, -GOAL_AREA_WIDTH / 2),
                               GOAL_AREA_LENGTH, GOAL_AREA_WIDTH, **line))
        ax.add_patch(Rectangle((x0 if s > 0 else x0 - GOAL_DEPTH, -7.01), GOAL_DEPTH, 14.02,
                               color="#dddddd", zorder=1))
        ax.add_patch(Arc((s * (HL - 11.0), 0), 18.3, 18.3, theta1=127 if s > 0 else -53,
                         theta2=233 if s > 0 else 53, color="white", lw=1.2, zorder=1))
    ax.set_xlim(-HL - 3, HL + 3)
    ax.set_ylim(HW + 3, -HW - 3)  # y downward, as on the monitor
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])


def draw_show(ax, show: Show, names: tuple[str, str], title_extra: str = "") -> list:
    """Players and ball of one show; returns the artists (for animation)."""
    import math

    artists = []
    for p in show.players:
        if p.state == 0:
            continue
        fill, dark = COLORS[p.side]
        goalie = bool(p.state & 0x8)
        c = Circle((p.x, p.y), 0.9, facecolor=dark if goalie else fill, edgecolor="black", lw=0.8, zorder=3)
        ax.add_patch(c)
        th = math.radians(p.body)
        (ln,) = ax.plot([p.x, p.x + 1.4 * math.cos(th)], [p.y, p.y + 1.4 * math.sin(th)], color="black",
                        lw=1.0, zorder=4)
        tx = ax.text(p.x, p.y, str(p.unum), ha="center", va="center", fontsize=5.5, zorder=5,
                     color="white" if goalie or p.side == "r" else "black")
        artists += [c, ln, tx]
    b = Circle((show.ball[0], show.ball[1]), 0.55, facecolor="white", edgecolor="black", lw=0.8, zorder=6)
    ax.add_patch(b)
    artists.append(b)
    title = (f"{names[0]} {show.score[0]} - {show.score[1]} {names[1]}    cycle {show.time}    "
             f"{show.playmode}{title_extra}")
    artists.append(ax.set_title(title, fontsize=10))
    return artists


def render_png(log: RcgLog | str | Path, cycle: int, out: str | Path, dpi: int = 110) -> Path:
    """A PNG snapshot of cycle `cycle` of a log (ours or the real server's)."""
    if not isinstance(log, RcgLog):
        log = read_rcg(log)
    show = log.show_at(cycle)
    fig, ax = plt.subplots(figsize=(9.0, 6.2))
    draw_field(ax)
    draw_show(ax, show, log.team_names)
    fig.tight_layout()
    out = Path(out)
    with atomic_write_path(out) as tmp:
        fig.savefig(tmp, format="png", dpi=dpi)
    plt.close(fig)
    return out


def render_gif(log: RcgLog | str | Path, start: int, frames: int, out: str | Path, fps: int = 10,
               step: int = 1, dpi: int = 70) -> Path:
    """A GIF of `frames` shows from cycle `start` (every `step`-th show)."""
    if not isinstance(log, RcgLog):
        log = read_rcg(log)
    shows = [s for s in log.shows if s.time >= start][: frames * step: step]
    if not shows:
        raise SoccerdecideError(f"no show at or after cycle {start} in the log")
    fig, ax = plt.subplots(figsize=(8.0, 5.5))
    draw_field(ax)
    current: list = []

    def update(k: int) -> list:
        for a in current:
            if a is not ax.title:
                a.remove()
        current.clear()
        current.extend(draw_show(ax, shows[k], log.team_names))
        return current

    anim = FuncAnimation(fig, update, frames=len(shows), blit=False)
    out = Path(out)
    try:
        with atomic_write_path(out, keep_suffix=True) as tmp:  # Pillow picks the format by the suffix
            anim.save(str(tmp), writer=PillowWriter(fps=fps), dpi=dpi)
    finally:
        plt.close(fig)
    return out
