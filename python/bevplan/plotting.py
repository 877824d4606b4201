"""Figures in the style of the paper's Figs. 2-3: the potential field and paths over it."""

from __future__ import annotations

from pathlib import Path
from typing import Mapping, Sequence

import matplotlib

matplotlib.use("Agg")  # files only; no display is assumed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402
from numpy.typing import NDArray  # noqa: E402

from .planner import Plan  # noqa: E402

PROFILE_COLOURS = {"astar": "tab:red", "paper": "tab:green", "kinematic": "tab:blue"}
PROFILE_LABELS = {"astar": "Baseline A*", "paper": "Ours (paper, smoothed)",
                  "kinematic": "Kinematic"}


def _extent(shape: tuple[int, ...], resolution: float) -> tuple[float, float, float, float]:
    # Cell centres at col * r, row * r; row 0 at the top as in the image.
    half = resolution / 2
    return (-half, shape[1] * resolution - half, shape[0] * resolution - half, -half)


def draw_field(ax: Axes, grid: NDArray[np.bool_], potential: NDArray[np.float32],
               resolution: float, colorbar: bool = True) -> None:
    """The potential field as a heat map with the obstacles in black."""
    extent = _extent(grid.shape, resolution)
    field = np.ma.masked_where(grid, potential)
    image = ax.imshow(field, cmap="viridis_r", extent=extent, interpolation="nearest")
    ax.imshow(np.ma.masked_where(~grid, grid), cmap=ListedColormap(["black"]), extent=extent,
              interpolation="nearest")
    if colorbar:
        ax.figure.colorbar(image, ax=ax, shrink=0.8, label="safety potential alpha/(d r + eps)")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


def draw_plans(ax: Axes, plans: Mapping[str, Plan], start: Sequence[int], goal: Sequence[int],
               resolution: float) -> None:
    """Each plan in its own colour (the baseline as its raw path, others smoothed)."""
    for name, plan in plans.items():
        if not plan.ok or plan.trajectory is None:
            continue
        colour = PROFILE_COLOURS.get(name, None)
        if name == "astar":
            ax.plot(plan.points[:, 0], plan.points[:, 1], color=colour, lw=1.8,
                    label=PROFILE_LABELS.get(name, name))
        else:
            ax.plot(plan.trajectory.x, plan.trajectory.y, color=colour, lw=2.2,
                    label=PROFILE_LABELS.get(name, name))
    ax.plot(start[1] * resolution, start[0] * resolution, "o", color="white", mec="black", ms=9,
            label="start")
    ax.plot(goal[1] * resolution, goal[0] * resolution, "*", color="gold", mec="black", ms=14,
            label="goal")
    ax.legend(loc="lower right", fontsize=8, framealpha=0.9)


def comparison_figure(panels: Sequence[tuple[str, NDArray[np.bool_], NDArray[np.float32],
                                               Mapping[str, Plan], Sequence[int], Sequence[int]]],
                      resolution: float, path: str | Path) -> Path:
    """One panel per scenario: field, obstacles, every plan, start and goal. Saved as PNG."""
    fig, axes = plt.subplots(1, len(panels), figsize=(6.5 * len(panels), 6), squeeze=False)
    for ax, (title, grid, potential, plans, start, goal) in zip(axes[0], panels):
        draw_field(ax, grid, potential, resolution)
        draw_plans(ax, plans, start, goal, resolution)
        ax.set_title(title)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
