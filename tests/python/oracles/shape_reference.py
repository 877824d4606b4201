"""The verification's shape checks written with numpy, as the independent check of the core's
``shape_problem``: spacing, curvature as reported and as the samples bend, heading jumps."""

import math

import numpy as np
from numpy.typing import NDArray

from bevplan.angles import wrap
from bevplan.processing.verified_smoothing import CHECK_SPACING, CURVATURE_SLACK, segments
from bevplan.trajectory import Trajectory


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


def reference_shape_problem(traj: Trajectory, max_curvature: float) -> str | None:
    """None when the samples are close enough, within the curvature limit (as reported and as
    the samples themselves bend) and without a heading jump; else the first problem."""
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
    return None
