"""Draw an episode on the field (PNG): robot path coloured by skill, heading ticks, ball, target point.

The episode comes from a collected dataset (rows of one `episode`): the path is the robot's believed
position (my_x, my_y), the heading is recovered from theta_to_opp_goal, the ball is the last seen ball,
and the target is the point behind the final ball position on the line from the opponent goal centre.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from soccerdecide.data import Dataset
from soccerdecide.errors import DataError, SoccerdecideError
from soccerdecide.humanoid.features import FEATURE_NAMES
from soccerdecide.humanoid.field import Field
from soccerdecide.humanoid.referee import BehindBallGoal
from soccerdecide.humanoid.skills import SKILL_NAMES

_LINE = "#8aa88a"
SKILL_COLOURS = ("#1f77b4", "#2ca02c", "#d62728", "#9467bd", "#ff7f0e", "#8c564b")


@dataclass
class EpisodePath:
    """Arrays of one episode, one entry per recorded cycle."""

    episode: int
    time_s: np.ndarray
    x: np.ndarray
    y: np.ndarray
    heading: np.ndarray  # rad
    ball_x: np.ndarray
    ball_y: np.ndarray
    skill: np.ndarray


def episode_path(ds: Dataset, episode: int | None, field: Field) -> EpisodePath:
    """The rows of `episode` (default: the first in the file) as arrays; one-line error if absent."""
    if "episode" not in ds.meta:
        raise DataError("dataset has no 'episode' column (not a humanoid collection?)")
    missing = [n for n in FEATURE_NAMES if n not in ds.feature_names]
    if missing:
        raise DataError(f"dataset lacks the humanoid feature '{missing[0]}'")
    eps = np.asarray(ds.meta["episode"]).astype(np.int64)
    if ds.n_rows == 0:
        raise DataError("dataset has no rows")
    chosen = int(eps[0]) if episode is None else int(episode)
    mask = eps == chosen
    if not mask.any():
        present = np.unique(eps)
        shown = ", ".join(str(e) for e in present[:10]) + (", ..." if len(present) > 10 else "")
        raise SoccerdecideError(f"episode {chosen} is not in the file (episodes in it: {shown})")
    col = {name: ds.X[mask, ds.feature_names.index(name)] for name in FEATURE_NAMES}
    gx, gy = field.opp_goal
    mx, my = col["my_x"], col["my_y"]
    heading = np.arctan2(gy - my, gx - mx) - np.radians(col["theta_to_opp_goal"])
    times = np.asarray(ds.meta.get("time_s", np.arange(mask.sum()) * 0.02))[mask].astype(float)
    return EpisodePath(chosen, times, mx, my, heading, col["ball_x"], col["ball_y"], ds.y[mask])


def plot_episode(path: EpisodePath, field: Field, output: str | Path, title: str = "",
                 goal: BehindBallGoal | None = None, tick_every_s: float = 1.0) -> Path:
    """Write the episode drawing to `output` (PNG), atomically."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection
    from matplotlib.lines import Line2D
    from matplotlib.patches import Rectangle

    from soccerdecide.atomicio import atomic_write_path

    goal = goal or BehindBallGoal()
    fig, (ax_full, ax) = plt.subplots(1, 2, figsize=(13, 5.2), gridspec_kw={"width_ratios": [1.35, 1]})
    for a in (ax_full, ax):
        _draw_field(a, field, Rectangle)
        _draw_path(a, path, LineCollection)
    # Zoomed view around the episode.
    xs = np.concatenate([path.x, path.ball_x])
    ys = np.concatenate([path.y, path.ball_y])
    pad = 0.8
    cx, cy = (xs.min() + xs.max()) / 2, (ys.min() + ys.max()) / 2
    half = max(xs.max() - xs.min(), ys.max() - ys.min()) / 2 + pad
    ax.set_xlim(cx - half, cx + half)
    ax.set_ylim(cy - half, cy + half)
    # Heading ticks (zoomed view) every `tick_every_s`.
    step = max(1, int(round(tick_every_s / 0.02)))
    idx = np.arange(0, len(path.x), step)
    tick = 0.1 * half
    ax.quiver(path.x[idx], path.y[idx], np.cos(path.heading[idx]) * tick, np.sin(path.heading[idx]) * tick,
              angles="xy", scale_units="xy", scale=1, width=0.004, headwidth=3.5, color="#333333", alpha=0.8,
              zorder=4)
    # Where the skill changes: a dot in the new skill's colour (turns in place show up here).
    change = np.flatnonzero(np.diff(path.skill)) + 1
    ax.scatter(path.x[change], path.y[change], s=28, c=[SKILL_COLOURS[int(k)] for k in path.skill[change]],
               edgecolors="black", linewidths=0.5, zorder=5)
    target = goal.target((float(path.ball_x[-1]), float(path.ball_y[-1])), field)
    for a in (ax_full, ax):
        a.plot(path.ball_x[-1], path.ball_y[-1], "o", color="white", mec="black", ms=8, zorder=6)
        a.plot(*target, "x", color="#e0218a", ms=10, mew=2.5, zorder=6)
        a.plot(path.x[0], path.y[0], "s", color="black", ms=6, zorder=6)
    handles = [Line2D([], [], color=c, lw=3, label=f"{i} {n}") for i, (n, c) in
               enumerate(zip(SKILL_NAMES, SKILL_COLOURS, strict=True))]
    handles += [Line2D([], [], marker="s", ls="", color="black", label="robot start"),
                Line2D([], [], marker="o", ls="", color="white", mec="black", label="ball (last seen)"),
                Line2D([], [], marker="x", ls="", color="#e0218a", mew=2.5, label="target behind ball"),
                Line2D([], [], marker=r"$\rightarrow$", ls="", color="#333333", label="heading (every 2 s)")]
    ax.legend(handles=handles, loc="center left", bbox_to_anchor=(1.02, 0.5), fontsize=8)
    ax.set_title(f"episode {path.episode}: {path.time_s[-1] - path.time_s[0] + 0.02:.1f} s, "
                 f"{int(np.count_nonzero(np.diff(path.skill)))} skill changes", fontsize=10)
    ax_full.set_title(title or f"field {field.name} ({field.length:g} x {field.width:g} m)", fontsize=10)
    fig.tight_layout()
    output = Path(output)
    if not output.parent.is_dir():
        raise SoccerdecideError(f"{output}: cannot write: folder '{output.parent}' does not exist")
    try:
        with atomic_write_path(output) as tmp:
            fig.savefig(tmp, format="png", dpi=110)
    except OSError as exc:
        raise SoccerdecideError(f"{output}: cannot write ({exc.strerror})") from None
    finally:
        plt.close(fig)
    return output


def _draw_field(ax, field: Field, Rectangle) -> None:
    hl, hw = field.half_length, field.half_width
    b = field.border
    ax.add_patch(Rectangle((-hl - b, -hw - b), field.length + 2 * b, field.width + 2 * b, color="#e3f1e3", zorder=0))
    ax.add_patch(Rectangle((-hl, -hw), field.length, field.width, fill=False, ec=_LINE, lw=1.5, zorder=1))
    ax.plot([0, 0], [-hw, hw], color=_LINE, lw=1, zorder=1)
    t = np.linspace(0, 2 * math.pi, 100)
    r = min(2.0, field.width / 10)
    ax.plot(r * np.cos(t), r * np.sin(t), color=_LINE, lw=1, zorder=1)
    g = field.goal_width / 2
    for sx, colour in ((hl, "#d4a000"), (-hl, "#5a8fd0")):
        ax.plot([sx, sx + math.copysign(0.6, sx)], [g, g], color=colour, lw=2, zorder=2)
        ax.plot([sx, sx + math.copysign(0.6, sx)], [-g, -g], color=colour, lw=2, zorder=2)
        ax.plot([sx + math.copysign(0.6, sx)] * 2, [-g, g], color=colour, lw=2, zorder=2)
    ax.set_xlim(-hl - b, hl + b)
    ax.set_ylim(-hw - b, hw + b)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m), opponent goal at +x")
    ax.set_ylabel("y (m)")


def _draw_path(ax, path: EpisodePath, LineCollection) -> None:
    if len(path.x) < 2:
        return
    pts = np.column_stack([path.x, path.y])
    segs = np.stack([pts[:-1], pts[1:]], axis=1)
    colours = [SKILL_COLOURS[int(k)] for k in path.skill[:-1]]
    ax.add_collection(LineCollection(segs, colors=colours, linewidths=2.2, zorder=3))
