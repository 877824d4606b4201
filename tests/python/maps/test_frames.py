"""The ROS map frame: origin pose of the lower-left cell, row 0 at the top, yaw rotating."""

import math

import numpy as np
import pytest

from bevplan import InvalidInputError, OccupiedError, OutOfBoundsError, PlannerConfig, Status
from bevplan.maps import GridMap


def make_map(yaw: float = 0.0) -> GridMap:
    grid = np.zeros((40, 60), dtype=bool)
    grid[10:30, 30] = True
    return GridMap(occupancy=grid, resolution=0.05, origin=(-2.0, 3.0, yaw))


def test_lower_left_cell_centre_sits_half_a_cell_from_the_origin() -> None:
    m = make_map()
    assert m.to_world(39, 0) == pytest.approx((-2.0 + 0.025, 3.0 + 0.025))
    assert m.to_world(0, 59) == pytest.approx((-2.0 + 59.5 * 0.05, 3.0 + 39.5 * 0.05))


@pytest.mark.parametrize("yaw", [0.0, 0.7, math.pi / 2, 3.14, -2.0])
def test_round_trips_on_every_cell_centre(yaw: float) -> None:
    m = make_map(yaw)
    for row in range(0, 40, 3):
        for col in range(0, 60, 7):
            assert m.to_cell(*m.to_world(row, col)) == (row, col)


def test_yaw_rotates_about_the_origin() -> None:
    m = make_map(math.pi / 2)
    x, y = m.to_world(39, 0)  # local (0.025, 0.025) rotated by 90 degrees
    assert (x, y) == pytest.approx((-2.0 - 0.025, 3.0 + 0.025))


def test_points_outside_are_refused() -> None:
    m = make_map()
    with pytest.raises(OutOfBoundsError, match="outside"):
        m.to_cell(-2.01, 3.5)
    with pytest.raises(OutOfBoundsError, match="outside"):
        m.plan((0.0, 0.0), (0.5, 4.0))
    with pytest.raises(OutOfBoundsError):
        m.to_cell(math.nan, 0.0)


@pytest.mark.parametrize(
    "pose, problem",
    [
        (None, r"needs pose as \(x, y, yaw\)"),
        (np.array([1.0, 2.0, 0.0], dtype=complex), "numbers"),  # float() keeps the real part
        ((10**400, 3.5, 0.0), "numbers"),
        ((-1.0, 3.5, math.inf), "finite"),
    ],
)
def test_bad_map_frame_poses_are_refused(pose: object, problem: str) -> None:
    with pytest.raises(InvalidInputError, match=problem):
        make_map().to_grid_pose(pose)  # type: ignore[arg-type]


def test_plan_in_metres_returns_map_frame_points() -> None:
    for yaw in (0.0, 1.0):
        m = make_map(yaw)
        start, goal = m.to_world(20, 5), m.to_world(20, 55)
        result = m.plan(start, goal, PlannerConfig(profile="paper"))
        assert result.ok
        assert tuple(result.points[0]) == pytest.approx(start)
        assert tuple(result.points[-1]) == pytest.approx(goal)
        for (row, col), point in zip(result.cells, result.points):
            assert tuple(point) == pytest.approx(m.to_world(row, col))
        traj = result.trajectory
        assert (traj.x[0], traj.y[0]) == pytest.approx(start, abs=0.03)
        # The heading follows the samples in the map frame.
        step = np.arctan2(np.diff(traj.y), np.diff(traj.x))
        assert np.abs(np.angle(np.exp(1j * (step - traj.yaw[:-1])))).max() < 0.2


def test_start_on_an_obstacle_is_named_in_metres() -> None:
    m = make_map()
    with pytest.raises(OccupiedError, match=r"start \(-0\.475, 3\.975\) lies in cell \(20, 30\)"):
        m.plan(m.to_world(20, 30), m.to_world(20, 55))


@pytest.mark.parametrize("profile", ["paper", "kinematic"])
def test_a_map_frame_plan_counts_its_set_up_in_the_budget(profile: str) -> None:
    m = GridMap(occupancy=np.zeros((2000, 2000), dtype=bool), resolution=0.05)
    config = PlannerConfig(profile=profile, max_planning_time=1e-4)  # the set-up takes longer
    result = m.plan((10.0, 10.0, 0.0), (90.0, 10.0, 0.0), config)
    assert result.status is Status.TIMEOUT
    assert "ran out while the planner was set up on the map" in result.message
