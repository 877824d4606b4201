"""Smoothing that keeps a kinematic path drivable: a B-spline per forward/reverse segment (the
straight approach onto the goal kept as it is), verified (curvature within 1/R, the footprint
collision-free along the continuous motion, heading continuous, end poses and approach kept)
before it is returned; smooth less on failure; finally the raw path."""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from .angles import wrap
from .smoothing import bspline, factors
from .trajectory import Trajectory, arc_length

#: Largest gap between checked samples (m), as the footprint definition requires.
CHECK_SPACING = 0.1
#: Samples are laid this far apart so that no gap exceeds CHECK_SPACING.
SAMPLE_SPACING = 0.08
#: Relative slack on the curvature limit (numerical noise of the samples).
CURVATURE_SLACK = 1e-4
#: Smoothing factors tried before interpolation (see smoothing.factors).
RETRIES = 4
#: Weight of the two pinned points at either end of a stretch (smoothing.bspline).
END_WEIGHT = 1.0e4

Collides = Callable[[NDArray[np.float64]], NDArray[np.bool_]]


@dataclasses.dataclass(frozen=True)
class Endpoints:
    """Where the trajectory must start and end, how closely, and its straight approach."""

    start: tuple[float, float, float]
    goal: tuple[float, float, float]
    position_tolerance: float
    heading_tolerance: float  # radians
    approach_length: float = 0.0
    approach_direction: int = 1


#: Slack (m) on the straightness and length of the approach: numerical noise of the samples.
APPROACH_SLACK = 1e-6


def menger_curvature(x: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.float64]:
    """Curvature of the circle through each three consecutive samples (0 where degenerate)."""
    if len(x) < 3:
        return np.zeros(0)
    ax, ay = x[:-2], y[:-2]
    bx, by = x[1:-1], y[1:-1]
    cx, cy = x[2:], y[2:]
    cross = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    denominator = (
        np.hypot(bx - ax, by - ay) * np.hypot(cx - bx, cy - by) * np.hypot(cx - ax, cy - ay)
    )
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(denominator > 1e-15, 2.0 * np.abs(cross) / denominator, 0.0)


def segments(direction: NDArray[np.int8]) -> list[slice]:
    """Index ranges of constant direction; neighbouring ranges share the cusp sample."""
    cuts = np.flatnonzero(np.diff(direction) != 0) + 1
    bounds = [0, *cuts.tolist(), len(direction)]
    return [
        slice(max(a - 1, 0) if i else a, b) for i, (a, b) in enumerate(zip(bounds[:-1], bounds[1:]))
    ]


def approach_start_index(traj: Trajectory, length: float) -> int:
    """Index of the sample where the last ``length`` metres begin."""
    return int(min(np.searchsorted(traj.s, traj.s[-1] - length - APPROACH_SLACK), len(traj) - 1))


def approach_problem(traj: Trajectory, goal: Endpoints) -> str | None:
    """None when the trajectory ends with the straight approach the goal asks for."""
    if goal.approach_length <= 0:
        return None
    first = approach_start_index(traj, goal.approach_length)
    if traj.s[-1] - traj.s[first] < goal.approach_length - 1e-3:
        return "the trajectory is shorter than the approach"
    # The samples from the approach start on: one direction, on the line through the last one.
    part = slice(first, len(traj))
    if np.any(traj.direction[part][1:] != goal.approach_direction):
        return "the approach is not driven in the asked direction"
    heading = traj.yaw[-1] + (np.pi if goal.approach_direction < 0 else 0.0)
    offsets = -(traj.x[part] - traj.x[-1]) * math.sin(heading) + (
        traj.y[part] - traj.y[-1]
    ) * math.cos(heading)
    # The first sample joins the approach to what comes before: its heading is that curve's.
    turns = np.abs(wrap(traj.yaw[first + 1 :] - traj.yaw[-1]))
    if np.abs(offsets).max() > APPROACH_SLACK or (len(turns) and turns.max() > 1e-6):
        return f"the approach bends ({np.abs(offsets).max():.2e} m off its line)"
    return None


def check(
    traj: Trajectory, collides: Collides, max_curvature: float, goal: Endpoints
) -> str | None:
    """None when the trajectory is drivable, else the first reason it is not."""
    if len(traj) == 0:
        return "empty trajectory"
    limit = max_curvature * (1 + CURVATURE_SLACK)
    steps = np.hypot(np.diff(traj.x), np.diff(traj.y))
    if len(steps) and steps.max() > CHECK_SPACING + 1e-9:
        return f"samples {steps.max():.3f} m apart (more than {CHECK_SPACING} m)"
    if np.abs(traj.curvature).max() > limit:
        return (
            f"curvature {np.abs(traj.curvature).max():.4f} 1/m above the limit {max_curvature:.4f}"
        )
    for part in segments(traj.direction):
        menger = menger_curvature(traj.x[part], traj.y[part])
        if len(menger) and menger.max() > limit + 1e-9:
            return f"sampled curvature {menger.max():.4f} 1/m above the limit {max_curvature:.4f}"
    turn = np.abs(wrap(np.diff(traj.yaw)))
    allowed = 2 * np.arcsin(np.minimum(1.0, steps * limit / 2)) + 1e-6
    if len(turn) and np.any(turn > allowed):
        i = int(np.argmax(turn - allowed))
        return f"heading jumps {math.degrees(turn[i]):.2f} deg between samples {i} and {i + 1}"
    sx, sy, syaw = goal.start
    if math.hypot(traj.x[0] - sx, traj.y[0] - sy) > 1e-3 or abs(wrap(traj.yaw[0] - syaw)) > 1e-3:
        return "the trajectory does not start at the start pose"
    gx, gy, gyaw = goal.goal
    if (
        math.hypot(traj.x[-1] - gx, traj.y[-1] - gy) > goal.position_tolerance + 1e-9
        or abs(wrap(traj.yaw[-1] - gyaw)) > goal.heading_tolerance + 1e-9
    ):
        return "the trajectory does not end at the goal pose"
    reason = approach_problem(traj, goal)
    if reason is not None:
        return reason
    hits = collides(traj.poses)
    if hits.any():
        return f"footprint collides at or after {int(hits.sum())} samples"
    return None


def _smooth_segment(
    x: NDArray[np.float64], y: NDArray[np.float64], direction: int, smoothing: float
) -> Trajectory | None:
    """One forward or reverse stretch as a cubic B-spline whose two end points on either side
    are pinned (end positions and headings kept); None when too short."""
    keep = np.concatenate([[True], np.hypot(np.diff(x), np.diff(y)) > 1e-9])
    x, y = x[keep], y[keep]
    if len(x) < 6:
        return None
    geometric = bspline(
        np.column_stack([x, y]),
        smoothing,
        SAMPLE_SPACING,
        pinned=2,
        end_weight=END_WEIGHT,
        minimum_samples=4,
    )
    px = geometric.x
    if direction > 0:
        return dataclasses.replace(geometric, direction=np.ones(len(px), dtype=np.int8))
    # Reversing: the body faces against the direction of travel, and the steering curvature
    # (yaw change per signed metre) is minus the path's.
    return dataclasses.replace(
        geometric,
        yaw=np.asarray(wrap(geometric.yaw + np.pi)),
        curvature=-geometric.curvature,
        direction=np.full(len(px), -1, dtype=np.int8),
    )


def _slice(traj: Trajectory, part: slice) -> Trajectory:
    return Trajectory(
        x=traj.x[part],
        y=traj.y[part],
        yaw=traj.yaw[part],
        curvature=traj.curvature[part],
        s=traj.s[part],
        direction=traj.direction[part],
    )


def _join(parts: list[Trajectory]) -> Trajectory:
    """Consecutive pieces that share their end samples, as one trajectory."""
    first = parts[0]
    columns = {name: [getattr(first, name)] for name in ("x", "y", "yaw", "curvature", "direction")}
    for piece in parts[1:]:
        for name in columns:
            columns[name].append(getattr(piece, name)[1:])  # the shared sample once
    x, y = np.concatenate(columns["x"]), np.concatenate(columns["y"])
    return Trajectory(
        x=x,
        y=y,
        yaw=np.concatenate(columns["yaw"]),
        curvature=np.concatenate(columns["curvature"]),
        s=arc_length(x, y),
        direction=np.concatenate(columns["direction"]).astype(np.int8),
    )


def smooth(raw: Trajectory, smoothing: float, approach_length: float = 0.0) -> Trajectory:
    """Each segment smoothed (raw where too short), joined at the cusps; the last
    ``approach_length`` metres are kept as they are."""
    if approach_length > 0:
        cut = approach_start_index(raw, approach_length)
        if cut == 0:
            return raw
        return _join(
            [smooth(_slice(raw, slice(0, cut + 1)), smoothing), _slice(raw, slice(cut, None))]
        )
    parts: list[Trajectory] = []
    for part in segments(raw.direction):
        d = int(raw.direction[part][-1])
        piece = _smooth_segment(raw.x[part], raw.y[part], d, smoothing)
        if piece is None:
            piece = _slice(raw, part)
        parts.append(piece)
    return _join(parts)


@dataclasses.dataclass(frozen=True)
class DrivableResult:
    trajectory: Trajectory | None
    smoothing_factor: float | None  # None: the raw path was returned
    source: str  # "smoothed", "raw" or "none"
    attempts: list[str]  # why each rejected candidate failed
    timed_out: bool = False


def make_drivable(
    raw: Trajectory,
    smoothing: float,
    collides: Collides,
    max_curvature: float,
    goal: Endpoints,
    deadline: float,
) -> DrivableResult:
    """The smoothest verified trajectory: the configured factor, smaller ones, interpolation,
    then the raw kinematic path (feasible by construction, and verified too)."""
    attempts: list[str] = []
    for factor in factors(smoothing, RETRIES):
        if time.perf_counter() > deadline:
            return DrivableResult(None, None, "none", attempts, timed_out=True)
        candidate = smooth(raw, factor, goal.approach_length)
        reason = check(candidate, collides, max_curvature, goal)
        if reason is None:
            return DrivableResult(candidate, factor, "smoothed", attempts)
        attempts.append(f"s={factor:g}: {reason}")
    reason = check(raw, collides, max_curvature, goal)
    if reason is not None:  # the search guarantees the raw path; this guards the guarantee
        attempts.append(f"raw: {reason}")
        return DrivableResult(None, None, "none", attempts)
    return DrivableResult(raw, None, "raw", attempts)
