"""An independent check of a timed trajectory, written from the rules: every rule recomputed
from the samples alone (the curvature from the headings, not the reported value)."""

from __future__ import annotations

import math

import numpy as np

import bevplan

#: Relative slack on the limits: numerical noise of the samples.
SLACK = 1e-6


def _wrap(a: np.ndarray) -> np.ndarray:
    return (a + np.pi) % (2 * np.pi) - np.pi


def stretches(step: np.ndarray) -> list[tuple[int, int]]:
    """Runs of samples joined by intervals of nonzero length: [first, last] each."""
    out, first = [], 0
    for i, ds in enumerate(step):
        if ds == 0.0:
            if i > first:
                out.append((first, i))
            first = i + 1
    if len(step) > first:
        out.append((first, len(step)))
    return out


def steering_from_headings(traj: bevplan.Trajectory, wheelbase: float) -> np.ndarray:
    """The wheel angle at each sample, from the heading change over the arc length on either
    side, per signed metre (one-sided at the ends of each run)."""
    x, y, yaw, d = traj.x, traj.y, traj.yaw, traj.direction
    step = np.hypot(np.diff(x), np.diff(y))
    delta = np.full(len(traj), np.nan)
    for first, last in stretches(step):
        for i in range(first, last + 1):
            a, b = max(i - 1, first), min(i + 1, last)
            metres = step[a:b].sum()
            turn = float(_wrap(np.array(yaw[b] - yaw[a])))
            curvature = turn / (d[last] * metres) if metres > 0 else 0.0
            delta[i] = math.atan(wheelbase * curvature)
    return delta


def timing_problems(traj: bevplan.Trajectory, vehicle: bevplan.VehicleConfig) -> list[str]:
    """Each rule a timed trajectory must keep, checked; the list of those it breaks."""
    problems: list[str] = []
    t, v, d = traj.t, traj.v, traj.direction
    if t is None or v is None:
        return ["not timed"]
    step = np.hypot(np.diff(traj.x), np.diff(traj.y))
    dt = np.diff(t)
    if t[0] != 0.0 or np.any(dt < 0):
        problems.append("time does not start at 0 or runs backwards")
    if v[0] != 0.0 or v[-1] != 0.0 or np.any(v < 0):
        problems.append("not at rest at both ends, or a negative speed")
    moving = step > 0
    # Constant acceleration: each interval's length is the mean speed times its duration.
    if np.any(np.abs(step - 0.5 * (v[:-1] + v[1:]) * dt)[moving] > SLACK * (1 + step[moving])):
        problems.append("an interval's length is not its mean speed times its duration")
    top = np.where(d > 0, vehicle.max_speed, vehicle.max_reverse_speed)
    if np.any(v > top * (1 + SLACK)):
        problems.append("faster than the speed cap of its gear")
    with np.errstate(divide="ignore", invalid="ignore"):
        accel = np.where(dt > 0, np.diff(v) / dt, 0.0)
    if np.any(accel > vehicle.max_acceleration * (1 + SLACK) + SLACK):
        problems.append(f"accelerates at {accel.max():.3f} m/s²")
    if np.any(-accel > vehicle.max_deceleration * (1 + SLACK) + SLACK):
        problems.append(f"brakes at {-accel.min():.3f} m/s²")
    delta = steering_from_headings(traj, vehicle.wheelbase)
    curvature = np.tan(delta) / vehicle.wheelbase
    if np.any(v**2 * np.abs(curvature) > vehicle.max_lateral_acceleration * (1 + SLACK) + SLACK):
        problems.append("lateral acceleration above the limit")
    rate = math.radians(vehicle.max_steering_rate_deg)
    if np.any(np.abs(np.diff(delta)) > rate * dt * (1 + SLACK) + 1e-9):
        problems.append("the wheels turn faster than the steering rate")
    # A change of gear happens standing, for gear_change_time at least; standing means v = 0.
    standing = ~moving
    if np.any((v[:-1][standing] != 0) | (v[1:][standing] != 0)):
        problems.append("a stand with a speed")
    changes = np.flatnonzero(np.diff(d) != 0)
    for i in changes:
        if moving[i] or dt[i] < vehicle.gear_change_time * (1 - SLACK):
            problems.append(f"a change of gear at sample {i} not standing for gear_change_time")
    if np.any(np.abs(delta - traj.steering) > 1e-6):
        problems.append("the reported steering is not the headings'")
    return problems
