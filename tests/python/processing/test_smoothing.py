"""B-spline smoothing: sampling, short paths, and staying in free space."""

import dataclasses
import math

import numpy as np
import pytest

import bevplan
from bevplan import PlannerConfig, scenarios
from bevplan.processing.smoothing import (
    bspline,
    distinct_points,
    motions_free,
    polyline,
    smooth_in_free_space,
)
from oracles.point_motion_reference import motions_hit


def test_duplicates_removed() -> None:
    pts = np.array([[0, 0], [0, 0], [1, 0], [1, 0], [2, 1.0]])
    np.testing.assert_array_equal(distinct_points(pts), [[0, 0], [1, 0], [2, 1]])


@pytest.mark.parametrize(
    "points",
    [
        [[1.0, 2.0]],
        [[1.0, 2.0], [1.0, 2.0]],
        [[0, 0], [1.0, 0]],
        [[0, 0], [1.0, 0], [2.0, 1.0]],
    ],
)
def test_short_paths(points: list) -> None:
    traj = bspline(np.array(points, dtype=float), 1.0, 0.1)
    assert len(traj) >= 1
    assert traj.x[0] == pytest.approx(points[0][0]) and traj.y[-1] == pytest.approx(points[-1][1])
    assert np.all(np.isfinite(traj.curvature))


def test_samples_are_about_sample_spacing_apart() -> None:
    x = np.linspace(0, 10, 101)
    traj = bspline(np.column_stack([x, np.sin(x / 3)]), 0.0, 0.2)
    steps = np.diff(traj.s)
    assert steps.mean() == pytest.approx(0.2, rel=0.05)
    assert traj.s[-1] == pytest.approx(np.hypot(np.diff(x), np.diff(np.sin(x / 3))).sum(), rel=1e-3)


def test_curvature_of_a_circle() -> None:
    t = np.linspace(0, math.pi, 200)
    traj = bspline(np.column_stack([5 * np.cos(t), 5 * np.sin(t)]), 0.0, 0.05)
    np.testing.assert_allclose(traj.curvature[5:-5], 0.2, rtol=1e-3)
    # Halfway round, at (0, 5), the tangent points along -x (yaw pi, wrapped).
    assert abs(np.angle(np.exp(1j * (traj.yaw[len(traj) // 2] - math.pi)))) < 1e-2


def corner_map() -> np.ndarray:
    """A one-cell-wide L corridor: a smooth spline cuts the corner into the wall."""
    grid = np.ones((30, 30), dtype=bool)
    grid[5, 5:25] = False
    grid[5:25, 24] = False
    return grid


def corner_path() -> np.ndarray:
    """The cell centres (metres) along corner_map's corridor; the corner is the 20th."""
    return np.array([(c, 5) for c in range(5, 25)] + [(24, r) for r in range(6, 25)], float) * 0.1


def test_smoothing_factor_is_reduced_until_its_motions_are_free() -> None:
    grid = corner_map()
    pts = corner_path()
    traj, factor = smooth_in_free_space(pts, grid.view(np.uint8), 0.1, 5.0, 0.05)
    assert motions_free(traj, grid.view(np.uint8), 0.1)
    assert factor is None or factor < 5.0
    # With generous smoothing the first try would have left the corridor.
    assert not motions_free(bspline(pts, 5.0, 0.05), grid.view(np.uint8), 0.1)


def test_plans_report_the_factor_and_stay_free() -> None:
    grid = np.zeros((40, 40), dtype=bool)
    grid[10:30, 20] = True
    result = bevplan.plan(grid, (20, 2), (20, 38), PlannerConfig(smoothing=50.0))
    assert result.ok
    traj = result.trajectory
    rows = np.rint(traj.y / 0.1).astype(int)
    cols = np.rint(traj.x / 0.1).astype(int)
    assert not grid[rows, cols].any()
    assert result.smoothing_factor is None or result.smoothing_factor <= 50.0


def test_a_turn_shorter_than_the_sample_spacing_keeps_every_timed_sample_free() -> None:
    # (0, 1) -> (1, 1) -> (1, 0) round the obstacle at (0, 0): 0.1 m, one sample spacing. The
    # timed trajectory's midpoint is the turn's corner, not the chord's midpoint, which rounds
    # into the obstacle cell.
    grid = np.array([[True, False], [False, False]])
    result = bevplan.plan(grid, (0, 1), (1, 0), PlannerConfig(profile="astar", resolution=0.05))
    traj = result.trajectory
    assert result.cells.tolist() == [[0, 1], [1, 1], [1, 0]]
    assert traj is not None and len(traj) == 3
    np.testing.assert_allclose(traj.points[1], [0.05, 0.05], atol=1e-12)
    assert not grid[np.rint(traj.y / 0.05).astype(int), np.rint(traj.x / 0.05).astype(int)].any()


def test_the_finished_samples_are_the_ones_checked() -> None:
    grid = np.zeros((20, 30), dtype=np.uint8)
    grid[0, 0] = 1
    points = np.array([[1.0, 1.0], [2.0, 1.0], [2.5, 1.5]])

    def onto_the_obstacle(trajectory: bevplan.Trajectory) -> bevplan.Trajectory:
        return dataclasses.replace(trajectory, x=trajectory.x * 0, y=trajectory.y * 0)

    trajectory, factor = smooth_in_free_space(
        points, grid, 0.1, 1.0, 0.05, finish=onto_the_obstacle
    )
    assert factor is None  # every fit was refused once finished; the path itself is returned
    assert np.all(trajectory.x == 0)


def test_smoothing_whose_deadline_has_passed_returns_the_path_itself() -> None:
    grid = np.zeros((20, 30), dtype=np.uint8)
    points = np.array([[0.2, 0.2], [1.0, 0.6], [2.0, 0.6], [2.8, 1.4]])
    trajectory, factor = smooth_in_free_space(points, grid, 0.1, 1.0, 0.05, deadline=0.0)
    assert factor is None
    np.testing.assert_allclose(trajectory.points[[0, -1]], points[[0, -1]])
    _, factor = smooth_in_free_space(points, grid, 0.1, 1.0, 0.05)
    assert factor is not None


def test_grid_trajectories_keep_the_motion_between_samples_off_obstacle_cells() -> None:
    # astar hugs the obstacles: a spline through its cells can cut an obstacle cell's corner
    # between two samples that both lie in free cells. Sparse samples (0.5 m) cut more, and the
    # fallback keeps the path's corners among its samples.
    for seed in range(12):
        s = scenarios.generate(seed, size=300)
        for profile, spacing in (("astar", 0.1), ("paper", 0.1), ("astar", 0.5)):
            config = PlannerConfig(profile=profile, sample_spacing=spacing)
            plan = bevplan.plan(s.grid, s.start, s.goal, config)
            assert plan.ok, (seed, profile, plan.message)
            hits = motions_hit(s.grid, s.resolution, plan.trajectory.points)
            assert not hits.any(), (seed, profile, spacing, np.flatnonzero(hits))


def test_the_motion_check_agrees_with_the_reference_and_can_fail() -> None:
    grid = corner_map()
    pts = corner_path()
    for factor in (5.0, 0.5, 0.05, 0.0):
        fitted = bspline(pts, factor, 0.05)
        expected = motions_hit(grid, 0.1, fitted.points)
        found = bevplan._core.point_motions_collide(grid, 0.1, fitted.points)
        np.testing.assert_array_equal(found, expected)
    assert motions_hit(grid, 0.1, bspline(pts, 5.0, 0.05).points).any()
    # The path's own cells, resampled with its corner among the samples, are free.
    path = polyline(pts, 0.05)
    assert np.any(np.all(np.isclose(path.points, pts[19]), axis=1))
    assert not motions_hit(grid, 0.1, path.points).any()
    # Without it, a chord across the corner from the cells either side touches the wall cell
    # inside the turn.
    assert motions_hit(grid, 0.1, np.array([pts[19] - (0.1, 0), pts[19] + (0, 0.1)])).any()
