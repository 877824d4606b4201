"""The paper's clearance measure written out with numpy and scipy, as an independent check of
the planner's min_clearance_along: OpenCV's EDT (the planner's distance field) interpolated
bilinearly by scipy at every sample of the polyline, none skipped."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray
from scipy.ndimage import map_coordinates


def densify(points: NDArray[np.float64], max_step: float) -> NDArray[np.float64]:
    """The polyline through ``points`` resampled with at most ``max_step`` between samples."""
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if len(pts) < 2:
        return pts
    seg = np.diff(pts, axis=0)
    pieces = np.maximum(1, np.ceil(np.hypot(seg[:, 0], seg[:, 1]) / max_step)).astype(np.int64)
    owner = np.repeat(np.arange(len(seg)), pieces)  # segment of each new sample
    first = np.cumsum(pieces) - pieces
    t = (np.arange(owner.size) - first[owner] + 1) / pieces[owner]
    return np.vstack([pts[:1], pts[owner] + t[:, None] * seg[owner]])


def min_clearance(
    points: NDArray[np.float64], distance: NDArray[np.float32], resolution: float
) -> float:
    """Smallest interpolated distance (m) over samples at most resolution/2 apart."""
    samples = densify(points, resolution / 2.0)
    if len(samples) == 0:
        return math.inf
    coords = np.vstack([samples[:, 1] / resolution, samples[:, 0] / resolution])
    with np.errstate(invalid="ignore"):  # inf * 0 on a map without obstacles (all inf)
        values = map_coordinates(
            np.asarray(distance, dtype=np.float64), coords, order=1, mode="nearest"
        )
    if np.isnan(values).any() or np.isinf(values).all():
        return math.inf
    return float(values.min() * resolution)
