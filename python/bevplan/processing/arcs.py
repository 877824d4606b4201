"""Driving the bicycle model's arcs in Python: the pose after a motion, and a manoeuvre of
several motions sampled as poses (the same geometry as the C++ ``bevplan::drive``)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray


def drive(pose: Sequence[float], curvature: float, distance: float) -> tuple[float, float, float]:
    """The pose after driving ``distance`` metres (negative: reverse) on ``curvature``."""
    x, y, yaw = (float(v) for v in pose)
    end_yaw = yaw + curvature * distance
    if abs(curvature) < 1e-12:
        return x + distance * math.cos(yaw), y + distance * math.sin(yaw), end_yaw
    return (
        x + (math.sin(end_yaw) - math.sin(yaw)) / curvature,
        y - (math.cos(end_yaw) - math.cos(yaw)) / curvature,
        end_yaw,
    )


def drive_segments(
    start: Sequence[float], segments: Sequence[tuple[float, float]], step: float = 0.1
) -> NDArray[np.float64]:
    """Poses (N x 3) along the motions ``(curvature, signed distance)`` from ``start``, at most
    ``step`` metres apart, both ends included."""
    poses = [tuple(float(v) for v in start)]
    for curvature, distance in segments:
        origin = poses[-1]
        pieces = max(1, math.ceil(abs(distance) / step))
        poses.extend(drive(origin, curvature, distance * i / pieces) for i in range(1, pieces + 1))
    return np.asarray(poses, dtype=np.float64)
