"""Metrics on crafted paths with known answers."""

import math

import numpy as np
import pytest

from bevplan import metrics
from bevplan.trajectory import Trajectory


def test_path_length() -> None:
    assert metrics.path_length(np.array([[0, 0], [3, 4], [3, 5.0]])) == pytest.approx(6.0)
    assert metrics.path_length(np.array([[1, 1.0]])) == 0.0


def test_min_clearance_along_a_wall() -> None:
    distance = np.tile(np.arange(10, dtype=np.float32)[:, None], (1, 20))  # d = row
    pts = np.array([[0.0, 0.3], [1.9, 0.3]])  # along row 3 at r = 0.1
    assert metrics.min_clearance(pts, distance, 0.1) == pytest.approx(0.3)
    # Between rows 2 and 3 the bilinear value is in between.
    assert metrics.min_clearance(
        np.array([[0.0, 0.25], [1.0, 0.25]]), distance, 0.1
    ) == pytest.approx(0.25)


def test_min_clearance_samples_finely_enough_to_see_a_dip() -> None:
    distance = np.full((10, 10), 5.0, dtype=np.float32)
    distance[5, 5] = 1.0
    pts = np.array([[0.0, 0.5], [0.9, 0.5]])  # passes through cell (5, 5) between its end points
    assert metrics.min_clearance(pts, distance, 0.1) == pytest.approx(0.1)


def test_heading_changes() -> None:
    cells = np.array([[0, 0], [0, 1], [0, 2], [1, 3], [2, 3], [3, 3]])
    assert metrics.heading_changes(cells) == (pytest.approx(45.0), 2)
    assert metrics.heading_changes(np.array([[0, 0], [0, 1], [1, 1]])) == (pytest.approx(90.0), 1)
    assert metrics.heading_changes(np.array([[0, 0], [0, 1]])) == (0.0, 0)


def test_max_curvature() -> None:
    traj = Trajectory(
        x=np.zeros(3),
        y=np.zeros(3),
        yaw=np.zeros(3),
        curvature=np.array([0.1, -0.4, 0.2]),
        s=np.arange(3.0),
    )
    assert metrics.max_curvature(traj) == pytest.approx(0.4)


def test_no_obstacles_means_infinite_clearance() -> None:
    distance = np.full((5, 5), np.inf, dtype=np.float32)
    assert math.isinf(metrics.min_clearance(np.array([[0, 0], [0.4, 0.4]]), distance, 0.1))
