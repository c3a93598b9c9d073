"""The experiment's PNGs: trajectory overlays, metric distributions, confusion matrices, learning curve.

All drawn with matplotlib's Agg backend and written atomically.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from soccerdecide.atomicio import atomic_write_path
from soccerdecide.humanoid.trials import TrialResult

COLOURS = {"frbcs_engine": "#d62728", "frbcs_engine_per_cycle": "#f4a6a6", "c45_engine": "#ff7f0e",
           "c45_engine_per_cycle": "#ffcc99", "mlp_engine": "#9467bd", "mlp_engine_per_cycle": "#cdb5e6",
           "frbcs_engine_ego": "#8c564b", "frbcs_engine_ego_per_cycle": "#c9a79f", "frbcs_engine_skill": "#e377c2",
           "frbcs_engine_skill_per_cycle": "#f3c1e3", "frbcs_engine_rows": "#bcbd22", "frbcs_engine_rows_ego": "#6b8e23", "expert": "#1f77b4", "footballer": "#2ca02c",
           "regular": "#17becf", "naive": "#7f7f7f"}
#: Controllers always drawn on the trajectory plot (all of them would hide each other); `drawn_controllers`
#: adds the operator the engines learned from and every engine that meets the goal.
TRAJECTORY_CONTROLLERS = ("frbcs_engine", "frbcs_engine_per_cycle", "frbcs_engine_rows", "mlp_engine", "c45_engine",
                          "expert", "naive")


def drawn_controllers(results: dict[str, Any]) -> list[str]:
    """The controllers of `results` drawn on the trajectory plot, in the report's order.

    The fixed set, the operator the engines learned from, and every engine whose goal is met (the
    configuration a reader looks for first must not be missing from the picture).
    """
    met = {name for name, g in (results.get("goal") or {}).items() if g.get("met")}
    keep = set(TRAJECTORY_CONTROLLERS) | met | {results.get("learned_from")}
    return [c["name"] for c in results["controllers"] if c["name"] in keep]


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: Path) -> Path:
    plt = _plt()
    with atomic_write_path(path) as tmp:
        fig.savefig(tmp, format="png", dpi=100)
    plt.close(fig)
    return path


def plot_trajectories(path: Path, trials: dict[str, list[TrialResult]], labels: dict[str, str],
                      goal_xy: tuple[float, float], behind: float) -> Path:
    """The first placements (those with kept trajectories), every controller's path overlaid."""
    plt = _plt()
    kept = sorted({r.trial for rs in trials.values() for r in rs if r.trajectory is not None})
    n = max(1, len(kept))
    cols = min(2, n)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(6.2 * cols, 5.2 * rows), squeeze=False)
    for ax, idx in zip(axes.ravel(), kept, strict=False):
        xs, ys = [], []
        for name, rs in trials.items():
            r = rs[idx]
            tr = r.trajectory
            if tr is None:
                continue
            ax.plot(tr.pose[:, 0], tr.pose[:, 1], color=COLOURS.get(name, "black"), lw=1.4,
                    label=f"{labels.get(name, name)} ({r.metrics.end_time:.0f} s{'' if r.metrics.success else ', failed'})")
            ax.plot(tr.ball[-1, 0], tr.ball[-1, 1], "o", color=COLOURS.get(name, "black"), ms=4, alpha=0.6)
            xs += [tr.pose[:, 0].min(), tr.pose[:, 0].max()]
            ys += [tr.pose[:, 1].min(), tr.pose[:, 1].max()]
        r0 = next(iter(trials.values()))[idx]
        (bx, by), (rx, ry, rth) = r0.placement.ball, r0.placement.robot
        ax.plot(bx, by, "o", color="white", mec="black", ms=9, zorder=5, label="ball (start)")
        ax.plot(rx, ry, "s", color="black", ms=7, zorder=5, label="robot (start)")
        ax.annotate("", xy=(rx + 0.6 * math.cos(rth), ry + 0.6 * math.sin(rth)), xytext=(rx, ry),
                    arrowprops={"arrowstyle": "->", "color": "black"})
        dx, dy = bx - goal_xy[0], by - goal_xy[1]
        d = math.hypot(dx, dy) or 1.0
        ax.plot(bx + behind * dx / d, by + behind * dy / d, "x", color="gold", mew=2.5, ms=10, zorder=6,
                label="target behind ball")
        ax.plot([bx + behind * dx / d, bx - 1.5 * dx / d], [by + behind * dy / d, by - 1.5 * dy / d], ":",
                color="goldenrod", lw=1.5, zorder=4, label="line to the opponent goal")
        xs += [bx, rx]
        ys += [by, ry]
        cx, cy = (min(xs) + max(xs)) / 2, (min(ys) + max(ys)) / 2
        half = max(max(xs) - min(xs), max(ys) - min(ys)) / 2 + 0.8
        ax.set_xlim(cx - half, cx + half)
        ax.set_ylim(cy - half, cy + half)
        ax.set_aspect("equal")
        ax.set_facecolor("#e8f3e8")
        ax.set_title(f"placement {idx} (seed {r0.seed % 10000:04d}...)", fontsize=9)
        ax.legend(fontsize=6, loc="best")
        ax.set_xlabel("x (m), opponent goal at +x")
        ax.set_ylabel("y (m)")
    for ax in axes.ravel()[len(kept):]:
        ax.axis("off")
    fig.suptitle("True robot paths on the same placements (dots: final ball)", fontsize=11)
    fig.tight_layout()
    return _save(fig, path)


def plot_metrics(path: Path, trials: dict[str, list[TrialResult]], labels: dict[str, str]) -> Path:
    """Tables 4 and 5 as distributions: one box plot per metric, one box per controller (mean = dot).

    Boxes lie horizontally with the controllers' labels once, on the left, wrapped: the labels of the
    extensions are long, and rotated tick labels under five panels squeeze the boxes flat.
    """
    import textwrap

    plt = _plt()
    metrics = [("time_total", "time total (s)"), ("angle", "angle at the ball (deg)"), ("time_dis", "time dis (s)"),
               ("action_changes", "action changes"), ("falls", "falls")]
    names = list(trials)
    height = 1.4 + 0.42 * len(names)
    fig, axes = plt.subplots(1, len(metrics), figsize=(3.0 * len(metrics) + 3.0, height), sharey=True,
                             layout="constrained")
    pos = np.arange(len(names), 0, -1)  # first controller on top
    for ax, (m, title) in zip(axes, metrics, strict=True):
        data = []
        for n in names:
            v = np.array([getattr(r.metrics, m) for r in trials[n]], dtype=np.float64)
            data.append(v[np.isfinite(v)])
        bp = ax.boxplot([d if d.size else [np.nan] for d in data], positions=pos, widths=0.6, patch_artist=True,
                        orientation="horizontal", showfliers=True, flierprops={"markersize": 2})
        for patch, n in zip(bp["boxes"], names, strict=True):
            patch.set_facecolor(COLOURS.get(n, "white"))
            patch.set_alpha(0.55)
        ax.plot([d.mean() if d.size else np.nan for d in data], pos, "o", color="black", ms=4)
        ax.set_title(title, fontsize=9)
        ax.tick_params(axis="x", labelsize=7)
        ax.grid(axis="x", alpha=0.3)
    axes[0].set_yticks(pos, [textwrap.fill(labels.get(n, n).replace(" (simulated)", "*"), 34) for n in names],
                       fontsize=7)
    fig.suptitle("Per-trial metrics (boxes: quartiles, dots: means; * = simulated operator)", fontsize=10)
    return _save(fig, path)


def plot_confusions(path: Path, confusions: dict[str, np.ndarray], class_names: tuple[str, ...],
                    titles: dict[str, str]) -> Path:
    """Row-normalised out-of-fold confusion matrices, one panel per learner."""
    plt = _plt()
    kinds = list(confusions)
    fig, axes = plt.subplots(1, len(kinds), figsize=(4.6 * len(kinds), 4.6))
    axes = np.atleast_1d(axes)
    short = [c.replace("_WALK", "").replace("TURN_", "T_") for c in class_names]
    for ax, k in zip(axes, kinds, strict=True):
        m = np.asarray(confusions[k], dtype=np.float64)
        rows = m.sum(axis=1, keepdims=True)
        frac = np.divide(m, rows, out=np.zeros_like(m), where=rows > 0)
        ax.imshow(frac, cmap="Blues", vmin=0, vmax=1)
        for i in range(m.shape[0]):
            for j in range(m.shape[1]):
                ax.text(j, i, f"{frac[i, j]:.2f}", ha="center", va="center", fontsize=6,
                        color="white" if frac[i, j] > 0.6 else "black")
        acc = np.trace(m) / max(1.0, m.sum())
        ax.set_title(f"{titles.get(k, k)}: {100 * acc:.1f}% out of fold", fontsize=9)
        ax.set_xticks(range(len(short)), short, rotation=45, ha="right", fontsize=7)
        ax.set_yticks(range(len(short)), short, fontsize=7)
        ax.set_xlabel("predicted", fontsize=8)
        ax.set_ylabel("true (operator)", fontsize=8)
    fig.tight_layout()
    return _save(fig, path)


def plot_learning_curve(path: Path, curve: dict[str, list[dict[str, Any]]], titles: dict[str, str]) -> Path:
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    colours = {"frbcs": "#d62728", "mlp": "#9467bd", "c45": "#ff7f0e"}
    for k, pts in curve.items():
        if not pts:
            continue
        x = [p["rows_collected"] for p in pts]
        ax.plot(x, [100 * p["test_acc"] for p in pts], "o-", color=colours.get(k), label=f"{titles.get(k, k)} test")
        ax.plot(x, [100 * p["train_acc"] for p in pts], "--", color=colours.get(k), alpha=0.6,
                label=f"{titles.get(k, k)} train")
    ax.set_xscale("log")
    ax.set_xlabel("rows collected (critical rows of the first N rows; fold 0 held out)")
    ax.set_ylabel("accuracy (%)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title("Learning curve", fontsize=10)
    fig.tight_layout()
    return _save(fig, path)


def write_all(out: Path, results: dict[str, Any], trials: dict[str, list[TrialResult]],
              confusions: dict[str, np.ndarray], class_names: tuple[str, ...], cfg) -> list[Path]:
    from soccerdecide.humanoid.field import get_field
    from soccerdecide.learn.kinds import TITLES

    labels = {c["name"]: c["label"] for c in results["controllers"]}
    ordered = {c["name"]: trials[c["name"]] for c in results["controllers"]}
    drawn = {n: ordered[n] for n in drawn_controllers(results)}
    goal = get_field(cfg.field).opp_goal
    return [
        plot_trajectories(out / "trajectories.png", drawn, labels, goal, cfg.thresholds.behind_distance),
        plot_metrics(out / "metrics.png", ordered, labels),
        plot_confusions(out / "confusion.png", confusions, class_names, TITLES),
        plot_learning_curve(out / "learning_curve.png", results["learning_curve"], TITLES),
    ]
