"""The open walled yards: seeded, walled round, the ends clear of the walls and on either side of
them."""

import numpy as np
import pytest

import bevplan
from bevplan import InvalidInputError, scenarios
from bevplan.scenarios.walled_yards import END_CLEARANCE


def test_yards_are_seeded_and_walled_round() -> None:
    a, b = scenarios.walled_yard(5), scenarios.walled_yard(5)
    assert np.array_equal(a.grid, b.grid) and a.start == b.start and a.goal == b.goal
    assert not np.array_equal(a.grid, scenarios.walled_yard(6).grid)
    for yard in (a, scenarios.python_robotics()):
        g = yard.grid
        assert g[0].all() and g[-1].all() and g[:, 0].all() and g[:, -1].all()
        rows, cols = g.shape
        assert 50.0 <= cols * yard.resolution <= 80.0 and 50.0 <= rows * yard.resolution <= 80.0


def test_ends_are_clear_and_walls_lie_between_them() -> None:
    for seed in range(6):
        yard = scenarios.walled_yard(seed)
        planner = bevplan.Planner(yard.grid, yard.config())
        clearance = planner.footprint_clearance(np.array([yard.start, yard.goal]))
        assert (clearance > END_CLEARANCE).all(), seed
        # Every wall column (a column holding more cells than the yard's border does) lies
        # between the two ends.
        inner = yard.grid[3:-3, 3:-3]
        wall_x = (np.flatnonzero(inner.sum(axis=0) > 0) + 3) * yard.resolution
        assert len(wall_x) >= 2 * 3
        assert yard.start[0] < wall_x.min() and wall_x.max() < yard.goal[0], seed


def test_bad_arguments_are_refused() -> None:
    with pytest.raises(InvalidInputError, match="seed"):
        scenarios.walled_yard(-1)
    for bad in (0.0, float("nan"), 2.0):
        with pytest.raises(InvalidInputError, match="resolution"):
            scenarios.walled_yard(1, resolution=bad)
        with pytest.raises(InvalidInputError, match="resolution"):
            scenarios.python_robotics(resolution=bad)
