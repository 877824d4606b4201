"""Pictures of a closed-loop run: the truth, the truck's path and body, the plans it was given;
a still (PNG) and an animation (GIF, written by matplotlib's Pillow writer)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only; no display is assumed
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import FuncAnimation, PillowWriter
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from .._core import RollingEvent
from ..sim.closed_loop import RunResult

EVENT_COLOURS = {
    RollingEvent.REPLANNED: "tab:orange",
    RollingEvent.STOPPING: "tab:red",
    RollingEvent.ARRIVED: "tab:green",
}


def _outline(result: RunResult, pose: np.ndarray) -> np.ndarray:
    """The truck's body at a pose, closed: 5 x 2 corners."""
    return result.scenario.vehicle.body().corners(tuple(float(v) for v in pose))


def _base(result: RunResult) -> tuple[Figure, Axes]:
    scenario = result.scenario
    r = scenario.config.resolution
    truth = scenario.truth(float(result.times[-1]))
    rows, cols = truth.shape
    fig, ax = plt.subplots(figsize=(7, 7))
    ax.imshow(truth, cmap="Greys", origin="upper", extent=(0, cols * r, rows * r, 0))
    surprises = truth & ~scenario.prior
    if surprises.any():
        ax.contour(
            np.arange(cols) * r,
            np.arange(rows) * r,
            surprises,
            levels=[0.5],
            colors="tab:red",
            linewidths=0.8,
        )
    ax.plot(*scenario.goal.pose[:2], "g*", ms=12)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    return fig, ax


def run_figure(result: RunResult, path: str | Path) -> Path:
    """The whole run: the truck's path, its body every few seconds, the replans marked."""
    fig, ax = _base(result)
    ax.plot(result.poses[:, 0], result.poses[:, 1], color="tab:blue", lw=1.2, label="driven")
    for k in range(0, len(result.poses), 150):
        ax.plot(*_outline(result, result.poses[k]).T, color="tab:blue", lw=0.8)
    for t, step in result.steps:
        if step.event in EVENT_COLOURS:
            k = int(np.searchsorted(result.times, t))
            ax.plot(
                *result.poses[min(k, len(result.poses) - 1), :2],
                "o",
                ms=4,
                color=EVENT_COLOURS[step.event],
            )
    ax.set_title(result.metrics.summary()[:90], fontsize=8)
    out = Path(path)
    fig.savefig(out, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return out


def run_animation(result: RunResult, path: str | Path, frames: int = 40) -> Path:
    """The run in ``frames`` frames: the truck, and the trajectory it was driving then."""
    fig, ax = _base(result)
    (driven,) = ax.plot([], [], color="tab:blue", lw=1.2)
    (planned,) = ax.plot([], [], color="tab:orange", lw=1.0, ls="--")
    body = ax.plot([], [], color="tab:blue", lw=0.8)[0]
    times = np.linspace(0.0, float(result.times[-1]), frames)

    def draw(i: int) -> list[Artist]:
        k = min(int(np.searchsorted(result.times, times[i])), len(result.poses) - 1)
        driven.set_data(result.poses[: k + 1, 0], result.poses[: k + 1, 1])
        body.set_data(*_outline(result, result.poses[k]).T)
        current = [
            st.trajectory for t, st in result.steps if t <= times[i] and st.trajectory is not None
        ]
        if current:
            planned.set_data(current[-1].x, current[-1].y)
        return [driven, planned, body]

    animation = FuncAnimation(fig, draw, frames=frames, blit=False)
    out = Path(path)
    animation.save(out, writer=PillowWriter(fps=8))
    plt.close(fig)
    return out
