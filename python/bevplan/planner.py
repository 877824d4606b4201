"""The Python face of the planner: numpy in, a :class:`Plan` with trajectory and metrics out."""

from __future__ import annotations

import dataclasses
import math
import signal
import threading
import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from ._core import InvalidConfigError, InvalidInputError, InvalidMapError, OutOfBoundsError, Status
from .config import PlannerConfig
from .goal import Goal, as_goal, as_pose, as_yaw
from .metrics import PathMetrics, evaluate
from .plan import Derived, Finished, Plan
from .scenarios import is_real
from .shown import shown
from .smoothing import smooth_in_free_space
from .timing import timed
from .trajectory import Trajectory, arc_length
from .verified_smoothing import Endpoints, make_drivable

_INT32_MAX = 2**31 - 1


def as_grid(grid: ArrayLike) -> NDArray[np.uint8]:
    """The occupancy grid as the core wants it: 2-D, bool or uint8, each row contiguous (a grid
    whose columns are strided is made contiguous first)."""
    try:
        array = np.asarray(grid)
    except ValueError as error:  # ragged nested lists
        raise InvalidMapError(f"grid must be a 2-D array: {error}") from None
    if array.ndim != 2:
        raise InvalidMapError(f"grid must be a 2-D array, got {array.ndim} dimensions")
    if array.dtype not in (np.bool_, np.uint8):
        raise InvalidMapError(f"grid must have dtype bool or uint8, got {array.dtype}")
    if array.size == 0:
        raise InvalidMapError(f"grid is empty: shape {array.shape}")
    if array.size > _core.MAX_CELLS:
        raise InvalidMapError(
            f"grid of {array.shape[0]} x {array.shape[1]} cells exceeds the "
            f"limit of {_core.MAX_CELLS} cells"
        )
    if array.strides[1] != 1 or array.strides[0] < array.shape[1]:
        array = np.ascontiguousarray(array)
    return array


def as_cell(value: Sequence[object] | NDArray[np.integer], name: str) -> tuple[int, int]:
    """A (row, col) pair of integers."""
    try:
        row, col = value
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be a (row, col) pair, got {shown(value)}") from None
    cell = []
    for v in (row, col):
        if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)):
            raise InvalidInputError(
                f"{name} must be two integers (row, col), got {shown(value)}; positions in "
                "metres go to plan_pose as (x, y, yaw)"
            )
        if abs(int(v)) > _INT32_MAX:
            raise OutOfBoundsError(f"{name} ({row}, {col}) is outside the map")
        cell.append(int(v))
    return cell[0], cell[1]


def as_budget(value: object, configured: float) -> float:
    """A query's own max_planning_time (None: ``configured``): a finite number of seconds,
    whose sign the core checks before any stage reads it."""
    if value is None:
        return configured
    if not is_real(value):
        raise InvalidConfigError(
            f"max_planning_time must be a finite number of seconds, got {shown(value)}"
        )
    return float(value)  # type: ignore[arg-type]


def _rows(values: ArrayLike, width: int, what: str) -> NDArray[np.float64]:
    """``values`` as an N x width float array of ``what``; one row may be given flat."""
    try:
        if np.iscomplexobj(values):  # casting would drop the imaginary part, with a warning
            raise TypeError
        array = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        raise InvalidInputError(f"{what} must be numbers: an N x {width} array") from None
    if array.ndim == 1 and array.size == width:
        array = array.reshape(1, width)
    if array.ndim != 2 or array.shape[1] != width:
        raise InvalidInputError(f"{what} must be an N x {width} array, got shape {array.shape}")
    return np.ascontiguousarray(array)


def as_poses(poses: ArrayLike) -> NDArray[np.float64]:
    """Poses as an N x 3 float array of (x, y, yaw); one pose may be given flat."""
    return _rows(poses, 3, "poses (x, y, yaw)")


def as_points(points: ArrayLike) -> NDArray[np.float64]:
    """Points as an N x 2 float array of (x, y); one point may be given flat."""
    return _rows(points, 2, "points (x, y)")


class Planner:
    """A map with its safety field, answering many queries (the field is built once).

    Parameters
    ----------
    grid : 2-D bool or uint8 array, nonzero = obstacle. The planner copies it: later changes to
        the caller's array do not reach it (make a new planner for a new map).
    config : PlannerConfig, or None for the defaults.
    """

    def __init__(self, grid: ArrayLike, config: PlannerConfig | None = None) -> None:
        self.config = config if config is not None else PlannerConfig()
        if not isinstance(self.config, PlannerConfig):
            raise InvalidInputError(f"config must be a PlannerConfig, got {type(config).__name__}")
        self._core = _core.Planner(as_grid(grid), self.config.resolution, self.config.to_core())
        # The planner's own copy, taken at construction: every part of every query (the search,
        # the start and goal checks, smoothing, metrics) sees this map, whatever happens to the
        # caller's array afterwards.
        self._occupancy = self._core.grid

    @property
    def grid(self) -> NDArray[np.bool_]:
        """The occupancy grid as the planner copied it at construction (read-only)."""
        return self._occupancy.view(np.bool_)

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
        return self._core.footprint_collides(as_poses(poses))

    def footprint_clearance(self, poses: ArrayLike) -> NDArray[np.float64]:
        """For each grid-frame (x, y, yaw): the exact distance (m) from the body grown by the
        footprint margin to the nearest obstacle cell centre (0 when it collides)."""
        return self._core.footprint_clearance(as_poses(poses))

    def footprint_min_clearance(self, poses: ArrayLike) -> float:
        """The smallest footprint_clearance over the poses (+inf for none), found without the
        exact distance of every pose."""
        return self._core.footprint_min_clearance(as_poses(poses))

    def min_clearance_along(self, points: ArrayLike) -> float:
        """The smallest distance (m) to an obstacle along the polyline through grid-frame
        (x, y) points: the distance field interpolated bilinearly between cell centres, at the
        points and at most half a cell apart between them (+inf on a map without obstacles).
        ``astar`` reads exact distances from the footprint's row tables, without building the
        field."""
        return float(self._core.min_clearance_along(as_points(points)))

    def footprint_motion_collides(self, poses: ArrayLike) -> NDArray[np.bool_]:
        """For each motion between consecutive grid-frame poses (x, y and yaw interpolated
        linearly, the shorter way round): does the grown body cover an obstacle cell centre or
        leave the map at any pose of it? N poses give N - 1 answers."""
        return self._core.footprint_motion_collides(as_poses(poses))

    def trajectory_collides(self, poses: ArrayLike) -> NDArray[np.bool_]:
        """For each grid-frame pose: does it, or the motion on to the next pose, collide?"""
        poses = as_poses(poses)
        if len(poses) < 2:
            return self.footprint_collides(poses)
        # A motion reported free is free at its first pose too, so only the last pose needs a
        # test of its own.
        hits = np.empty(len(poses), dtype=np.bool_)
        hits[:-1] = self.footprint_motion_collides(poses)
        hits[-1] = self.footprint_collides(poses[-1:])[0]
        return hits

    @property
    def kinematic_settings(self) -> _core.KinematicSettings:
        """The values the kinematic search runs with: the configuration with every unset
        setting derived from the vehicle."""
        return _core.derive_settings(self.config.to_core(), self.config.resolution)

    def cancel(self) -> None:
        """Stop every query of this planner running now (from any thread): each returns
        ``Status.CANCELLED``."""
        self._core.cancel()

    def _interruptible(self, call: Callable[..., Any], *args: Any) -> Any:
        """``call(*args)`` (a planning call, which releases the GIL). On the main thread it runs
        on a helper thread so that Ctrl-C reaches Python: the query is cancelled and
        KeyboardInterrupt raised within a few tens of milliseconds."""
        if (
            threading.current_thread() is not threading.main_thread()
            or signal.getsignal(signal.SIGINT) is not signal.default_int_handler
        ):
            return call(*args)
        box: dict[str, Any] = {}
        done = threading.Event()

        def run() -> None:
            try:
                box["result"] = call(*args)
            except BaseException as exc:  # handed to the caller below
                box["error"] = exc
            finally:
                done.set()

        threading.Thread(target=run, name="bevplan-plan", daemon=True).start()
        try:
            while not done.wait(0.05):
                pass
        except KeyboardInterrupt:
            # The query must end before this thread goes on: a planning thread still running
            # when the interpreter exits would be stopped inside the C++ core. An event, not
            # Thread.join, is waited on: an interrupted join may return early.
            while not done.is_set():
                self._core.cancel()
                try:
                    done.wait(0.05)
                except KeyboardInterrupt:
                    continue
            raise
        if "error" in box:
            raise box["error"]
        return box["result"]

    def plan(
        self,
        start: Sequence[float],
        goal: Sequence[float],
        *,
        max_planning_time: float | None = None,
    ) -> Plan:
        """Plan from ``start`` to ``goal``: (row, col) cells for ``astar`` and ``paper``;
        (row, col, yaw) for ``kinematic`` (the cell centre, yaw in radians in the grid frame).
        ``max_planning_time`` (seconds, >= 0) is this query's budget instead of the configured
        one: what is left of a cycle, for instance."""
        budget = as_budget(max_planning_time, self.config.max_planning_time)
        if not self.config.profile.kinematic:
            t0 = time.perf_counter()
            raw = self._interruptible(
                self._core.plan, as_cell(start, "start"), as_cell(goal, "goal"), budget
            )
            return self._finish(raw, t0, budget)
        r = self.config.resolution
        poses = []
        for value, name in ((start, "start"), (goal, "goal")):
            if (not isinstance(value, Sequence) and not isinstance(value, np.ndarray)) or len(
                value
            ) != 3:
                raise InvalidInputError(
                    f"the kinematic profile needs {name} as (row, col, yaw), got {shown(value)}"
                )
            row, col, yaw = value
            cell = as_cell((row, col), name)
            poses.append((cell[1] * r, cell[0] * r, as_yaw(yaw, name)))
        return self.plan_pose(poses[0], poses[1], max_planning_time=budget)

    def plan_pose(
        self,
        start: Sequence[float],
        goal: Goal | Sequence[float],
        *,
        max_planning_time: float | None = None,
    ) -> Plan:
        """Plan between grid-frame poses (x, y, yaw): metres with x = col * r, y = row * r.
        ``goal`` is an (x, y, yaw) pose (with the configured tolerances) or a :class:`Goal`
        with its own tolerances and approach. The grid profiles plan between the cells
        containing the positions. ``max_planning_time`` as for :meth:`plan`."""
        budget = as_budget(max_planning_time, self.config.max_planning_time)
        t0 = time.perf_counter()
        start_pose, goal_spec = as_pose(start, "start"), as_goal(goal)
        raw = self._interruptible(self._core.plan_pose, start_pose, goal_spec.to_core(), budget)
        return self._finish(raw, t0, budget, start_pose, goal_spec)

    def _finish(
        self,
        raw: _core.PlanResult,
        t0: float,
        budget: float,
        start: tuple[float, float, float] | None = None,
        goal: Goal | None = None,
    ) -> Plan:
        """The search's result as a Plan. The kinematic trajectory is smoothed, verified and
        timed here, within the query's budget (a stage that starts after it ran out ends the
        query as TIMEOUT); the grid profiles' smoothing and every profile's metrics are made
        when first read."""
        timings = {"field": raw.field_time, "search": raw.search_time, "smoothing": 0.0}
        poses = np.asarray(raw.poses, dtype=np.float64).reshape(-1, 3)
        kinematic = self.config.profile.kinematic
        ok = raw.status is Status.SUCCESS
        raw_path = _raw_path(raw, poses) if kinematic and ok else None

        def measure(trajectory: Trajectory) -> PathMetrics:
            return self._measure(raw, poses, trajectory)

        finished = Finished(raw.status, raw.message)
        if ok and kinematic:
            assert start is not None and goal is not None and raw_path is not None
            finished = self._verified(raw_path, start, goal, t0 + budget, timings)
        derived = (
            Derived(lambda: self._smoothed(raw, timings, budget), measure)
            if ok and not kinematic
            else Derived.ready(finished, measure)
        )
        timings["total"] = time.perf_counter() - t0 + raw.field_time
        return Plan(
            status=finished.status,
            message=finished.message,
            profile=self.config.profile,
            cells=np.asarray(raw.cells, dtype=np.int32).reshape(-1, 2),
            points=np.asarray(raw.points, dtype=np.float64).reshape(-1, 2),
            cost=float(raw.cost),
            expansions=int(raw.expansions),
            timings=timings,
            poses=poses,
            raw_path=raw_path,
            derived=derived,
        )

    def _verified(
        self,
        raw_path: Trajectory,
        start: tuple[float, float, float],
        goal: Goal,
        deadline: float,
        timings: dict[str, float],
    ) -> Finished:
        """The kinematic path made drivable and timed by ``deadline`` (time.perf_counter), the
        end of the query's budget."""
        if time.perf_counter() > deadline:
            return Finished(Status.TIMEOUT, "max_planning_time ran out before smoothing")
        t1 = time.perf_counter()
        finished = self._drivable(raw_path, start, goal, deadline)
        timings["smoothing"] = time.perf_counter() - t1
        if finished.status is not Status.SUCCESS or finished.trajectory is None:
            return finished
        if time.perf_counter() > deadline:
            return Finished(Status.TIMEOUT, "max_planning_time ran out while smoothing")
        return dataclasses.replace(
            finished, trajectory=timed(finished.trajectory, self.config.vehicle)
        )

    def _drivable(
        self,
        raw_path: Trajectory,
        start: tuple[float, float, float],
        goal: Goal,
        deadline: float,
    ) -> Finished:
        """The kinematic path smoothed as far as verification allows (else the raw path)."""
        config = self.config
        k = config.kinematic
        tolerance = (
            k.goal_position_tolerance
            if goal.position_tolerance is None
            else goal.position_tolerance
        )
        heading = (
            k.goal_heading_tolerance_deg
            if goal.heading_tolerance_deg is None
            else goal.heading_tolerance_deg
        )
        result = make_drivable(
            raw_path,
            config.smoothing,
            self.trajectory_collides,
            config.vehicle.max_curvature,
            Endpoints(
                start,
                goal.pose,
                tolerance,
                math.radians(heading),
                goal.approach_length,
                goal.approach_direction,
            ),
            deadline=deadline,
        )
        attempts = tuple(result.attempts)
        if result.timed_out:
            return Finished(
                Status.TIMEOUT,
                "max_planning_time ran out while verifying the smoothed trajectory",
                attempts=attempts,
            )
        if result.trajectory is None:  # pragma: no cover - the raw path is feasible by construction
            return Finished(Status.NO_PATH, "; ".join(attempts), attempts=attempts)
        return Finished(
            Status.SUCCESS, "", result.trajectory, result.smoothing_factor, result.source, attempts
        )

    def _smoothed(
        self, raw: _core.PlanResult, timings: dict[str, float], budget: float
    ) -> Finished:
        """The grid path as a B-spline kept in free space (else the path itself, resampled),
        timed; its retries end when the query's budget has passed since it began."""
        config = self.config
        t1 = time.perf_counter()
        trajectory, factor = smooth_in_free_space(
            raw.points,
            self._occupancy,
            config.resolution,
            config.smoothing,
            config.sample_spacing,
            deadline=t1 + budget,
            finish=lambda candidate: timed(candidate, config.vehicle),
        )
        timings["smoothing"] = time.perf_counter() - t1
        return Finished(
            Status.SUCCESS, "", trajectory, factor, "smoothed" if factor is not None else "raw"
        )

    def _measure(
        self, raw: _core.PlanResult, poses: NDArray[np.float64], trajectory: Trajectory
    ) -> PathMetrics:
        kinematic = self.config.profile.kinematic
        return evaluate(
            raw.cells,
            raw.points,
            trajectory,
            self.min_clearance_along,
            self.footprint_min_clearance,
            self.trajectory_collides,
            self.config.vehicle.max_curvature,
            poses=poses if kinematic else None,
            curvatures=np.asarray(raw.curvatures) if kinematic else None,
            stop_penalty=self.config.kinematic.stop_penalty,
        )


def _raw_path(raw: _core.PlanResult, poses: NDArray[np.float64]) -> Trajectory:
    return Trajectory(
        x=poses[:, 0].copy(),
        y=poses[:, 1].copy(),
        yaw=poses[:, 2].copy(),
        curvature=np.asarray(raw.curvatures, dtype=np.float64),
        s=arc_length(poses[:, 0], poses[:, 1]),
        direction=np.asarray(raw.directions, dtype=np.int8),
    )


def plan_once(
    grid: ArrayLike, config: PlannerConfig | None, query: Callable[[Planner, float], Plan]
) -> Plan:
    """A planner built on ``grid`` and one ``query(planner, budget)`` on it, the planner's
    set-up counted in ``max_planning_time``: the query's budget is what the set-up left of it,
    and when the set-up took it all the plan is a TIMEOUT saying so (the set-up itself, the
    safety field's distance transform, cannot be stopped)."""
    t0 = time.perf_counter()
    planner = Planner(grid, config)
    budget = planner.config.max_planning_time
    set_up = time.perf_counter() - t0
    left = max(0.0, budget - set_up)
    result = query(planner, left)
    if left == 0.0 and result.status is Status.TIMEOUT:
        return dataclasses.replace(
            result,
            message=f"max_planning_time ({budget:g} s) ran out while the planner was set up on "
            f"the map ({set_up:.3f} s)",
        )
    return result


def plan(
    grid: ArrayLike,
    start: Sequence[float],
    goal: Sequence[float],
    config: PlannerConfig | None = None,
) -> Plan:
    """Plan once on ``grid`` from ``start`` to ``goal`` (see :meth:`Planner.plan`), within
    ``max_planning_time`` for the planner's set-up and the query together (see ``plan_once``)."""
    return plan_once(
        grid, config, lambda planner, left: planner.plan(start, goal, max_planning_time=left)
    )
