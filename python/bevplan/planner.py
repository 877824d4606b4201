"""The Python face of the planner: numpy in, a :class:`Plan` with trajectory and metrics out."""

from __future__ import annotations

import dataclasses
import math
import time
from typing import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from ._core import InvalidInputError, InvalidMapError, OutOfBoundsError, Status
from .config import PlannerConfig
from .drivable import Endpoints, make_drivable
from .goal import Goal, as_goal, as_pose
from .metrics import PathMetrics, evaluate
from .smoothing import smooth_in_free_space
from .trajectory import Trajectory, arc_length

_INT32_MAX = 2**31 - 1


@dataclasses.dataclass(frozen=True)
class Plan:
    """Result of one query.

    ``cells`` (N x 2 int, row/col) and ``points`` (N x 2 m) are the discrete search path (for
    ``kinematic``: the cells and points of the raw path's samples); ``poses`` the raw kinematic
    path (M x 3, x/y/yaw, empty for the grid profiles); ``trajectory`` the samples handed to the
    vehicle; ``timings`` in seconds with keys ``field``, ``search``, ``smoothing`` and ``total``;
    ``expansions`` the states expanded (for ``astar``, the jump points).
    ``trajectory_source`` says what the trajectory is: "smoothed", "raw" (the kinematic path
    itself, after every smoothing failed verification; ``smoothing_attempts`` says why) or "none".
    On a non-success ``message`` says why and trajectory and metrics are None.
    """

    status: Status
    message: str
    profile: str
    cells: NDArray[np.int32]
    points: NDArray[np.float64]
    cost: float
    expansions: int
    timings: dict[str, float]
    trajectory: Trajectory | None
    smoothing_factor: float | None
    metrics: PathMetrics | None
    poses: NDArray[np.float64] = dataclasses.field(default_factory=lambda: np.zeros((0, 3)))
    trajectory_source: str = "none"
    smoothing_attempts: tuple[str, ...] = ()

    @property
    def ok(self) -> bool:
        return self.status is Status.SUCCESS


def as_grid(grid: ArrayLike) -> NDArray[np.uint8]:
    """The occupancy grid as the core wants it: 2-D, bool or uint8, rows contiguous. A grid
    already in that layout is used as it is; a strided one is copied once."""
    array = np.asarray(grid)
    if array.ndim != 2:
        raise InvalidMapError(f"grid must be a 2-D array, got {array.ndim} dimensions")
    if array.dtype not in (np.bool_, np.uint8):
        raise InvalidMapError(f"grid must have dtype bool or uint8, got {array.dtype}")
    if array.size == 0:
        raise InvalidMapError(f"grid is empty: shape {array.shape}")
    if array.size > _core.MAX_CELLS:
        raise InvalidMapError(f"grid of {array.shape[0]} x {array.shape[1]} cells exceeds the "
                              f"limit of {_core.MAX_CELLS} cells")
    if array.strides[1] != 1 or array.strides[0] < array.shape[1]:
        array = np.ascontiguousarray(array)
    return array


def as_cell(value: Sequence[object] | NDArray[np.integer], name: str) -> tuple[int, int]:
    """A (row, col) pair of integers."""
    try:
        row, col = value
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be a (row, col) pair, got {value!r}") from None
    cell = []
    for v in (row, col):
        if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)):
            raise InvalidInputError(f"{name} must be two integers (row, col), got {value!r}")
        if abs(int(v)) > _INT32_MAX:
            raise OutOfBoundsError(f"{name} ({row}, {col}) is outside the map")
        cell.append(int(v))
    return cell[0], cell[1]


class Planner:
    """A map with its safety field, answering many queries (the field is built once).

    Parameters
    ----------
    grid : 2-D bool or uint8 array, nonzero = obstacle; viewed without copying when rows are
        contiguous, and kept alive by the planner.
    config : PlannerConfig, or None for the defaults.
    """

    def __init__(self, grid: ArrayLike, config: PlannerConfig | None = None) -> None:
        self.config = config if config is not None else PlannerConfig()
        if not isinstance(self.config, PlannerConfig):
            raise InvalidInputError(f"config must be a PlannerConfig, got {type(config).__name__}")
        self.grid = as_grid(grid)
        self._occupancy = self.grid.view(np.uint8)
        self._core = _core.Planner(self.grid, self.config.resolution, self.config.to_core())

    @property
    def distance(self) -> NDArray[np.float32]:
        """Distance (cells) from every cell to the nearest obstacle; +inf on a map without any."""
        return self._core.distance

    @property
    def potential(self) -> NDArray[np.float32]:
        """The safety potential alpha / (d * r + eps) per cell."""
        return self._core.potential

    @property
    def field_time(self) -> float:
        return self._core.field_time

    def footprint_collides(self, poses: ArrayLike) -> NDArray[np.bool_]:
        """For each grid-frame (x, y, yaw): does the vehicle body, grown by the footprint margin,
        cover an obstacle cell centre or leave the map?"""
        return self._core.footprint_collides(np.asarray(poses, dtype=np.float64).reshape(-1, 3))

    def footprint_clearance(self, poses: ArrayLike) -> NDArray[np.float64]:
        """For each grid-frame (x, y, yaw): the exact distance (m) from the body grown by the
        footprint margin to the nearest obstacle cell centre (0 when it collides)."""
        return self._core.footprint_clearance(np.asarray(poses, dtype=np.float64).reshape(-1, 3))

    def footprint_motion_collides(self, poses: ArrayLike) -> NDArray[np.bool_]:
        """For each motion between consecutive grid-frame poses (x, y and yaw interpolated
        linearly, the shorter way round): does the grown body cover an obstacle cell centre or
        leave the map at any pose of it? N poses give N - 1 answers."""
        return self._core.footprint_motion_collides(
            np.asarray(poses, dtype=np.float64).reshape(-1, 3))

    def trajectory_collides(self, poses: ArrayLike) -> NDArray[np.bool_]:
        """For each grid-frame pose: does it, or the motion on to the next pose, collide?"""
        poses = np.asarray(poses, dtype=np.float64).reshape(-1, 3)
        hits = self.footprint_collides(poses)
        if len(poses) > 1:
            hits[:-1] |= self.footprint_motion_collides(poses)
        return hits

    @property
    def kinematic_settings(self) -> _core.KinematicSettings:
        """The values the kinematic search runs with: the configuration with every unset
        setting derived from the vehicle."""
        return _core.derive_settings(self.config.to_core(), self.config.resolution)

    def plan(self, start: Sequence[float], goal: Sequence[float]) -> Plan:
        """Plan from ``start`` to ``goal``: (row, col) cells for ``astar`` and ``paper``;
        (row, col, yaw) for ``kinematic`` (the cell centre, yaw in radians in the grid frame)."""
        if self.config.profile != "kinematic":
            t0 = time.perf_counter()
            raw = self._core.plan(as_cell(start, "start"), as_cell(goal, "goal"))
            return self._finish(raw, t0)
        r = self.config.resolution
        poses = []
        for value, name in ((start, "start"), (goal, "goal")):
            if len(value) != 3:
                raise InvalidInputError(f"the kinematic profile needs {name} as (row, col, yaw)")
            row, col, yaw = value
            cell = as_cell((row, col), name)
            poses.append((cell[1] * r, cell[0] * r, as_pose((0, 0, yaw), name)[2]))
        return self.plan_pose(poses[0], poses[1])

    def plan_pose(self, start: Sequence[float], goal: Goal | Sequence[float]) -> Plan:
        """Plan between grid-frame poses (x, y, yaw): metres with x = col * r, y = row * r.
        ``goal`` is an (x, y, yaw) pose (with the configured tolerances) or a :class:`Goal`
        with its own tolerances and approach. The grid profiles plan between the cells
        containing the positions."""
        t0 = time.perf_counter()
        start_pose, goal_spec = as_pose(start, "start"), as_goal(goal)
        raw = self._core.plan_pose(start_pose, goal_spec.to_core())
        return self._finish(raw, t0, start_pose, goal_spec)

    def _finish(self, raw: _core.PlanResult, t0: float,
                start: tuple[float, float, float] | None = None,
                goal: Goal | None = None) -> Plan:
        """Smooth (and for ``kinematic`` verify) the raw result, then measure it."""
        config = self.config
        timings = {"field": raw.field_time, "search": raw.search_time, "smoothing": 0.0}
        status, message = raw.status, raw.message
        trajectory: Trajectory | None = None
        factor: float | None = None
        source = "none"
        attempts: tuple[str, ...] = ()
        poses = np.asarray(raw.poses, dtype=np.float64).reshape(-1, 3)
        if status is Status.SUCCESS:
            t1 = time.perf_counter()
            if config.profile == "kinematic":
                assert start is not None and goal is not None
                raw_traj = Trajectory(
                    x=poses[:, 0].copy(), y=poses[:, 1].copy(), yaw=poses[:, 2].copy(),
                    curvature=np.asarray(raw.curvatures, dtype=np.float64),
                    s=arc_length(poses[:, 0], poses[:, 1]),
                    direction=np.asarray(raw.directions, dtype=np.int8))
                k = config.kinematic
                tolerance = (k.goal_position_tolerance if goal.position_tolerance is None
                             else goal.position_tolerance)
                heading = (k.goal_heading_tolerance_deg if goal.heading_tolerance_deg is None
                           else goal.heading_tolerance_deg)
                result = make_drivable(
                    raw_traj, config.smoothing, self.trajectory_collides,
                    config.vehicle.max_curvature,
                    Endpoints(start, goal.pose, tolerance, math.radians(heading),
                              goal.approach_length, goal.approach_direction),
                    deadline=t0 + config.max_planning_time)
                trajectory, factor, source = result.trajectory, result.smoothing_factor, result.source
                attempts = tuple(result.attempts)
                if result.timed_out:
                    status = Status.TIMEOUT
                    message = "max_planning_time ran out while verifying the smoothed trajectory"
                elif trajectory is None:  # pragma: no cover - guarded in make_drivable
                    status, message = Status.NO_PATH, "; ".join(attempts)
            else:
                trajectory, factor = smooth_in_free_space(
                    raw.points, self._occupancy, config.resolution, config.smoothing,
                    config.sample_spacing)
                source = "smoothed" if factor is not None else "raw"
            timings["smoothing"] = time.perf_counter() - t1
        metrics: PathMetrics | None = None
        if status is Status.SUCCESS and trajectory is not None:
            kinematic = config.profile == "kinematic"
            metrics = evaluate(raw.cells, raw.points, trajectory, self.distance,
                               config.resolution, self.footprint_clearance,
                               self.trajectory_collides, config.vehicle.max_curvature,
                               poses=poses if kinematic else None,
                               curvatures=np.asarray(raw.curvatures) if kinematic else None)
        else:
            trajectory = None
        timings["total"] = time.perf_counter() - t0 + raw.field_time
        return Plan(status=status, message=message, profile=config.profile,
                    cells=np.asarray(raw.cells, dtype=np.int32).reshape(-1, 2),
                    points=np.asarray(raw.points, dtype=np.float64).reshape(-1, 2),
                    cost=float(raw.cost), expansions=int(raw.expansions), timings=timings,
                    trajectory=trajectory, smoothing_factor=factor, metrics=metrics,
                    poses=poses, trajectory_source=source, smoothing_attempts=attempts)


def plan(grid: ArrayLike, start: Sequence[float], goal: Sequence[float],
         config: PlannerConfig | None = None) -> Plan:
    """Plan once on ``grid`` from ``start`` to ``goal``. See :meth:`Planner.plan`."""
    return Planner(grid, config).plan(start, goal)
