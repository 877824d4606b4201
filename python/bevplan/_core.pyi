"""Type stubs for the private C++ module bevplan._core."""

import enum
from typing import Any, overload

import numpy as np
from numpy.typing import NDArray

__version__: str
MAX_CELLS: int
MAX_ABS_YAW: float
MIN_RESOLUTION: float
MAX_RESOLUTION: float

class InvalidInputError(ValueError): ...
class InvalidMapError(InvalidInputError): ...
class InvalidConfigError(InvalidInputError): ...
class OutOfBoundsError(InvalidInputError): ...
class OccupiedError(InvalidInputError): ...
class InvalidArrayError(InvalidInputError): ...

class Status(enum.Enum):
    SUCCESS = 0
    NO_PATH = 1
    TIMEOUT = 2
    CANCELLED = 3

class Profile(enum.Enum):
    ASTAR = 0
    PAPER = 1
    KINEMATIC = 2

class VehicleConfig:
    length: float
    width: float
    wheelbase: float
    rear_overhang: float
    max_steer_deg: float
    max_speed: float
    max_reverse_speed: float
    max_acceleration: float
    max_deceleration: float
    max_lateral_acceleration: float
    max_steering_rate_deg: float
    gear_change_time: float
    def __init__(self) -> None: ...
    def min_turning_radius(self) -> float: ...
    def validate(self) -> None: ...

class KinematicConfig:
    heading_bins: int
    steering_samples: int
    open_space_levels: int
    steer_fraction: float
    step_length: float | None
    bin_size: float | None
    allow_reverse: bool
    reverse_penalty: float
    gear_switch_penalty: float | None
    min_segment_length: float | None
    steer_penalty: float
    steer_change_penalty: float
    safety_weight: float
    footprint_margin: float
    goal_position_tolerance: float
    goal_heading_tolerance_deg: float
    heuristic_weight: float
    analytic_max_length: float | None
    collision_step: float
    stop_penalty: float
    def __init__(self) -> None: ...
    def validate(self) -> None: ...

class Goal:
    pose: tuple[float, float, float]
    position_tolerance: float | None
    heading_tolerance_deg: float | None
    longitudinal_tolerance: float | None
    lateral_tolerance: float | None
    approach_length: float
    approach_direction: int
    def __init__(self) -> None: ...
    def validate(self) -> None: ...
    def approach_start(self) -> tuple[float, float, float]: ...

class KinematicSettings:
    # Made by derive_settings only: pybind11 gives it no constructor.
    def __init__(self, *args: Any, **kwargs: Any) -> None: ...
    @property
    def radius(self) -> float: ...
    @property
    def step(self) -> float: ...
    @property
    def bin_size(self) -> float: ...
    @property
    def min_segment(self) -> float: ...
    @property
    def gear_penalty(self) -> float: ...
    @property
    def shot_max_length(self) -> float: ...
    def describe(self) -> str: ...

class PlannerConfig:
    profile: Profile
    alpha: float
    eps: float
    steer_weight: float
    max_steer_diff_deg: float
    goal_tolerance: float
    max_expansions: int
    max_planning_time: float
    search_threads: int
    vehicle: VehicleConfig
    kinematic: KinematicConfig
    def __init__(self) -> None: ...
    def validate(self) -> None: ...

class PlanResult:
    # Made by Planner.plan and plan_pose only: pybind11 gives it no constructor.
    def __init__(self, *args: Any, **kwargs: Any) -> None: ...
    @property
    def status(self) -> Status: ...
    @property
    def message(self) -> str: ...
    @property
    def cells(self) -> NDArray[np.int32]: ...
    @property
    def points(self) -> NDArray[np.float64]: ...
    @property
    def cost(self) -> float: ...
    @property
    def expansions(self) -> int: ...
    @property
    def poses(self) -> NDArray[np.float64]: ...
    @property
    def directions(self) -> NDArray[np.int32]: ...
    @property
    def curvatures(self) -> NDArray[np.float64]: ...
    @property
    def analytic(self) -> bool: ...
    @property
    def execution_time(self) -> float: ...
    @property
    def stops(self) -> int: ...
    @property
    def field_time(self) -> float: ...
    @property
    def search_time(self) -> float: ...

class Planner:
    def __init__(
        self, grid: NDArray[np.bool_] | NDArray[np.uint8], resolution: float, config: PlannerConfig
    ) -> None: ...
    def plan(
        self,
        start: tuple[int, int],
        goal: tuple[int, int],
        max_planning_time: float | None = None,
    ) -> PlanResult: ...
    def plan_pose(
        self,
        start: tuple[float, float, float],
        goal: Goal,
        max_planning_time: float | None = None,
    ) -> PlanResult: ...
    def cancel(self) -> None: ...
    @property
    def grid(self) -> NDArray[np.uint8]: ...
    def footprint_collides(self, poses: NDArray[np.float64]) -> NDArray[np.bool_]: ...
    def footprint_clearance(self, poses: NDArray[np.float64]) -> NDArray[np.float64]: ...
    def footprint_min_clearance(self, poses: NDArray[np.float64]) -> float: ...
    def min_clearance_along(self, points: NDArray[np.float64]) -> float: ...
    def footprint_motion_collides(self, poses: NDArray[np.float64]) -> NDArray[np.bool_]: ...
    @property
    def footprint_reach(self) -> float: ...
    @property
    def distance(self) -> NDArray[np.float32]: ...
    @property
    def potential(self) -> NDArray[np.float32]: ...
    @property
    def field_time(self) -> float: ...

def derive_settings(config: PlannerConfig, resolution: float) -> KinematicSettings: ...
def time_parameterize(
    poses: NDArray[np.float64],
    directions: NDArray[np.int32],
    vehicle: VehicleConfig,
    stop_to_steer_above: float = ...,
) -> tuple[
    NDArray[np.float64],
    NDArray[np.int32],
    NDArray[np.float64],
    NDArray[np.float64],
    NDArray[np.float64],
    NDArray[np.int32],
    float,
    int,
]: ...

class ShapeLimits:
    max_curvature: float
    max_spacing: float
    curvature_slack: float
    def __init__(
        self, max_curvature: float, max_spacing: float = ..., curvature_slack: float = ...
    ) -> None: ...

def shape_problem(
    poses: NDArray[np.float64],
    curvatures: NDArray[np.float64],
    directions: NDArray[np.int8],
    limits: ShapeLimits,
) -> str | None: ...
def point_motions_collide(
    grid: NDArray[np.uint8] | NDArray[np.bool_], resolution: float, points: NDArray[np.float64]
) -> NDArray[np.bool_]: ...

class RollingEvent(enum.Enum):
    KEPT = ...
    REPLANNED = ...
    STOPPING = ...
    ARRIVED = ...
    FAILED = ...

class RollingOptions:
    cycle_budget: float
    commit_time: float
    off_track_distance: float
    replan_period: float
    hysteresis: float
    sensing_range: float
    confirm_updates: int
    start_release: float
    def __init__(self) -> None: ...
    def validate(self) -> None: ...

class RollingStep:
    # Made by RollingPlanner.update only: pybind11 gives it no constructor.
    def __init__(self, *args: Any, **kwargs: Any) -> None: ...
    @property
    def event(self) -> RollingEvent: ...
    @property
    def reason(self) -> str: ...
    @property
    def planning_time(self) -> float: ...
    @property
    def samples(
        self,
    ) -> tuple[
        NDArray[np.float64],
        NDArray[np.int32],
        NDArray[np.float64],
        NDArray[np.float64],
        NDArray[np.float64],
        NDArray[np.int32],
    ]: ...

class RollingPlanner:
    @overload
    def __init__(self, config: PlannerConfig, goal: Goal, options: RollingOptions) -> None: ...
    @overload
    def __init__(
        self,
        config: PlannerConfig,
        route: NDArray[np.float64],
        goal: Goal,
        options: RollingOptions,
    ) -> None: ...
    def update(
        self,
        grid: NDArray[np.uint8],
        resolution: float,
        state: tuple[float, float, float, float, float],
        direction: int,
        now: float,
        origin: tuple[float, float],
    ) -> RollingStep: ...
    def set_goal(self, goal: Goal) -> None: ...
