"""A planner copies the map when it is built: every part of every query sees that copy."""

import numpy as np
import pytest

import bevplan
from bevplan import PlannerConfig


@pytest.mark.parametrize("layout", ["contiguous", "strided"])
def test_the_planner_searches_and_checks_the_map_it_copied(layout: str) -> None:
    base = np.zeros((40, 60), dtype=bool)
    grid = base if layout == "contiguous" else np.zeros((40, 120), dtype=bool)[:, ::2]
    planner = bevplan.Planner(grid, PlannerConfig(profile="astar"))
    grid[:, 30] = True  # a wall after construction: the planner does not see it
    grid[5, 5] = True  # nor an obstacle on the start
    plan = planner.plan((5, 5), (5, 55))
    assert plan.ok and len(plan.cells) == 51
    assert not planner.grid.any()
    with pytest.raises(ValueError):
        planner.grid[0, 0] = True  # the snapshot is read-only
