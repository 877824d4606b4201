"""One closed-loop run: the sensor's grid to the rolling planner at 10 Hz, the tracker and the
truck at 50 Hz, the true body checked against the truth along every step of its motion."""

from __future__ import annotations

import dataclasses
import math
import time
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from .._core import RollingEvent
from ..config import KinematicConfig
from ..planner import Planner
from ..rolling import RollingOptions, RollingPlanner, RollingStep, VehicleState
from ..trajectory import Trajectory
from .metrics import RunMetrics, percentile
from .scenario import SimScenario
from .sensor import Sensor
from .tracker import PurePursuit, RearWheelFeedback
from .truck import TruckModel

CYCLE = 0.1  # s between planner updates: 10 Hz
PHYSICS = 0.02  # s a physics step


@dataclasses.dataclass
class RunResult:
    """The metrics, and what the figure and the bag need: the truck's poses and times, every
    step's event, and the trajectories as planned."""

    metrics: RunMetrics
    times: NDArray[np.float64]
    poses: NDArray[np.float64]  # N x 3, the truck at each physics step
    steps: list[tuple[float, RollingStep]]
    grids: list[tuple[float, NDArray[np.bool_]]]  # what the sensor gave, a few a second
    scenario: SimScenario


def _truth_checker(scenario: SimScenario, grid: NDArray[np.bool_]) -> Planner:
    """The true body, no margin, on the truth."""
    config = scenario.config.replace(
        kinematic=KinematicConfig(footprint_margin=0.0, allow_reverse=True)
    )
    return Planner(grid, config)


class Loop(Protocol):
    """What drives the truck: a RollingPlanner, or a baseline loop a benchmark compares."""

    def update(self, grid: NDArray[np.bool_], state: VehicleState, now: float) -> RollingStep: ...


def run(
    scenario: SimScenario,
    options: RollingOptions | None = None,
    sensor: Sensor | None = None,
    keep_grids_every: float = 0.0,
    loop: Loop | None = None,
    tracker: RearWheelFeedback | PurePursuit | None = None,
) -> RunResult:
    """Drives the scenario until the planner says ARRIVED or the time limit passes; ``loop``
    replaces the RollingPlanner (with ``options``) that plans by default, ``tracker`` the
    rear-wheel-feedback tracker."""
    r = scenario.config.resolution
    sensor = sensor or Sensor(r)
    planner = loop if loop is not None else RollingPlanner(scenario.config, scenario.goal, options)
    truck = TruckModel(scenario.vehicle, *scenario.start)
    tracker = tracker or RearWheelFeedback(scenario.vehicle)
    truth = scenario.truth(0.0)
    checker = _truth_checker(scenario, truth)
    trajectory: Trajectory | None = None
    steps: list[tuple[float, RollingStep]] = []
    grids: list[tuple[float, NDArray[np.bool_]]] = []
    wall: list[float] = []
    times, poses, lateral, accel = [0.0], [truck.pose], [0.0], [0.0]
    collisions, clearance, stopped, arrived_at = 0, math.inf, 0.0, math.nan
    t, next_cycle, next_grid = 0.0, 0.0, 0.0
    while t < scenario.time_limit:
        if t >= next_cycle - 1e-9:
            if scenario.moving:
                truth = scenario.truth(t)
                checker = _truth_checker(scenario, truth)
            grid = sensor.sense(truth, scenario.prior, truck.x, truck.y)
            if keep_grids_every > 0 and t >= next_grid:
                grids.append((t, grid))
                next_grid = t + keep_grids_every
            t0 = time.perf_counter()
            step = planner.update(grid, truck.state, t)
            wall.append(time.perf_counter() - t0)
            steps.append((t, step))
            if step.trajectory is not None:
                trajectory = step.trajectory
            clearance = min(clearance, float(checker.footprint_clearance([truck.pose])[0]))
            next_cycle += CYCLE
            if step.event is RollingEvent.ARRIVED:
                arrived_at = t
                break
        command = tracker.command(trajectory, truck, t)
        before = truck.pose
        truck.step(PHYSICS, command.speed, command.direction, command.steering)
        t += PHYSICS
        if checker.footprint_motion_collides([before, truck.pose])[0]:
            collisions += 1
        if truck.v < 0.05:
            stopped += PHYSICS
        times.append(t)
        poses.append(truck.pose)
        lateral.append(command.lateral_error)
        accel.append(truck.acceleration)
    metrics = _metrics(
        scenario,
        steps,
        wall,
        np.array(times),
        np.array(poses),
        lateral,
        accel,
        collisions,
        clearance,
        stopped,
        arrived_at,
    )
    return RunResult(metrics, np.array(times), np.array(poses), steps, grids, scenario)


def _flips(steps: list[tuple[float, RollingStep]]) -> tuple[int, int]:
    """Improvements adopted, and those among them that go back to the path before the last
    one (its end of the first 20 m within 0.5 m of it): A -> B -> A."""
    adopted = [s for _, s in steps if s.reason.startswith("a path ")]
    flips = 0
    for a, _b, c in zip(adopted, adopted[1:], adopted[2:]):
        if a.trajectory is None or c.trajectory is None:
            continue
        pa = (
            np.interp(20.0, a.trajectory.s, a.trajectory.x),
            np.interp(20.0, a.trajectory.s, a.trajectory.y),
        )
        pc = (
            np.interp(20.0, c.trajectory.s, c.trajectory.x),
            np.interp(20.0, c.trajectory.s, c.trajectory.y),
        )
        flips += math.hypot(pa[0] - pc[0], pa[1] - pc[1]) < 0.5
    return len(adopted), flips


def _metrics(
    scenario: SimScenario,
    steps: list[tuple[float, RollingStep]],
    wall: list[float],
    times: NDArray[np.float64],
    poses: NDArray[np.float64],
    lateral: list[float],
    accel: list[float],
    collisions: int,
    clearance: float,
    stopped: float,
    arrived_at: float,
) -> RunMetrics:
    events = [s.event for _, s in steps]
    improvements, flips = _flips(steps)
    yaw_rate = np.gradient(np.unwrap(poses[:, 2]), times) if len(times) > 2 else np.zeros(1)
    speed = np.hypot(*np.gradient(poses[:, :2], times, axis=0).T) if len(times) > 2 else np.zeros(1)
    jerk = np.abs(np.diff(accel)) / PHYSICS if len(accel) > 1 else np.zeros(1)
    return RunMetrics(
        scenario=scenario.name,
        seed=scenario.seed,
        arrived=not math.isnan(arrived_at),
        time_to_goal=arrived_at,
        collisions=collisions,
        min_clearance=clearance,
        replans=max(0, events.count(RollingEvent.REPLANNED) - 1),
        improvements=improvements,
        flips=flips,
        stopping_cycles=events.count(RollingEvent.STOPPING),
        cycle_p50=percentile(wall, 50),
        cycle_p99=percentile(wall, 99),
        cycle_max=max(wall, default=math.nan),
        time_stopped=stopped,
        tracking_error_max=float(np.max(np.abs(lateral))),
        tracking_error_mean=float(np.mean(np.abs(lateral))),
        lateral_acceleration_max=float(np.max(np.abs(speed * yaw_rate))),
        jerk_max=float(np.max(jerk)),
    )
