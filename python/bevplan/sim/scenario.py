"""Closed-loop scenarios: the truth the truck meets, the prior map it starts with, where it
starts and where it must go, and what moves. ``haul`` hides rocks on a drivable road, revealed
as the sensor reaches them; ``pocket`` sends a light vehicle across the loading area's lane."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from .. import scenarios
from .._checks import check_seed
from ..config import KinematicConfig, PlannerConfig, Profile, VehicleConfig
from ..goal import Goal
from ..planner import Planner

Pose = tuple[float, float, float]
#: Room (m) a rock leaves beside the truck's grown body, so that every haul run can pass.
PASSING_ROOM = 1.0
#: Seconds a certifying plan may take: what a 10 Hz cycle leaves its search.
CERTIFY_BUDGET = 0.08


@dataclasses.dataclass(frozen=True)
class SimScenario:
    """``truth(t)`` is the occupancy at time t (s); ``prior`` what the truck knows at the start
    (no rocks, no vehicles); poses in the grid frame (x = col * r, y = row * r)."""

    name: str
    seed: int
    prior: NDArray[np.bool_]
    truth: Callable[[float], NDArray[np.bool_]]
    moving: bool  # whether the truth changes with time
    start: Pose
    goal: Goal
    config: PlannerConfig
    time_limit: float

    @property
    def vehicle(self) -> VehicleConfig:
        return self.config.vehicle


def _disc(grid: NDArray[np.bool_], x: float, y: float, radius: float, r: float) -> None:
    rows, cols = grid.shape
    rr, cc = np.ogrid[:rows, :cols]
    grid |= (rr * r - y) ** 2 + (cc * r - x) ** 2 <= radius * radius


def haul(seed: int, margin: float = 0.3, rocks: int | None = None) -> SimScenario:
    """A 100 m drivable haul road with 1-3 rocks on it that the prior map lacks, each on one
    side of the road leaving the grown body PASSING_ROOM to pass on the other."""
    check_seed(seed)
    road = scenarios.drivable(seed, margin=margin)
    r = road.resolution
    vehicle = VehicleConfig()
    rng = np.random.default_rng([seed, 29])
    truth = road.grid.copy()
    start = (road.start[1] * r, road.start[0] * r, road.start_yaw)
    goal = (road.goal[1] * r, road.goal[0] * r, road.goal_yaw)
    centre, width = road.centreline, road.road_width
    ahead = np.flatnonzero(
        (np.hypot(*(centre - start[:2]).T) > 25.0) & (np.hypot(*(centre - goal[:2]).T) > 15.0)
    )
    config = PlannerConfig(
        profile=Profile.KINEMATIC,
        resolution=r,
        vehicle=vehicle,
        kinematic=KinematicConfig(footprint_margin=margin, allow_reverse=True),
    )
    count = int(rng.integers(1, 4)) if rocks is None else rocks
    for k in range(count):
        i = int(ahead[int((k + rng.uniform(0.2, 0.8)) / count * (len(ahead) - 1))])
        depth = width[i] - vehicle.width - 2 * margin - PASSING_ROOM
        if depth < 0.4:
            continue
        radius = min(1.2, max(0.4, rng.uniform(0.3, 0.6) * depth))
        dx, dy = np.gradient(centre[:, 0])[i], np.gradient(centre[:, 1])[i]
        normal = np.array([-dy, dx]) / math.hypot(dx, dy)
        side = 1 if rng.random() < 0.5 else -1
        # Its inner edge `depth` in from the road's edge at most.
        offset = width[i] / 2 - min(depth, 2 * radius) + radius
        x, y = centre[i] + side * offset * normal
        with_rock = truth.copy()
        _disc(with_rock, float(x), float(y), radius, r)
        # Kept only where the truck can still get past it (the road's own intrusions may have
        # narrowed it there): certified by planning the whole way on the truth, within the
        # search budget of one 10 Hz cycle.
        if Planner(with_rock, config).plan_pose(start, goal, max_planning_time=CERTIFY_BUDGET).ok:
            truth = with_rock
    return SimScenario(
        f"haul{seed}", seed, road.grid, lambda _t: truth, False, start, Goal(goal), config, 300.0
    )


def pocket(seed: int, margin: float = 0.1) -> SimScenario:
    """A loading area: into the pocket beside the shovel, reversing along a straight approach,
    while a light vehicle (5 m x 2.5 m) crosses the lane ahead of the truck once."""
    check_seed(seed)
    area = scenarios.pocket(seed, margin=margin)
    r = area.resolution
    rng = np.random.default_rng([seed, 31])
    start = area.start
    # Across the lane 30 m ahead, early: done before the truck, accelerating from rest, comes
    # within its braking distance; it is seen on the way and planned round or waited for.
    cross_x = start[0] + 30.0 * math.cos(start[2])
    cross_y = start[1] + 30.0 * math.sin(start[2])
    t_cross, speed = rng.uniform(0.0, 1.5), rng.uniform(5.0, 6.0)
    base = area.grid

    def truth(t: float) -> NDArray[np.bool_]:
        # It drives 30 m across the lane, perpendicular to the truck's heading.
        along = (t - t_cross) * speed - 15.0
        if not -15.0 <= along <= 15.0:
            return base
        grid = base.copy()
        nx, ny = -math.sin(start[2]), math.cos(start[2])
        cx, cy = cross_x + along * nx, cross_y + along * ny
        rows, cols = grid.shape
        rr, cc = np.ogrid[:rows, :cols]
        u = (cc * r - cx) * nx + (rr * r - cy) * ny
        w = (cc * r - cx) * math.cos(start[2]) + (rr * r - cy) * math.sin(start[2])
        grid |= (np.abs(u) <= 2.5) & (np.abs(w) <= 1.25)
        return np.asarray(grid, dtype=np.bool_)

    config = area.config(footprint_margin=margin)
    return SimScenario(f"pocket{seed}", seed, base, truth, True, start, area.goal, config, 300.0)
