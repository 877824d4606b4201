"""The Python planning API end to end on small crafted grids."""

import math

import numpy as np
import pytest

import bevplan
from bevplan import PlannerConfig, Status


def wall_map() -> np.ndarray:
    grid = np.zeros((20, 30), dtype=bool)
    grid[:14, 15] = True  # a wall with a gap at the bottom
    return grid


def test_astar_cost_is_length_and_cells_are_free() -> None:
    grid = np.zeros((5, 5), dtype=np.uint8)
    result = bevplan.plan(grid, (0, 0), (4, 4), PlannerConfig(profile="astar"))
    assert result.status is Status.SUCCESS
    assert result.cost == pytest.approx(4 * math.sqrt(2) * 0.1, abs=1e-12)
    np.testing.assert_array_equal(result.cells, [[i, i] for i in range(5)])
    np.testing.assert_allclose(result.points, result.cells[:, ::-1] * 0.1)


def test_paper_plan_goes_through_the_gap_with_trajectory_and_metrics() -> None:
    grid = wall_map()
    result = bevplan.plan(grid, (2, 2), (2, 27))
    assert result.ok
    assert not grid[result.cells[:, 0], result.cells[:, 1]].any()
    assert result.cells[:, 0].max() >= 14  # it went round the wall's end
    traj = result.trajectory
    assert traj is not None and len(traj) > 10
    for arr in (traj.x, traj.y, traj.yaw, traj.curvature, traj.s):
        assert arr.shape == traj.x.shape
    assert np.all(np.diff(traj.s) > 0)
    assert result.metrics is not None
    assert result.metrics.max_heading_change_deg <= 45.0 + 1e-9
    assert set(result.timings) == {"field", "search", "smoothing", "total"}


def test_no_path_has_a_status_and_a_reason() -> None:
    grid = np.zeros((10, 10), dtype=bool)
    grid[:, 5] = True
    result = bevplan.plan(grid, (0, 0), (0, 9))
    assert result.status is Status.NO_PATH
    assert "not reachable" in result.message
    assert result.trajectory is None and result.metrics is None and len(result.cells) == 0


def test_planner_object_reuses_its_field() -> None:
    planner = bevplan.Planner(wall_map())
    first = planner.plan((2, 2), (2, 27))
    second = planner.plan((18, 2), (2, 27))
    again = planner.plan((2, 2), (2, 27))
    assert first.ok and second.ok
    assert again.cost == first.cost
    np.testing.assert_array_equal(again.cells, first.cells)
    assert planner.distance.shape == (20, 30)
    assert planner.distance[0, 15] == 0.0


def test_a_grid_plan_smooths_and_measures_only_when_read() -> None:
    planner = bevplan.Planner(wall_map(), PlannerConfig(profile="astar"))
    result = planner.plan((2, 2), (2, 27))
    assert result.ok and result.timings["smoothing"] == 0.0
    del planner  # the plan keeps what it needs to finish
    trajectory = result.trajectory
    assert trajectory is not None and result.timings["smoothing"] > 0.0
    assert result.trajectory is trajectory  # made once
    assert result.metrics is result.metrics
    eager = bevplan.plan(wall_map(), (2, 2), (2, 27), PlannerConfig(profile="astar"))
    np.testing.assert_array_equal(eager.trajectory.poses, trajectory.poses)
    assert eager.metrics == result.metrics


def test_threads_reading_one_plan_see_one_trajectory() -> None:
    import concurrent.futures

    result = bevplan.plan(wall_map(), (2, 2), (2, 27))
    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        seen = list(pool.map(lambda _: (result.trajectory, result.metrics), range(16)))
    assert all(t is seen[0][0] and m is seen[0][1] for t, m in seen)
