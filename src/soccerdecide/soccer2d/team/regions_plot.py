"""Draw the 11 playing regions (`regions.region_of`) as a PNG, for the docs."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from soccerdecide.atomicio import atomic_write_path
from soccerdecide.soccer2d.team.regions import HALF_LENGTH, HALF_WIDTH, REGION_NAMES, region_of


def draw_regions(path: str | Path) -> Path:
    """Colour every point of the pitch by its region, label the regions, write `path` (PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    xs = np.linspace(-HALF_LENGTH, HALF_LENGTH, 421)
    ys = np.linspace(-HALF_WIDTH, HALF_WIDTH, 273)
    grid = np.array([[region_of(x, y) for x in xs] for y in ys])
    fig, ax = plt.subplots(figsize=(10.5, 7.2), dpi=100)
    ax.imshow(grid, extent=(-HALF_LENGTH, HALF_LENGTH, HALF_WIDTH, -HALF_WIDTH), cmap="tab20", vmin=1, vmax=20,
              interpolation="nearest", alpha=0.55)
    for r in range(1, 12):
        yy, xx = np.nonzero(grid == r)
        cx, cy = xs[xx].mean(), ys[yy].mean()
        if r in (10, 11):
            cy = 0.0
        label = REGION_NAMES[r].replace(" penalty area", "\npenalty area")
        ax.text(cx, cy, f"{r}\n{label}", ha="center", va="center", fontsize=9, weight="bold")
    ax.plot([0, 0], [-HALF_WIDTH, HALF_WIDTH], color="white", lw=1)
    ax.add_patch(plt.Circle((0, 0), 9.15, fill=False, color="white", lw=1))
    for gx in (-HALF_LENGTH, HALF_LENGTH):
        ax.plot([gx, gx], [-7.01, 7.01], color="black", lw=5)
    ax.annotate("attack (+x)", xy=(30, HALF_WIDTH + 2.5), xytext=(10, HALF_WIDTH + 2.5),
                arrowprops={"arrowstyle": "->"}, va="center", annotation_clip=False)
    ax.set_xlim(-HALF_LENGTH - 1, HALF_LENGTH + 1)
    ax.set_ylim(HALF_WIDTH + 4, -HALF_WIDTH - 1)  # y grows downward, as on the monitor
    ax.set_xlabel("x (m), own frame: our goal at x = -52.5")
    ax.set_ylabel("y (m), down = right wing when attacking")
    ax.set_title("The 11 playing regions of seed B (team's own frame)")
    fig.tight_layout()
    path = Path(path)
    with atomic_write_path(path) as tmp:
        fig.savefig(tmp, format="png")
    plt.close(fig)
    return path
