"""What follows the search: its raw result made into a :class:`~bevplan.Plan`.

The kinematic path is smoothed, verified against the footprint along the continuous motion and
timed within the query's budget, since whether it verifies decides the status. The grid
profiles' B-spline and every profile's metrics are made when first read. The planner facade
hands in what these stages need of its map as a :class:`MapChecks`.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core
from .._core import Status
from ..config import PlannerConfig
from ..goal import Goal
from ..metrics import PathMetrics, evaluate
from ..result import Derived, Finished, Plan
from ..trajectory import Trajectory, arc_length
from .smoothing import smooth_in_free_space
from .speed_profile import time_parameterize
from .verified_smoothing import Endpoints, make_drivable

Pose = tuple[float, float, float]


@dataclasses.dataclass(frozen=True)
class MapChecks:
    """The planner's map as the stages after the search query it: the occupancy it copied, and
    its footprint and clearance checks (see :class:`bevplan.Planner`)."""

    occupancy: NDArray[np.uint8]
    trajectory_collides: Callable[[ArrayLike], NDArray[np.bool_]]
    min_clearance_along: Callable[[ArrayLike], float]
    footprint_min_clearance: Callable[[ArrayLike], float]
    #: Whether the query was cancelled since it began (``Planner.cancel``).
    cancelled: Callable[[], bool] = lambda: False


#: What a query cancelled after its search says.
CANCELLED_AFTER_SEARCH = "cancelled while the trajectory was smoothed, verified and timed"


def finish(
    raw: _core.PlanResult,
    config: PlannerConfig,
    checks: MapChecks,
    t0: float,
    budget: float,
    ends: tuple[Pose, Goal] | None = None,
) -> Plan:
    """The search's result as a Plan. ``t0`` (time.perf_counter) is when the query began and
    ``budget`` its max_planning_time; ``ends`` the kinematic query's start pose and goal."""
    timings = {"field": raw.field_time, "search": raw.search_time, "smoothing": 0.0}
    poses = np.asarray(raw.poses, dtype=np.float64).reshape(-1, 3)
    kinematic = config.profile.kinematic
    ok = raw.status is Status.SUCCESS
    path = raw_path(raw, poses) if kinematic and ok else None

    def measure(trajectory: Trajectory) -> PathMetrics:
        return _measure(raw, poses, trajectory, config, checks)

    finished = Finished(raw.status, raw.message)
    if ok and kinematic:
        assert ends is not None and path is not None
        finished = _verified(path, ends, config, checks, t0 + budget, timings)
        if checks.cancelled():
            finished = Finished(Status.CANCELLED, CANCELLED_AFTER_SEARCH)
    derived = (
        Derived(lambda: _smoothed(raw, config, checks, timings, budget), measure)
        if ok and not kinematic
        else Derived.ready(finished, measure)
    )
    timings["total"] = time.perf_counter() - t0 + raw.field_time
    return Plan(
        status=finished.status,
        message=finished.message,
        profile=config.profile,
        cells=np.asarray(raw.cells, dtype=np.int32).reshape(-1, 2),
        points=np.asarray(raw.points, dtype=np.float64).reshape(-1, 2),
        cost=float(raw.cost),
        expansions=int(raw.expansions),
        timings=timings,
        poses=poses,
        raw_path=path,
        derived=derived,
    )


def raw_path(raw: _core.PlanResult, poses: NDArray[np.float64]) -> Trajectory:
    """The kinematic path as the search drove it: its poses, curvatures and gears, untimed."""
    return Trajectory(
        x=poses[:, 0].copy(),
        y=poses[:, 1].copy(),
        yaw=poses[:, 2].copy(),
        curvature=np.asarray(raw.curvatures, dtype=np.float64),
        s=arc_length(poses[:, 0], poses[:, 1]),
        direction=np.asarray(raw.directions, dtype=np.int8),
    )


def _verified(
    path: Trajectory,
    ends: tuple[Pose, Goal],
    config: PlannerConfig,
    checks: MapChecks,
    deadline: float,
    timings: dict[str, float],
) -> Finished:
    """The kinematic path made drivable and timed by ``deadline`` (time.perf_counter), the
    end of the query's budget."""
    if time.perf_counter() > deadline:
        return Finished(Status.TIMEOUT, "max_planning_time ran out before smoothing")
    t1 = time.perf_counter()
    finished = _drivable(path, ends, config, checks, deadline)
    timings["smoothing"] = time.perf_counter() - t1
    if finished.status is not Status.SUCCESS or finished.trajectory is None:
        return finished
    if time.perf_counter() > deadline:
        return Finished(Status.TIMEOUT, "max_planning_time ran out while smoothing")
    return dataclasses.replace(
        finished, trajectory=time_parameterize(finished.trajectory, config.vehicle)
    )


def _endpoints(start: Pose, goal: Goal, config: PlannerConfig) -> Endpoints:
    """What the verified smoothing must keep of the query's ends: the goal's tolerances, or
    the configured ones where the goal sets none."""
    k = config.kinematic
    tolerance = (
        k.goal_position_tolerance if goal.position_tolerance is None else goal.position_tolerance
    )
    heading = (
        k.goal_heading_tolerance_deg
        if goal.heading_tolerance_deg is None
        else goal.heading_tolerance_deg
    )
    return Endpoints(
        start,
        goal.pose,
        tolerance,
        math.radians(heading),
        goal.approach_length,
        goal.approach_direction,
        goal.longitudinal_tolerance,
        goal.lateral_tolerance,
    )


def _drivable(
    path: Trajectory,
    ends: tuple[Pose, Goal],
    config: PlannerConfig,
    checks: MapChecks,
    deadline: float,
) -> Finished:
    """The kinematic path smoothed as far as verification allows (else the raw path)."""
    result = make_drivable(
        path,
        config.smoothing,
        checks.trajectory_collides,
        config.vehicle.max_curvature,
        _endpoints(*ends, config),
        deadline=deadline,
        cancelled=checks.cancelled,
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
    raw: _core.PlanResult,
    config: PlannerConfig,
    checks: MapChecks,
    timings: dict[str, float],
    budget: float,
) -> Finished:
    """The grid path as a B-spline kept in free space (else the path itself, resampled),
    timed; its retries end when the query's budget has passed since it began."""
    t1 = time.perf_counter()
    trajectory, factor = smooth_in_free_space(
        raw.points,
        checks.occupancy,
        config.resolution,
        config.smoothing,
        config.sample_spacing,
        deadline=t1 + budget,
        finish=lambda candidate: time_parameterize(candidate, config.vehicle),
    )
    timings["smoothing"] = time.perf_counter() - t1
    return Finished(
        Status.SUCCESS, "", trajectory, factor, "smoothed" if factor is not None else "raw"
    )


def _measure(
    raw: _core.PlanResult,
    poses: NDArray[np.float64],
    trajectory: Trajectory,
    config: PlannerConfig,
    checks: MapChecks,
) -> PathMetrics:
    kinematic = config.profile.kinematic
    return evaluate(
        raw.cells,
        raw.points,
        trajectory,
        checks.min_clearance_along,
        checks.footprint_min_clearance,
        checks.trajectory_collides,
        config.vehicle.max_curvature,
        poses=poses if kinematic else None,
        curvatures=np.asarray(raw.curvatures) if kinematic else None,
        stop_penalty=config.kinematic.stop_penalty,
    )
