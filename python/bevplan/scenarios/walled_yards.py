"""Open walled yards for a car: long walls from alternate sides that a path must swing wide
round, start and goal at the two ends facing any of the four ways. ``python_robotics()`` is the
scene of PythonRobotics' Hybrid A* demo; ``walled_yard(seed)`` makes variants of 50-80 m."""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._checks import check_seed
from ..config import PlannerConfig, Profile, VehicleConfig
from ..planner import Planner
from ._common import check_resolution, reversing_config

#: The demo's car: 4.3 m long, 2 m wide, a turning radius of 5.2 m.
CAR = VehicleConfig(
    length=4.3,
    width=2.0,
    wheelbase=3.0,
    rear_overhang=1.0,
    max_steer_deg=math.degrees(math.atan(3.0 / 5.2)),
)
#: Clearance (m) of the car's body at the start and the goal.
END_CLEARANCE = 1.5
#: Wall thickness in cells.
WALL_CELLS = 3
#: Draws of a random pose before a yard gives up on finding a clear one.
POSE_DRAWS = 10_000


@dataclasses.dataclass(frozen=True)
class WalledYard:
    """A yard in the grid frame (x = col * r, y = row * r, metres; yaw radians)."""

    name: str
    grid: NDArray[np.bool_]
    resolution: float
    start: tuple[float, float, float]
    goal: tuple[float, float, float]
    vehicle: VehicleConfig = CAR

    def config(self, **kinematic: Any) -> PlannerConfig:
        """The configuration these yards are made for: the car, reverse allowed."""
        return reversing_config(self.resolution, self.vehicle, **kinematic)


def _boxed(rows: int, cols: int) -> NDArray[np.bool_]:
    grid = np.zeros((rows, cols), dtype=bool)
    grid[:WALL_CELLS] = grid[-WALL_CELLS:] = True
    grid[:, :WALL_CELLS] = grid[:, -WALL_CELLS:] = True
    return grid


def python_robotics(resolution: float = 0.1) -> WalledYard:
    """PythonRobotics' scene: 62 m square, a wall from the bottom at x = 20 m up to y = 40 m and
    one from the top at x = 40 m down to y = 20 m; start (10, 10) facing north, goal (50, 50)
    facing south."""
    resolution = check_resolution(resolution)
    side = round(62.0 / resolution)
    grid = _boxed(side, side)
    wall = round(20.0 / resolution), round(40.0 / resolution)
    grid[: wall[1], wall[0] : wall[0] + WALL_CELLS] = True
    grid[wall[0] :, wall[1] : wall[1] + WALL_CELLS] = True
    return WalledYard(
        "python_robotics", grid, resolution, (10.0, 10.0, math.pi / 2), (50.0, 50.0, -math.pi / 2)
    )


def walled_yard(seed: int, resolution: float = 0.1) -> WalledYard:
    """A seeded yard of 50-80 m a side with two or three walls, each from alternate sides over
    60-75 % of the yard; the start lies before the first wall, the goal beyond the last."""
    check_seed(seed)
    resolution = check_resolution(resolution)
    rng = np.random.default_rng([seed, 3000])
    width, height = rng.uniform(50.0, 80.0, 2)
    rows, cols = round(height / resolution), round(width / resolution)
    grid = _boxed(rows, cols)
    count = int(rng.integers(2, 4))
    xs = (np.arange(1, count + 1) / (count + 1) + rng.uniform(-0.05, 0.05, count)) * width
    for i, x in enumerate(xs):
        col, length = round(x / resolution), round(rng.uniform(0.6, 0.75) * rows)
        band = slice(0, length) if i % 2 == 0 else slice(rows - length, rows)
        grid[band, col : col + WALL_CELLS] = True
    probe = Planner(
        grid, PlannerConfig(profile=Profile.KINEMATIC, resolution=resolution, vehicle=CAR)
    )

    def free_pose(x0: float, x1: float) -> tuple[float, float, float]:
        for _ in range(POSE_DRAWS):  # a yard is mostly open: one of the first few draws is clear
            yaw = rng.choice([0.0, math.pi / 2, math.pi, -math.pi / 2]) + rng.uniform(-0.3, 0.3)
            pose = (rng.uniform(x0, x1), rng.uniform(6.0, height - 6.0), float(yaw))
            if probe.footprint_clearance(np.array([pose]))[0] > END_CLEARANCE:
                return pose
        raise RuntimeError(f"no clear pose in yard {seed}")  # pragma: no cover

    start = free_pose(4.0, float(xs[0]) - 4.0)
    goal = free_pose(float(xs[-1]) + 4.0, width - 4.0)
    return WalledYard(f"yard{seed}", grid, resolution, start, goal)
