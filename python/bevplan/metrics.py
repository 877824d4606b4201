"""Path quality measures of the paper's Table 2: length, clearance, heading changes, curvature."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from .angles import wrap
from .trajectory import Trajectory


@dataclasses.dataclass(frozen=True)
class PathMetrics:
    """Measures of one plan. ``path_*`` describe the discrete search path, the rest the smoothed
    trajectory (the two coincide for a profile without smoothing)."""

    length: float
    min_clearance: float
    max_curvature: float
    path_length: float
    path_min_clearance: float
    max_heading_change_deg: float
    heading_changes: int
    min_footprint_clearance: float
    footprint_collisions: int
    curvature_limit: float
    max_curvature_rate: float
    cusps: int
    execution_time: float = math.nan  # s, under the vehicle's limits
    stops: int = 0  # stops inside the trajectory
    execution_cost: float = math.nan  # execution_time + stop_penalty x stops (s)

    def to_dict(self) -> dict[str, float | int]:
        return dataclasses.asdict(self)


def path_length(points: NDArray[np.float64]) -> float:
    """Sum of segment lengths (m)."""
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    return float(np.hypot(*np.diff(pts, axis=0).T).sum()) if len(pts) > 1 else 0.0


def heading_changes(cells: NDArray[np.integer]) -> tuple[float, int]:
    """Largest heading change between consecutive steps (deg) and how many steps turn."""
    cells = np.asarray(cells).reshape(-1, 2)
    if len(cells) < 3:
        return 0.0, 0
    steps = np.diff(cells, axis=0).astype(np.float64)
    heading = np.arctan2(steps[:, 0], steps[:, 1])
    change = np.abs(wrap(np.diff(heading)))
    change_deg = np.degrees(change)
    return float(change_deg.max()), int(np.count_nonzero(change_deg > 1e-6))


def max_curvature(trajectory: Trajectory) -> float:
    """Largest |curvature| (1/m) along the trajectory."""
    return float(np.abs(trajectory.curvature).max()) if len(trajectory) else 0.0


def max_curvature_rate(trajectory: Trajectory) -> float:
    """Largest |d curvature / ds| (1/m^2) between samples of the same direction."""
    if len(trajectory) < 2:
        return 0.0
    ds = np.diff(trajectory.s)
    same = (np.diff(trajectory.direction) == 0) & (ds > 1e-9)
    if not same.any():
        return 0.0
    return float(np.max(np.abs(np.diff(trajectory.curvature))[same] / ds[same]))


def evaluate(
    cells: NDArray[np.integer],
    points: NDArray[np.float64],
    trajectory: Trajectory,
    clearance_along: Callable[[NDArray[np.float64]], float],
    footprint_min_clearance: Callable[[NDArray[np.float64]], float],
    footprint_collides: Callable[[NDArray[np.float64]], NDArray[np.bool_]],
    curvature_limit: float,
    poses: NDArray[np.float64] | None = None,
    curvatures: NDArray[np.float64] | None = None,
    stop_penalty: float = 10.0,
) -> PathMetrics:
    """All measures of a plan. The clearances are ``clearance_along`` a polyline (the
    planner's min_clearance_along: the distance field interpolated between cell centres); the
    footprint ones are of the configured vehicle driven along the trajectory (for the grid
    profiles they show whether a truck could follow it). With the raw kinematic ``poses`` and
    their ``curvatures``, heading changes are those of the poses and the count is of steering
    changes."""
    if poses is not None and curvatures is not None and len(poses) > 1:
        turns = np.degrees(np.abs(wrap(np.diff(poses[:, 2]))))
        max_change = float(turns.max())
        n_changes = int(np.count_nonzero(np.abs(np.diff(curvatures)) > 1e-9))
    else:
        max_change, n_changes = heading_changes(cells)
    poses = trajectory.poses
    collisions = int(footprint_collides(poses).sum()) if len(poses) else 0
    body = float(footprint_min_clearance(poses)) if len(poses) else math.inf
    return PathMetrics(
        length=trajectory.length,
        min_clearance=clearance_along(trajectory.points),
        max_curvature=max_curvature(trajectory),
        path_length=path_length(points),
        path_min_clearance=clearance_along(points),
        max_heading_change_deg=max_change,
        heading_changes=n_changes,
        min_footprint_clearance=0.0 if collisions else body,
        footprint_collisions=collisions,
        curvature_limit=curvature_limit,
        max_curvature_rate=max_curvature_rate(trajectory),
        cusps=trajectory.cusps,
        execution_time=trajectory.execution_time,
        stops=trajectory.stops,
        execution_cost=trajectory.execution_time + stop_penalty * trajectory.stops,
    )
