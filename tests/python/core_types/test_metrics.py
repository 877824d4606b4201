"""Metrics on crafted paths with known answers."""

import math

import numpy as np
import pytest

from bevplan import InvalidInputError, OutOfBoundsError, Planner, PlannerConfig, metrics
from bevplan.trajectory import Trajectory
from oracles import clearance_reference


def test_path_length() -> None:
    assert metrics.path_length(np.array([[0, 0], [3, 4], [3, 5.0]])) == pytest.approx(6.0)
    assert metrics.path_length(np.array([[1, 1.0]])) == 0.0


WALL = np.zeros((10, 20), dtype=bool)
WALL[0, :] = True  # d = row


@pytest.mark.parametrize("profile", ["astar", "paper"])
def test_min_clearance_along_a_wall(profile: str) -> None:
    planner = Planner(WALL, PlannerConfig(profile=profile, resolution=0.1))
    pts = np.array([[0.0, 0.3], [1.9, 0.3]])  # along row 3
    assert planner.min_clearance_along(pts) == pytest.approx(0.3)
    # Between rows 2 and 3 the bilinear value is in between.
    assert planner.min_clearance_along([[0.0, 0.25], [1.0, 0.25]]) == pytest.approx(0.25)
    # The samples between the vertices see a dip the vertices do not.
    assert planner.min_clearance_along([[0.0, 0.3], [0.9, 0.1], [1.9, 0.3]]) == pytest.approx(0.1)


@pytest.mark.parametrize("profile", ["astar", "paper"])
def test_min_clearance_is_the_interpolated_field_at_every_sample(profile: str) -> None:
    rng = np.random.default_rng(4)
    for trial in range(30):
        grid = rng.random((60, 80)) < (0.003 if trial % 3 == 0 else 0.03)
        planner = Planner(grid, PlannerConfig(profile=profile, resolution=0.1))
        points = rng.uniform([-0.2, -0.2], [8.1, 6.1], size=(int(rng.integers(1, 30)), 2))
        distance = Planner(grid, PlannerConfig(profile="paper", resolution=0.1)).distance
        expected = clearance_reference.min_clearance(points, distance, 0.1)
        assert planner.min_clearance_along(points) == pytest.approx(expected, abs=1e-5)


def test_min_clearance_refuses_what_is_not_a_polyline_on_the_map() -> None:
    planner = Planner(WALL, PlannerConfig(profile="astar", resolution=0.1))
    with pytest.raises(InvalidInputError, match="N x 2"):
        planner.min_clearance_along(np.zeros((3, 3)))
    with pytest.raises(OutOfBoundsError, match="off the map"):
        planner.min_clearance_along([[0.0, 0.0], [1e12, 0.0]])
    assert math.isinf(planner.min_clearance_along(np.zeros((0, 2))))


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


@pytest.mark.parametrize("profile", ["astar", "paper"])
def test_no_obstacles_means_infinite_clearance(profile: str) -> None:
    planner = Planner(np.zeros((5, 5), dtype=bool), PlannerConfig(profile=profile))
    assert math.isinf(planner.min_clearance_along([[0, 0], [0.4, 0.4]]))
