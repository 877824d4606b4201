"""Carrying a plan from the grid frame (x = col * r, y = row * r, y down) to the map frame."""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING

import numpy as np

from ..angles import wrap
from ..trajectory import Trajectory

if TYPE_CHECKING:
    from ..plan import Plan
    from .grid_map import GridMap


def to_map_frame(plan: Plan, grid_map: GridMap) -> Plan:
    """The same plan with points, poses and trajectories in ``grid_map``'s frame. The grid
    frame's y axis points down the image, so headings mirror (yaw -> origin_yaw - yaw) and
    curvature and steering change sign; times and speeds stay as they are."""
    points = grid_map.grid_to_world_points(plan.points)
    poses = plan.poses
    if len(poses):
        xy = grid_map.grid_to_world_points(poses[:, :2])
        poses = np.column_stack([xy, wrap(grid_map.origin[2] - poses[:, 2])])

    def to_frame(trajectory: Trajectory) -> Trajectory:
        xy = grid_map.grid_to_world_points(trajectory.points)
        return Trajectory(
            x=xy[:, 0],
            y=xy[:, 1],
            yaw=wrap(grid_map.origin[2] - trajectory.yaw),
            curvature=-trajectory.curvature,
            s=trajectory.s,
            direction=trajectory.direction,
            t=trajectory.t,
            v=trajectory.v,
            steering=None if trajectory.steering is None else -trajectory.steering,
        )

    return dataclasses.replace(
        plan,
        points=points,
        poses=poses,
        raw_path=None if plan.raw_path is None else to_frame(plan.raw_path),
        derived=plan.derived.mapped(to_frame),
    )
