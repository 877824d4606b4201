"""Cubic B-spline smoothing (the paper's section 2.5): the fit and its sampling, the schedule of
smoothing factors tried, and the grid profiles' smoothing kept in free space. The kinematic
profile's smoothing (verified_smoothing) fits its curves here too."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any, cast

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import splev, splprep

from .. import _core
from ..trajectory import Trajectory, arc_length, sample_count

#: Each retry divides the smoothing factor by this, before the last try at interpolation (s = 0).
SHRINK = 4.0
#: The grid profiles' retries before interpolation.
RETRIES = 5
#: Weight of the pinned points at either end in the fit, relative to 1 for the others: the
#: curve's residual there is at most sqrt(s) / END_WEIGHT.
END_WEIGHT = 1000.0
#: Samples of a grid trajectory at the least: the speed profile gives a run of a single interval
#: the midpoint of its chord, a point that neither the curve nor the path need pass through.
MIN_SAMPLES = 3
#: Longer paths are not fitted (splprep's time grows faster than the number of points): they
#: are returned resampled, as the path itself.
MAX_SPLINE_POINTS = 50_000


def distinct_points(points: NDArray[np.float64]) -> NDArray[np.float64]:
    """Drop consecutive duplicates (splprep rejects them)."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if len(points) < 2:
        return points
    keep = np.concatenate([[True], np.any(np.diff(points, axis=0) != 0, axis=1)])
    return np.asarray(points[keep], dtype=np.float64)


def fit_bspline(
    coords: list[NDArray[np.float64]], weights: NDArray[np.float64], smoothing: float, degree: int
) -> tuple[Any, ...]:
    """``scipy.interpolate.splprep``'s (t, c, k), accepting a fit whose iterations stopped short
    of fp = s (FITPACK's ier 1-3, which splprep would report as a RuntimeWarning): it is still a
    smoothing spline through the points, and every caller verifies the curve it samples. Bad
    input (ier >= 10) raises ValueError."""
    (tck, _u), _fp, ier, message = splprep(
        coords, w=weights, s=smoothing, k=degree, full_output=True
    )
    if ier > 3:
        raise ValueError(f"B-spline fit failed: {message}")
    return cast(tuple[Any, ...], tck)


def factors(smoothing: float, retries: int) -> list[float]:
    """The smoothing factors tried in turn: ``smoothing``, each retry SHRINK times less, then
    interpolation (0)."""
    return [*(smoothing / SHRINK**i for i in range(retries + 1) if smoothing > 0), 0.0]


def bspline(
    points: NDArray[np.float64],
    smoothing: float,
    spacing: float,
    pinned: int = 1,
    end_weight: float = END_WEIGHT,
    minimum_samples: int = 2,
) -> Trajectory:
    """B-spline through ``points`` (degree 3, or less for short paths) sampled every ~spacing m.
    The first and last ``pinned`` points get ``end_weight``: one pins the ends' positions, two
    their headings too, while the interior is smoothed."""
    pts = distinct_points(points)
    if len(pts) == 1:
        zero = np.zeros(1)
        return Trajectory(
            x=pts[:, 0].copy(), y=pts[:, 1].copy(), yaw=zero, curvature=zero.copy(), s=zero.copy()
        )
    degree = min(3, len(pts) - 1)
    weights = np.ones(len(pts))
    weights[:pinned] = weights[-pinned:] = end_weight
    tck = fit_bspline([pts[:, 0], pts[:, 1]], weights, smoothing, degree)
    length = float(arc_length(pts[:, 0], pts[:, 1])[-1])
    u = np.linspace(0.0, 1.0, sample_count(length, spacing, minimum_samples))
    x, y = (np.asarray(v) for v in splev(u, tck))
    dx, dy = (np.asarray(v) for v in splev(u, tck, der=1))
    if degree >= 2:
        ddx, ddy = (np.asarray(v) for v in splev(u, tck, der=2))
    else:
        ddx = ddy = np.zeros_like(x)
    return Trajectory.from_samples(x, y, dx, dy, ddx, ddy)


def polyline(points: NDArray[np.float64], spacing: float) -> Trajectory:
    """The discrete path itself, resampled, its corners among the samples: every motion between
    samples lies on one of the path's segments, so the trajectory is free wherever the path is.
    """
    pts = distinct_points(points)
    s_nodes = arc_length(pts[:, 0], pts[:, 1])
    n = sample_count(float(s_nodes[-1]), spacing, MIN_SAMPLES) if len(pts) > 1 else 1
    s = np.linspace(0.0, s_nodes[-1], n)
    if len(pts) > 2:
        # A sample a hair from a corner would leave a step too short to carry a heading.
        corners = s_nodes[1:-1]
        above = np.clip(np.searchsorted(corners, s), 0, len(corners) - 1)
        below = np.maximum(above - 1, 0)
        gap = np.minimum(np.abs(s - corners[above]), np.abs(s - corners[below]))
        keep = gap >= 1e-6 * spacing
        keep[[0, -1]] = True  # the path's ends
        s = np.union1d(s[keep], corners)
    x = np.interp(s, s_nodes, pts[:, 0])
    y = np.interp(s, s_nodes, pts[:, 1])
    if len(pts) == 1:
        zero = np.zeros(1)
        return Trajectory(x=x, y=y, yaw=zero, curvature=zero.copy(), s=zero.copy())
    # Heading of the segment each sample lies on; curvature from the heading change per metre.
    segment = np.clip(np.searchsorted(s_nodes, s, side="right") - 1, 0, len(pts) - 2)
    seg_yaw = np.arctan2(np.diff(pts[:, 1]), np.diff(pts[:, 0]))
    yaw = seg_yaw[segment]
    curvature = np.gradient(np.unwrap(yaw), s) if len(s) > 1 else np.zeros(len(s))
    return Trajectory(x=x, y=y, yaw=yaw, curvature=curvature, s=s)


def motions_free(traj: Trajectory, occupancy: NDArray[np.uint8], resolution: float) -> bool:
    """True when the point's straight motion between consecutive samples (its samples included)
    keeps off every obstacle cell inside the map: the core's point_motion_collides, which
    releases the GIL."""
    return not _core.point_motions_collide(occupancy, resolution, traj.points).any()


def _unchanged(trajectory: Trajectory) -> Trajectory:
    return trajectory


def smooth_in_free_space(
    points: NDArray[np.float64],
    occupancy: NDArray[np.uint8],
    resolution: float,
    smoothing: float,
    spacing: float,
    deadline: float = math.inf,
    finish: Callable[[Trajectory], Trajectory] = _unchanged,
) -> tuple[Trajectory, float | None]:
    """Smooth as much as ``smoothing`` allows while the point's motion between samples stays off
    every obstacle cell (``motions_free``).

    Returns the trajectory and the smoothing factor used: the configured one, a smaller one,
    0.0 (interpolation), or None when even interpolation left free space, or ``deadline``
    (time.perf_counter) passed before a fit was found, and the resampled discrete path (free
    wherever the path is: see ``polyline``) was returned instead. ``finish`` (the speed
    profile) is applied to each fit whose own motions are free, and its samples are checked,
    so that the samples checked are the samples returned; it must keep every sample it is
    given (see the loop).
    """
    if len(distinct_points(points)) > MAX_SPLINE_POINTS:
        return finish(polyline(points, spacing)), None
    for factor in factors(smoothing, RETRIES):
        if time.perf_counter() > deadline:
            break
        fitted = bspline(points, factor, spacing, minimum_samples=MIN_SAMPLES)
        # The finished samples hold every fitted one (the speed profile adds stops and
        # chords' midpoints, never moves a sample), so their motions cover the same chords: a
        # fit whose motions collide is refused before it is finished.
        if not motions_free(fitted, occupancy, resolution):
            continue
        traj = finish(fitted)
        if motions_free(traj, occupancy, resolution):
            return traj, factor
    return finish(polyline(points, spacing)), None
