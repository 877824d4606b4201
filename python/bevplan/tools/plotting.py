"""Figures in the style of the paper's Figs. 2-3: the potential field and paths over it."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only; no display is assumed
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure
from matplotlib.transforms import Affine2D
from numpy.typing import NDArray

from ..config import PlannerConfig, VehicleConfig
from ..maps import GridMap
from ..planner import Planner
from ..result import Plan
from ..scenarios import Scenario

PROFILE_COLOURS = {"astar": "tab:red", "paper": "tab:green", "kinematic": "tab:blue"}
PROFILE_LABELS = {
    "astar": "Baseline A* (raw)",
    "paper": "Ours: paper (smoothed)",
    "kinematic": "Kinematic (smoothed)",
}


@dataclasses.dataclass(frozen=True)
class Panel:
    """One scenario's picture: map, field, plans, start and goal (grid frame)."""

    title: str
    grid: NDArray[np.bool_]
    potential: NDArray[np.float32]
    plans: Mapping[str, object]  # Plan, or the error of a refused query
    start: tuple[int, int]
    goal: tuple[int, int]
    vehicle: VehicleConfig | None = None

    @classmethod
    def of(
        cls,
        title: str,
        scenario: Scenario,
        plans: Mapping[str, object],
        vehicle: VehicleConfig | None = None,
    ) -> Panel:
        potential = Planner(scenario.grid, PlannerConfig(resolution=scenario.resolution)).potential
        return cls(
            title,
            scenario.grid,
            potential,
            plans,
            scenario.start,
            scenario.goal,
            vehicle or VehicleConfig(),
        )


def _extent(shape: tuple[int, ...], resolution: float) -> tuple[float, float, float, float]:
    # Cell centres at col * r, row * r; row 0 at the top as in the image.
    half = resolution / 2
    return (-half, shape[1] * resolution - half, shape[0] * resolution - half, -half)


def _save(fig: Figure, path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if fig.get_layout_engine() is None:
        fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def draw_obstacles(ax: Axes, grid: NDArray[np.bool_], resolution: float) -> None:
    ax.imshow(
        np.ma.masked_where(~grid, grid),
        cmap=ListedColormap(["black"]),
        extent=_extent(grid.shape, resolution),
        interpolation="nearest",
    )


def draw_field(
    ax: Axes,
    grid: NDArray[np.bool_],
    potential: NDArray[np.float32],
    resolution: float,
    colorbar: bool = True,
) -> None:
    """The potential field as a heat map with the obstacles in black."""
    image = ax.imshow(
        np.ma.masked_where(grid, potential),
        cmap="viridis_r",
        extent=_extent(grid.shape, resolution),
        interpolation="nearest",
    )
    draw_obstacles(ax, grid, resolution)
    if colorbar:
        ax.figure.colorbar(image, ax=ax, shrink=0.7, label="potential α/(d·r + ε)")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


def body_outline(pose: Sequence[float], vehicle: VehicleConfig) -> NDArray[np.float64]:
    """Corners (closed, 5 x 2) of the truck's body at a reference-point pose."""
    return vehicle.body().corners(pose)


def draw_footprints(
    ax: Axes, plan: Plan, vehicle: VehicleConfig, colour: str | None, every: float = 8.0
) -> None:
    """The truck's outline about every ``every`` metres along the trajectory, and at the end."""
    traj = plan.trajectory
    if traj is None or len(traj) == 0:
        return
    marks = np.searchsorted(traj.s, np.arange(0.0, traj.s[-1], every))
    for i in [*marks.tolist(), len(traj) - 1]:
        outline = body_outline((traj.x[i], traj.y[i], traj.yaw[i]), vehicle)
        ax.plot(outline[:, 0], outline[:, 1], color=colour, lw=0.8, alpha=0.8)


def mark_ends(ax: Axes, start: tuple[float, float], goal: tuple[float, float]) -> None:
    """The start as a white circle and the goal as a gold star, both in the legend."""
    ax.plot(*start, "o", color="white", mec="black", ms=9, label="start")
    ax.plot(*goal, "*", color="gold", mec="black", ms=14, label="goal")


def draw_plans(
    ax: Axes,
    plans: Mapping[str, object],
    start: Sequence[int],
    goal: Sequence[int],
    resolution: float,
    vehicle: VehicleConfig | None = None,
) -> None:
    """Each plan in its own colour (the baseline as its raw path, others smoothed); the truck's
    footprint along the kinematic one."""
    for name, plan in plans.items():
        if not isinstance(plan, Plan) or not plan.ok or plan.trajectory is None:
            continue
        xy = plan.points if name == "astar" else plan.trajectory.points
        colour = PROFILE_COLOURS.get(name)
        ax.plot(xy[:, 0], xy[:, 1], color=colour, lw=2.0, label=PROFILE_LABELS.get(name, name))
        if name == "kinematic" and vehicle is not None:
            draw_footprints(ax, plan, vehicle, colour)
    mark_ends(
        ax,
        (start[1] * resolution, start[0] * resolution),
        (goal[1] * resolution, goal[0] * resolution),
    )
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.25), ncol=3, fontsize=8, framealpha=0.9)


def _free_box(
    grid: NDArray[np.bool_], resolution: float, pad: float = 3.0
) -> tuple[float, float, float, float]:
    """(x0, x1, y0, y1) of the free cells, padded by ``pad`` metres and clipped to the map."""
    rows, cols = np.nonzero(~grid)
    if len(rows) == 0:
        return (0.0, grid.shape[1] * resolution, 0.0, grid.shape[0] * resolution)
    return (
        max(cols.min() * resolution - pad, -resolution / 2),
        min(cols.max() * resolution + pad, grid.shape[1] * resolution),
        max(rows.min() * resolution - pad, -resolution / 2),
        min(rows.max() * resolution + pad, grid.shape[0] * resolution),
    )


def comparison_figure(panels: Sequence[Panel], resolution: float, path: str | Path) -> Path:
    """One panel per scenario: field, obstacles, every plan, start and goal, zoomed to the
    road. Saved as PNG."""
    boxes = [_free_box(p.grid, resolution) for p in panels]
    aspect = max((y1 - y0) / (x1 - x0) for x0, x1, y0, y1 in boxes)
    height = float(np.clip(6.5 * aspect, 2.5, 6.5)) + 1.8
    fig, axes = plt.subplots(1, len(panels), figsize=(7.5 * len(panels), height), squeeze=False)
    for ax, panel in zip(axes[0], panels):
        draw_field(ax, panel.grid, panel.potential, resolution)
        draw_plans(ax, panel.plans, panel.start, panel.goal, resolution, panel.vehicle)
        x0, x1, y0, y1 = _free_box(panel.grid, resolution)
        ax.set_xlim(x0, x1)
        ax.set_ylim(y1, y0)  # row 0 at the top, as in the image
        ax.set_title(panel.title)
    return _save(fig, path)


def field_figure(panel: Panel, resolution: float, path: str | Path) -> Path:
    """The paper's Fig. 2: (a) the drivable area, (b) the safety potential field."""
    fig, (left, right) = plt.subplots(1, 2, figsize=(13, 6))
    left.imshow(
        ~panel.grid,
        cmap="gray",
        extent=_extent(panel.grid.shape, resolution),
        interpolation="nearest",
    )
    left.set_title("(a) Drivable area (white) and obstacles (black)")
    left.set_xlabel("x (m)")
    left.set_ylabel("y (m)")
    draw_field(right, panel.grid, panel.potential, resolution)
    right.set_title("(b) Safety potential field")
    return _save(fig, path)


def map_and_profile_axes(width: float) -> tuple[Figure, Axes, tuple[Axes, Axes, Axes]]:
    """A figure with the map on the left and speed, curvature and steering over time stacked
    on the right."""
    fig = plt.figure(figsize=(width + 6, 8), layout="constrained")
    grid = fig.add_gridspec(3, 2, width_ratios=(width, 6))
    speed = fig.add_subplot(grid[0, 1])
    curvature = fig.add_subplot(grid[1, 1], sharex=speed)
    steering = fig.add_subplot(grid[2, 1], sharex=speed)
    return fig, fig.add_subplot(grid[:, 0]), (speed, curvature, steering)


def draw_profile(
    axes: tuple[Axes, Axes, Axes], label: str, plan: Plan, vehicle: VehicleConfig
) -> None:
    """Speed (signed: negative in reverse), curvature and steering angle over time, with the
    vehicle's limits dashed."""
    traj = plan.trajectory
    if traj is None or traj.t is None or traj.v is None or traj.steering is None:
        return
    speed, curvature, steering = axes
    lines = speed.plot(
        traj.t, traj.v * traj.direction, lw=1.5, label=f"{label}: {traj.t[-1]:.0f} s"
    )
    colour = lines[0].get_color()
    curvature.plot(traj.t, traj.curvature, lw=1.2, color=colour)
    steering.plot(traj.t, np.degrees(traj.steering), lw=1.2, color=colour)
    for ax, limit in (
        (speed, (vehicle.max_speed, -vehicle.max_reverse_speed)),
        (curvature, (vehicle.max_curvature, -vehicle.max_curvature)),
        (steering, (vehicle.max_steer_deg, -vehicle.max_steer_deg)),
    ):
        for value in limit:
            ax.axhline(value, color="grey", lw=0.8, ls="--")
    speed.set_ylabel("speed (m/s)")
    curvature.set_ylabel("curvature (1/m)")
    steering.set_ylabel("steering (deg)")
    steering.set_xlabel("time (s)")
    speed.legend(loc="upper right", fontsize=8)
    speed.set_title("Speed profile (the vehicle's limits dashed)")


def map_figure(grid_map: GridMap, plan: Plan, path: str | Path, vehicle: VehicleConfig) -> Path:
    """A loaded map in its own frame (origin pose applied) with the planned trajectory, and its
    speed, curvature and steering over time beside it."""
    fig, ax, profile_axes = map_and_profile_axes(8)
    draw_profile(profile_axes, plan.profile, plan, vehicle)
    rows, cols = grid_map.shape
    r = grid_map.resolution
    shade = np.where(grid_map.occupancy, 0.0, 1.0)
    if grid_map.unknown is not None:
        shade = np.where(grid_map.unknown, 0.6, shade)
    ox, oy, yaw = grid_map.origin
    to_map = Affine2D().rotate(yaw).translate(ox, oy) + ax.transData
    ax.imshow(
        shade,
        cmap="gray",
        vmin=0,
        vmax=1,
        extent=(0, cols * r, 0, rows * r),
        interpolation="nearest",
        transform=to_map,
    )
    corners = np.array(
        [
            grid_map.to_world(rr, cc)
            for rr, cc in [
                (-0.5, -0.5),
                (-0.5, cols - 0.5),
                (rows - 0.5, -0.5),
                (rows - 0.5, cols - 0.5),
            ]
        ]
    )
    ax.set_xlim(corners[:, 0].min(), corners[:, 0].max())
    ax.set_ylim(corners[:, 1].min(), corners[:, 1].max())
    if plan.trajectory is not None:
        colour = PROFILE_COLOURS.get(plan.profile, "tab:green")
        ax.plot(
            plan.trajectory.x,
            plan.trajectory.y,
            color=colour,
            lw=2,
            label=PROFILE_LABELS.get(plan.profile, plan.profile),
        )
        traj = plan.trajectory
        mark_ends(ax, (traj.x[0], traj.y[0]), (traj.x[-1], traj.y[-1]))
        ax.legend(loc="best", fontsize=8)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m, map frame)")
    ax.set_ylabel("y (m, map frame)")
    ax.set_title(
        f"{grid_map.source.name if grid_map.source else 'map'}: obstacles black, unknown grey"
    )
    return _save(fig, path)


def manoeuvre_figure(
    grid: NDArray[np.bool_],
    resolution: float,
    plans: Mapping[str, Plan],
    vehicle: VehicleConfig,
    path: str | Path,
    title: str,
) -> Path:
    """Spotting manoeuvres: each plan with the truck's outline every 3 m (forward blue, reverse
    orange), its cusps marked, and the goal's outline in bold; beside the map, each plan's
    speed, curvature and steering over time."""
    fig, ax, profile_axes = map_and_profile_axes(9)
    for name, plan in plans.items():
        draw_profile(profile_axes, name, plan, vehicle)
    ax.imshow(~grid, cmap="gray", extent=_extent(grid.shape, resolution), interpolation="nearest")
    for name, plan in plans.items():
        traj = plan.trajectory
        if traj is None or len(traj) == 0:
            continue
        ax.plot(
            traj.x,
            traj.y,
            lw=2,
            label=f"{name} ({plan.trajectory_source}, "
            f"{traj.cusps} cusp{'s' if traj.cusps != 1 else ''})",
        )
        for i in np.searchsorted(traj.s, np.arange(0.0, traj.s[-1], 3.0)):
            outline = body_outline((traj.x[i], traj.y[i], traj.yaw[i]), vehicle)
            ax.plot(
                outline[:, 0],
                outline[:, 1],
                lw=0.6,
                alpha=0.7,
                color="tab:blue" if traj.direction[i] > 0 else "tab:orange",
            )
        cusps = np.flatnonzero(np.diff(traj.direction) != 0) + 1
        ax.plot(traj.x[cusps], traj.y[cusps], "X", color="red", ms=11, mec="black")
        end = body_outline((traj.x[-1], traj.y[-1], traj.yaw[-1]), vehicle)
        ax.plot(end[:, 0], end[:, 1], color="black", lw=2)
        ax.plot(traj.x[0], traj.y[0], "o", color="white", mec="black", ms=9)
    ax.plot([], [], "X", color="red", mec="black", label="cusp (change of gear)")
    ax.plot([], [], color="tab:blue", lw=0.8, label="body, forward")
    ax.plot([], [], color="tab:orange", lw=0.8, label="body, reverse")
    ax.set_xlim(-resolution / 2, grid.shape[1] * resolution)
    ax.set_ylim(grid.shape[0] * resolution, -resolution / 2)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title)
    ax.legend(loc="lower left", fontsize=8, framealpha=0.9)
    return _save(fig, path)
