"""A closed-loop run as a ROS 2 bag (``bevplan sim --bag``), and a recording replayed through
the rolling planner (``bevplan replay``): grids and poses in, plans and footprints out."""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ..config import PlannerConfig
from ..goal import Goal
from ..io import bags
from ..maps.grid_map import GridMap
from ..rolling import RollingOptions, RollingPlanner, RollingStep, VehicleState
from ..sim.closed_loop import RunResult
from ..trajectory import Trajectory


def _frame(grid: NDArray[np.bool_], resolution: float) -> GridMap:
    """The simulator's grid as a map: the grid frame mirrored into ROS's, y up."""
    return GridMap(occupancy=grid, resolution=resolution)


def body_corners(pose: Sequence[float], config: PlannerConfig) -> NDArray[np.float64]:
    """The truck's body (no margin) at a pose, as 4 x 2 corners."""
    return config.vehicle.body().corners(pose)


def write_run(result: RunResult, path: str | Path) -> Path:
    """The run in the map frame: what the sensor gave, the truth, the truck's pose and body at
    every cycle, the goal, and each plan."""
    scenario = result.scenario
    r = scenario.config.resolution
    frame = _frame(scenario.prior, r)
    to_map = frame.grid_to_world_points
    steps = {round(t, 6): step for t, step in result.steps}
    with bags.BagWriter(path) as bag:
        gx, gy = to_map(np.array([scenario.goal.pose[:2]]))[0]
        bag.pose(bags.GOAL_TOPIC, 0, (gx, gy, -scenario.goal.pose[2]))
        for n, (t, grid) in enumerate(result.grids):
            stamp = int(round(t * 1e9))
            bag.grid(bags.GRID_TOPIC, stamp, _frame(grid, r))
            if n == 0 or scenario.moving:
                bag.grid(bags.TRUTH_TOPIC, stamp, _frame(scenario.truth(t), r))
            k = min(int(np.searchsorted(result.times, t)), len(result.poses) - 1)
            x, y = to_map(result.poses[k : k + 1, :2])[0]
            yaw = -float(result.poses[k, 2])
            bag.odometry(bags.POSE_TOPIC, stamp, (x, y, yaw), _speed(result, k))
            bag.footprint(
                bags.FOOTPRINT_TOPIC, stamp, to_map(body_corners(result.poses[k], scenario.config))
            )
            step = steps.get(round(t, 6))
            if step is not None and step.trajectory is not None:
                xy = to_map(step.trajectory.points)
                bag.plan(bags.PLAN_TOPIC, stamp, np.column_stack([xy, -step.trajectory.yaw]))
    return Path(path)


def _speed(result: RunResult, k: int) -> float:
    """The truck's speed along its heading at physics step k, signed: < 0 in reverse."""
    if k + 1 >= len(result.poses):
        return 0.0
    dx, dy = result.poses[k + 1, :2] - result.poses[k, :2]
    yaw = result.poses[k, 2]
    along = dx * np.cos(yaw) + dy * np.sin(yaw)
    return float(along / (result.times[k + 1] - result.times[k]))


@dataclasses.dataclass(frozen=True)
class ReplayedCycle:
    stamp: int
    step: RollingStep


def replay(
    path: str | Path,
    config: PlannerConfig,
    goal: Goal | None,
    map_topic: str = bags.GRID_TOPIC,
    pose_topic: str = bags.POSE_TOPIC,
    out: str | Path | None = None,
    realtime: bool = False,
    options: RollingOptions | None = None,
) -> list[ReplayedCycle]:
    """Every recorded grid with the latest pose at or before it through a RollingPlanner (as
    fast as it can, or at the recording's pace); the plans and footprints written to ``out``."""
    grids = bags.read_grids(path, map_topic)
    poses = bags.read_poses(path, pose_topic)
    if goal is None:
        goal = Goal(bags.read_poses(path, bags.GOAL_TOPIC)[-1].pose)
    config = config.replace(resolution=grids[0][1].resolution)
    planner = RollingPlanner(config, goal, options)
    stamps = np.array([p.stamp for p in poses])
    cycles: list[ReplayedCycle] = []
    writer = bags.BagWriter(out) if out is not None else None
    start, first = time.perf_counter(), grids[0][0]
    try:
        for stamp, grid in grids:
            if realtime:
                time.sleep(max(0.0, (stamp - first) / 1e9 - (time.perf_counter() - start)))
            k = max(0, int(np.searchsorted(stamps, stamp, side="right")) - 1)
            p = poses[k]
            state = VehicleState(*p.pose, abs(p.speed), 0.0, -1 if p.speed < 0 else 1)
            step = planner.update(grid, state, stamp / 1e9)
            cycles.append(ReplayedCycle(stamp, step))
            if writer is not None:
                writer.grid(bags.GRID_TOPIC, stamp, grid)
                writer.footprint(bags.FOOTPRINT_TOPIC, stamp, body_corners(p.pose, config))
                if step.trajectory is not None:
                    writer.plan(bags.PLAN_TOPIC, stamp, _map_poses(step.trajectory))
    finally:
        if writer is not None:
            writer.close()
    return cycles


def _map_poses(trajectory: Trajectory) -> NDArray[np.float64]:
    return np.column_stack([trajectory.x, trajectory.y, trajectory.yaw])
