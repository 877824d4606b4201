"""The Python face of the planner: numpy in, a :class:`Plan` with trajectory and metrics out."""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from ._checks import as_budget, as_cell, as_grid, as_points, as_pose, as_poses, as_yaw, shown
from ._core import InvalidInputError, Status
from ._interrupt import interruptible
from .config import PlannerConfig
from .goal import Goal, as_goal
from .processing.pipeline import MapChecks, finish
from .result import Plan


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
        # Counts cancel() calls: a query that sees it change after its search (while smoothing,
        # verifying, timing) ends CANCELLED too. The core counts its own for the search.
        self._cancels = 0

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
        ``Status.CANCELLED``, whichever stage it is in."""
        self._cancels += 1
        self._core.cancel()

    def _interruptible(
        self, call: Callable[..., _core.PlanResult], *args: object
    ) -> _core.PlanResult:
        """``call(*args)``, cancelled by Ctrl-C (see :func:`bevplan._interrupt.interruptible`)."""
        result: _core.PlanResult = interruptible(call, self._core.cancel, *args)
        return result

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
            t0, epoch = time.perf_counter(), self._cancels
            raw = self._interruptible(
                self._core.plan, as_cell(start, "start"), as_cell(goal, "goal"), budget
            )
            return self._finish(raw, t0, budget, epoch)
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
        t0, epoch = time.perf_counter(), self._cancels
        start_pose, goal_spec = as_pose(start, "start"), as_goal(goal)
        raw = self._interruptible(self._core.plan_pose, start_pose, goal_spec.to_core(), budget)
        return self._finish(raw, t0, budget, epoch, (start_pose, goal_spec))

    def _finish(
        self,
        raw: _core.PlanResult,
        t0: float,
        budget: float,
        epoch: int,
        ends: tuple[tuple[float, float, float], Goal] | None = None,
    ) -> Plan:
        checks = MapChecks(
            self._occupancy,
            self.trajectory_collides,
            self.min_clearance_along,
            self.footprint_min_clearance,
            cancelled=lambda: self._cancels != epoch,
        )
        return finish(raw, self.config, checks, t0, budget, ends)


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
