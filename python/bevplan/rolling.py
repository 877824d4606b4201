"""The planner in the loop: :class:`RollingPlanner` (the C++ ``bevplan::RollingPlanner``).

Each :meth:`RollingPlanner.update` takes the latest BEV grid, the truck's state and the time,
checks the trajectory ahead on that grid and keeps it, replans and stitches it (pose, wheel
angle and speed continuous where the plans meet), or brakes to rest short of what blocks it,
within ``RollingOptions.cycle_budget``. The grid is an array in the grid frame (x = col * r,
y = row * r, as :class:`bevplan.Planner` takes it), or a :class:`bevplan.maps.GridMap` whose
origin moves with the truck: the state, goal and trajectories are then in the map frame.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import _core
from ._checks import as_grid, as_pose, as_poses, is_real, shown
from ._core import InvalidConfigError, InvalidInputError, RollingEvent
from .config import PlannerConfig
from .goal import Goal, as_goal
from .trajectory import Trajectory, arc_length

__all__ = [
    "RollingEvent",
    "RollingOptions",
    "RollingPlanner",
    "RollingStep",
    "Route",
    "VehicleState",
]

_DEFAULTS = _core.RollingOptions()


@dataclasses.dataclass(frozen=True)
class VehicleState:
    """The truck as measured: rear axle pose (m, rad), speed ``v`` >= 0 (m/s) in the gear
    ``direction`` (+1 forward, -1 reverse), and wheel angle ``steering`` (rad, + left)."""

    x: float
    y: float
    yaw: float
    v: float = 0.0
    steering: float = 0.0
    direction: int = 1

    def __post_init__(self) -> None:
        as_pose((self.x, self.y, self.yaw), "state")
        for name in ("v", "steering"):
            if not is_real(getattr(self, name)):
                raise InvalidInputError(f"state.{name} must be a finite number")
        if self.v < 0:
            raise InvalidInputError(f"state.v must be >= 0 m/s, got {shown(self.v)}")
        if isinstance(self.direction, bool) or self.direction not in (1, -1):
            raise InvalidInputError(
                f"state.direction must be +1 or -1, got {shown(self.direction)}"
            )


def _state(values: Sequence[float]) -> VehicleState:
    """(x, y, yaw, v, steering, direction) as a VehicleState; fewer values take the defaults."""
    try:
        x, y, yaw, *rest = values
    except (TypeError, ValueError):
        raise InvalidInputError(
            f"state must be (x, y, yaw, v, steering, direction), got {shown(values)}"
        ) from None
    v = float(rest[0]) if len(rest) > 0 else 0.0
    steering = float(rest[1]) if len(rest) > 1 else 0.0
    direction = int(rest[2]) if len(rest) > 2 else 1
    return VehicleState(float(x), float(y), float(yaw), v, steering, direction)


@dataclasses.dataclass(frozen=True)
class RollingOptions:
    """How the loop plans; each field is the C++ ``RollingOptions``' (see its header for why).

    ``cycle_budget`` (s) bounds every update; ``commit_time`` (s, 0: twice the budget) is how far
    ahead a replan joins the current trajectory; ``off_track_distance`` (m) when the truck is
    replanned from where it is; ``replan_period`` (s) between attempts to improve, adopted only
    when ``hysteresis`` sooner; ``sensing_range`` (m) caps the speed so that the truck can brake
    to rest within it; ``confirm_updates`` consecutive updates a new obstacle cell must be seen
    before it counts (1: at once; more trades warning distance for robustness to dust and rain);
    ``start_release`` (m, 0: the vehicle's length) over which a start inside the footprint
    margin may keep to a smaller one."""

    cycle_budget: float = _DEFAULTS.cycle_budget
    commit_time: float = _DEFAULTS.commit_time
    off_track_distance: float = _DEFAULTS.off_track_distance
    replan_period: float = _DEFAULTS.replan_period
    hysteresis: float = _DEFAULTS.hysteresis
    sensing_range: float = _DEFAULTS.sensing_range
    confirm_updates: int = _DEFAULTS.confirm_updates
    start_release: float = _DEFAULTS.start_release

    def __post_init__(self) -> None:
        self.to_core()

    def to_core(self) -> _core.RollingOptions:
        core = _core.RollingOptions()
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            kind = int if field.name == "confirm_updates" else float
            if isinstance(value, bool) or not isinstance(value, (int, float, np.number)):
                raise InvalidConfigError(f"options.{field.name} must be a number, got {value!r}")
            if kind is int and int(value) != value:
                raise InvalidConfigError(f"options.{field.name} must be a whole number")
            try:
                setattr(core, field.name, kind(value))
            except (TypeError, OverflowError):
                raise InvalidConfigError(f"options.{field.name} is out of range") from None
        core.validate()
        return core


@dataclasses.dataclass(frozen=True)
class Route:
    """Poses along the way from the fleet system (N x 3, same frame as the goal) and the final
    goal: each cycle the planner aims at the farthest free route pose inside the grid, and at
    the goal once that is inside."""

    poses: NDArray[np.float64]
    goal: Goal

    def __post_init__(self) -> None:
        object.__setattr__(self, "poses", as_poses(self.poses))
        object.__setattr__(self, "goal", as_goal(self.goal))


@dataclasses.dataclass(frozen=True)
class RollingStep:
    """What one update did: ``event``, ``reason`` in words, the ``trajectory`` to drive from
    now on (its ``t`` on the caller's clock, its ``curvature`` the wheels', tan(steering) /
    wheelbase; None only when FAILED) and ``planning_time`` (s) of the update."""

    event: RollingEvent
    reason: str
    trajectory: Trajectory | None
    planning_time: float


class RollingPlanner:
    """A planner for a moving truck (kinematic profile). One per truck: not for several
    threads at once.

    Parameters
    ----------
    config : PlannerConfig with ``profile="kinematic"``.
    goal : a :class:`Goal`, an (x, y, yaw) pose, or a :class:`Route`.
    options : RollingOptions, or None for the defaults.
    """

    def __init__(
        self,
        config: PlannerConfig,
        goal: Goal | Sequence[float] | Route,
        options: RollingOptions | None = None,
    ) -> None:
        if not isinstance(config, PlannerConfig):
            raise InvalidInputError(f"config must be a PlannerConfig, got {type(config).__name__}")
        self.config = config
        self.options = options if options is not None else RollingOptions()
        if not isinstance(self.options, RollingOptions):
            raise InvalidInputError("options must be a RollingOptions")
        self._map_frame: bool | None = None  # decided by the first grid
        self._goal = goal
        self._core: Any = None

    def _make_core(self) -> Any:
        goal, core_config = self._goal, self.config.to_core()
        options = self.options.to_core()
        if isinstance(goal, Route):
            poses = np.array([self._to_planner(p) for p in goal.poses]).reshape(-1, 3)
            return _core.RollingPlanner(core_config, poses, self._core_goal(goal.goal), options)
        return _core.RollingPlanner(core_config, self._core_goal(as_goal(goal)), options)

    def _core_goal(self, goal: Goal) -> _core.Goal:
        core = goal.to_core()
        core.pose = self._to_planner(goal.pose)
        return core

    # The planner's frame: the grid frame for arrays; for maps, the map frame mirrored in y
    # (the grid frame's y points down the image), so that a moving window only translates it.
    def _to_planner(self, pose: Sequence[float]) -> tuple[float, float, float]:
        x, y, yaw = (float(v) for v in pose)
        return (x, -y, -yaw) if self._map_frame else (x, y, yaw)

    def set_goal(self, goal: Goal | Sequence[float]) -> None:
        """A new goal: the next update replans to it."""
        self._goal = as_goal(goal)
        if self._core is not None:
            self._core.set_goal(self._core_goal(self._goal))

    def update(self, grid: Any, state: VehicleState | Sequence[float], now: float) -> RollingStep:
        """One cycle. ``grid``: an array (grid frame) or a GridMap (map frame, axis-aligned);
        ``state``: a :class:`VehicleState` or (x, y, yaw, v, steering, direction); ``now``: the
        caller's clock (s). Never raises for what the loop meets (a start inside the margin, a
        blocked way, no path): those are events."""
        cells, resolution, origin, map_frame = self._grid(grid)
        if self._map_frame is None:
            self._map_frame = map_frame
            self._core = self._make_core()
        elif self._map_frame != map_frame:
            raise InvalidInputError("a rolling planner takes arrays or GridMaps, not both")
        s = state if isinstance(state, VehicleState) else _state(state)
        if not is_real(now):
            raise InvalidInputError(f"now must be a finite number of seconds, got {shown(now)}")
        x, y, yaw = self._to_planner((s.x, s.y, s.yaw))
        steering = -s.steering if map_frame else s.steering
        raw = self._core.update(
            cells, resolution, (x, y, yaw, s.v, steering), s.direction, float(now), origin
        )
        return RollingStep(raw.event, raw.reason, self._trajectory(raw), raw.planning_time)

    def _grid(self, grid: Any) -> tuple[NDArray[np.uint8], float, tuple[float, float], bool]:
        if hasattr(grid, "occupancy") and hasattr(grid, "origin"):
            ox, oy, oyaw = (float(v) for v in grid.origin)
            if oyaw != 0.0:
                raise InvalidInputError("a rolling window's origin must not be rotated")
            cells, r = as_grid(grid.occupancy), float(grid.resolution)
            if abs(r - self.config.resolution) > 1e-12:
                raise InvalidInputError(
                    f"the grid's resolution {r} m differs from the config's "
                    f"{self.config.resolution} m"
                )
            rows = cells.shape[0]
            return cells, r, (ox + 0.5 * r, -(oy + (rows - 0.5) * r)), True
        return as_grid(grid), self.config.resolution, (0.0, 0.0), False

    def _trajectory(self, raw: Any) -> Trajectory | None:
        poses, directions, t, v, steering, _source = raw.samples
        if len(poses) == 0:
            return None
        sign = -1.0 if self._map_frame else 1.0
        x, y = poses[:, 0].copy(), sign * poses[:, 1]
        wheels = sign * steering
        return Trajectory(
            x=x,
            y=y,
            yaw=sign * poses[:, 2],
            curvature=np.tan(wheels) / self.config.vehicle.wheelbase,
            s=arc_length(x, y),
            direction=directions.astype(np.int8),
            t=t,
            v=v,
            steering=wheels,
        )
