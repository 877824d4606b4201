"""A loaded map: occupancy, optional unknown mask, resolution and the pose of its origin, with
the ROS map frame: ``origin`` is the pose of the lower-left cell, image row 0 is the top row."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from .._checks import as_real
from .._core import InvalidInputError, OccupiedError, OutOfBoundsError
from ..angles import wrap
from ..config import PlannerConfig
from ..goal import Goal
from ..planner import plan_once
from ..result import Plan
from ..trajectory import Trajectory


class MapFormatError(InvalidInputError):
    """A map file that cannot be read as its format says; the message names file and problem."""

    def __init__(self, path: str | Path, problem: str) -> None:
        super().__init__(f"{path}: {problem}")
        self.path = Path(path)
        self.problem = problem


@dataclasses.dataclass(frozen=True)
class GridMap:
    """``occupancy`` is True on obstacles (unknown cells included unless loaded as free), row 0
    the image's top row; ``unknown`` marks cells of unknown state (None where the format has no
    such notion); ``origin`` is the (x, y, yaw) pose of the lower-left cell's outer corner."""

    occupancy: NDArray[np.bool_]
    resolution: float
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0)
    unknown: NDArray[np.bool_] | None = None
    source: Path | None = None

    @property
    def shape(self) -> tuple[int, int]:
        rows, cols = self.occupancy.shape
        return int(rows), int(cols)

    # --- frames ---------------------------------------------------------------------------
    def _rotation(self) -> NDArray[np.float64]:
        c, s = math.cos(self.origin[2]), math.sin(self.origin[2])
        return np.array([[c, -s], [s, c]])

    def to_world(self, row: float, col: float) -> tuple[float, float]:
        """Map-frame (x, y) of the centre of cell (row, col)."""
        rows = self.shape[0]
        local = np.array([(col + 0.5) * self.resolution, (rows - row - 0.5) * self.resolution])
        x, y = self._rotation() @ local + np.array(self.origin[:2])
        return float(x), float(y)

    def to_cell(self, x: float, y: float) -> tuple[int, int]:
        """The (row, col) of the cell containing map-frame point (x, y); OutOfBoundsError when
        the point is outside the map."""
        local = self._rotation().T @ (
            np.array([x, y], dtype=np.float64) - np.array(self.origin[:2])
        )
        if not np.all(np.isfinite(local)):
            raise OutOfBoundsError(f"point ({x}, {y}) is not a finite position")
        col = math.floor(local[0] / self.resolution)
        row = self.shape[0] - 1 - math.floor(local[1] / self.resolution)
        if not (0 <= row < self.shape[0] and 0 <= col < self.shape[1]):
            lo = self.to_world(self.shape[0] - 1, 0)
            raise OutOfBoundsError(
                f"point ({x:.3f}, {y:.3f}) is outside the {self.shape[1]} x {self.shape[0]}-cell "
                f"map (lower-left cell centre at ({lo[0]:.3f}, {lo[1]:.3f}), "
                f"{self.resolution} m cells)"
            )
        return row, col

    def grid_to_world_points(self, points: NDArray[np.float64]) -> NDArray[np.float64]:
        """Grid-frame points (x = col * r, y = row * r) to map-frame points, N x 2."""
        pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        rows = self.shape[0]
        local = np.column_stack(
            [pts[:, 0] + 0.5 * self.resolution, (rows - 0.5) * self.resolution - pts[:, 1]]
        )
        return np.asarray(local @ self._rotation().T + np.array(self.origin[:2]), dtype=np.float64)

    # --- planning -------------------------------------------------------------------------
    def plan(
        self,
        start: Sequence[float],
        goal: Goal | Sequence[float],
        config: PlannerConfig | None = None,
    ) -> Plan:
        """Plan between map-frame poses (x, y) or (x, y, yaw), or to a :class:`bevplan.Goal`
        whose pose is in the map frame; the returned plan's ``points`` and ``trajectory`` are in
        the map frame. (The grid profiles do not use the yaws.)"""
        config = (config or PlannerConfig()).replace(resolution=self.resolution)
        if config.profile.kinematic:
            start_pose = self.to_grid_pose(start, "start")
            target = (
                dataclasses.replace(goal, pose=self.to_grid_pose(goal.pose, "goal"))
                if isinstance(goal, Goal)
                else self.to_grid_pose(goal, "goal")
            )
            plan = plan_once(
                self.occupancy,
                config,
                lambda planner, left: planner.plan_pose(start_pose, target, max_planning_time=left),
            )
            return to_map_frame(plan, self)
        if isinstance(goal, Goal):
            goal.check_grid_profile()
            goal = goal.pose
        start_cell = self._free_cell(start, "start")
        goal_cell = self._free_cell(goal, "goal")
        plan = plan_once(
            self.occupancy,
            config,
            lambda planner, left: planner.plan(start_cell, goal_cell, max_planning_time=left),
        )
        return to_map_frame(plan, self)

    def to_grid_pose(self, pose: Sequence[float], name: str = "pose") -> tuple[float, float, float]:
        """A map-frame (x, y, yaw) as the planner's grid-frame pose (x = col * r, y = row * r,
        y pointing down the image, so the yaw mirrors)."""
        values = list(pose) if isinstance(pose, (Sequence, np.ndarray)) else []
        if len(values) != 3:
            raise InvalidInputError(f"the kinematic profile needs {name} as (x, y, yaw)")
        x, y = _position(values, name)
        self.to_cell(x, y)  # refuses a point outside the map
        local = self._rotation().T @ (np.array([x, y]) - np.array(self.origin[:2]))
        r = self.resolution
        return (
            float(local[0] - 0.5 * r),
            float((self.shape[0] - 0.5) * r - local[1]),
            float(self.origin[2] - float(values[2])),
        )

    def _free_cell(self, pose: Sequence[float], name: str) -> tuple[int, int]:
        x, y = _position(pose, name)
        row, col = self.to_cell(x, y)
        if self.occupancy[row, col]:
            kind = (
                "unknown" if self.unknown is not None and self.unknown[row, col] else "an obstacle"
            )
            raise OccupiedError(
                f"{name} ({x:.3f}, {y:.3f}) lies in cell ({row}, {col}), which is "
                f"{kind}" + (" (see unknown_is_free)" if kind == "unknown" else "")
            )
        return row, col


def _position(pose: Sequence[float], name: str) -> tuple[float, float]:
    try:
        values = [as_real(v) for v in pose]
    except (TypeError, ValueError, OverflowError):
        raise InvalidInputError(
            f"{name} must be (x, y) or (x, y, yaw) numbers, got {pose!r:.60}"
        ) from None
    if len(values) not in (2, 3):
        raise InvalidInputError(f"{name} must be (x, y) or (x, y, yaw), got {len(values)} values")
    if not all(math.isfinite(v) for v in values):
        raise InvalidInputError(f"{name} must be finite, got {pose!r:.60}")
    return values[0], values[1]


def to_map_frame(plan: Plan, grid_map: GridMap) -> Plan:
    """The same plan with points, poses and trajectories in ``grid_map``'s frame. The grid
    frame's y axis points down the image, so headings mirror (yaw -> origin_yaw - yaw) and
    curvature and steering change sign; times and speeds stay as they are."""
    points = grid_map.grid_to_world_points(plan.points)
    poses = plan.poses
    if len(poses):
        xy = grid_map.grid_to_world_points(poses[:, :2])
        poses = np.column_stack([xy, wrap(grid_map.origin[2] - poses[:, 2])])

    def to_frame(trajectory: Trajectory) -> Trajectory:
        xy = grid_map.grid_to_world_points(trajectory.points)
        return Trajectory(
            x=xy[:, 0],
            y=xy[:, 1],
            yaw=wrap(grid_map.origin[2] - trajectory.yaw),
            curvature=-trajectory.curvature,
            s=trajectory.s,
            direction=trajectory.direction,
            t=trajectory.t,
            v=trajectory.v,
            steering=None if trajectory.steering is None else -trajectory.steering,
        )

    return dataclasses.replace(
        plan,
        points=points,
        poses=poses,
        raw_path=None if plan.raw_path is None else to_frame(plan.raw_path),
        derived=plan.derived.mapped(to_frame),
    )
