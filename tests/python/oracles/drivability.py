"""What a kinematic plan must be, checked from scratch on the returned samples: the footprint
by brute force, the curvature from the samples' geometry, the ends, the straight approach."""

import math

import numpy as np

import bevplan
from bevplan.processing.verified_smoothing import segments
from oracles.footprint_reference import ReferenceFootprint
from oracles.shape_reference import menger_curvature


def drivability_problems(
    planner: bevplan.Planner,
    plan: bevplan.Plan,
    start,
    goal,
    tolerance: tuple[float, float] | None = None,
) -> list[str]:
    """The checks of the issue, written here from scratch on the returned samples only;
    ``tolerance`` (metres, degrees) defaults to the planner's configured goal tolerances."""
    traj = plan.trajectory
    config = planner.config
    problems = []
    step = np.hypot(np.diff(traj.x), np.diff(traj.y))
    if step.max() > 0.1 + 1e-9:
        problems.append(f"samples {step.max():.3f} m apart")
    reference = ReferenceFootprint(
        planner.grid.astype(bool),
        config.resolution,
        config.vehicle,
        config.kinematic.footprint_margin,
    )
    if reference.trajectory_collides(traj.poses):
        problems.append("footprint collides between or at samples")
    limit = 1.0 / config.vehicle.min_turning_radius
    for part in segments(traj.direction):
        kappa = menger_curvature(traj.x[part], traj.y[part])
        if len(kappa) and kappa.max() > limit * (1 + 1e-3):
            problems.append(f"sampled curvature {kappa.max():.4f} > {limit:.4f}")
    if np.abs(traj.curvature).max() > limit * (1 + 1e-3):
        problems.append("reported curvature above the limit")
    turn = np.abs(np.angle(np.exp(1j * np.diff(traj.yaw))))
    if np.any(turn > step * limit * (1 + 1e-3) + 1e-6):
        problems.append("heading jumps")
    k = config.kinematic
    position, heading = tolerance or (k.goal_position_tolerance, k.goal_heading_tolerance_deg)
    for (x, y, yaw), i, tol, deg in (
        (start, 0, 1e-3, math.degrees(1e-3)),
        (goal, -1, position, heading),
    ):
        if math.hypot(traj.x[i] - x, traj.y[i] - y) > tol + 1e-9:
            problems.append(
                f"end {i} position off by {math.hypot(traj.x[i] - x, traj.y[i] - y):.3f} m"
            )
        if abs(np.angle(np.exp(1j * (traj.yaw[i] - yaw)))) > math.radians(deg) + 1e-9:
            problems.append(f"end {i} heading off")
    return problems


def grid_pose(scenario, which: str):
    row, col, yaw = getattr(scenario, f"{which}_pose")
    return (col * scenario.resolution, row * scenario.resolution, yaw)


def tail_is_straight(traj: bevplan.Trajectory, length: float, direction: int) -> None:
    first = int(np.searchsorted(traj.s, traj.s[-1] - length - 1e-6))
    assert traj.s[-1] - traj.s[first] >= length - 1e-3
    assert np.all(traj.direction[first + 1 :] == direction)
    # The curvature is the wheels': they finish straightening over the approach's first interval
    # (a smoothed stretch meets it within 1e-3 rad of its heading), and are straight after it.
    assert np.abs(traj.curvature[first + 2 :]).max() <= 1e-9
    heading = traj.yaw[-1] + (math.pi if direction < 0 else 0.0)
    offsets = -(traj.x[first:] - traj.x[-1]) * math.sin(heading) + (
        traj.y[first:] - traj.y[-1]
    ) * math.cos(heading)
    assert np.abs(offsets).max() <= 1e-6
    # Driven in `direction`: each step moves along the heading (forward) or against it.
    steps = np.diff(np.column_stack([traj.x[first:], traj.y[first:]]), axis=0)
    along = steps @ np.array([math.cos(traj.yaw[-1]), math.sin(traj.yaw[-1])])
    assert np.all(along * direction > 0)
