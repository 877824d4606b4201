"""Bounded work: max_planning_time and max_expansions are honoured on the hardest maps we can
build. The time contract (the search stops within T + 10 %, or T + 5 ms) is measured by the
planner's own clock."""

import numpy as np
import pytest

import bevplan
from bevplan import PlannerConfig, Status


def maze(n: int = 401) -> np.ndarray:
    """A serpentine maze: one long corridor, every other row a wall with a gap at alternate ends."""
    grid = np.zeros((n, n), dtype=bool)
    for row in range(1, n - 1, 2):
        grid[row, :] = True
        grid[row, (n - 2) if (row // 2) % 2 == 0 else 1] = False
    return grid


def open_with_unreachable_goal(n: int = 2000) -> np.ndarray:
    grid = np.zeros((n, n), dtype=bool)
    grid[n - 10:n - 9, n - 10:] = True
    grid[n - 10:, n - 10:n - 9] = True  # a walled-off corner
    return grid


@pytest.mark.parametrize("profile", ["astar", "paper"])
@pytest.mark.parametrize("make, start, goal", [
    (maze, (0, 0), (400, 400)),
    (open_with_unreachable_goal, (0, 0), (1999, 1999)),
])
def test_planning_time_is_honoured(profile, make, start, goal) -> None:
    grid = make()
    budget = 0.05
    planner = bevplan.Planner(grid, PlannerConfig(profile=profile, max_planning_time=budget))
    result = planner.plan(start, goal)
    assert result.status in (Status.TIMEOUT, Status.NO_PATH, Status.SUCCESS)
    if result.status is Status.TIMEOUT:
        assert "max_planning_time" in result.message
    assert result.timings["search"] <= max(1.1 * budget, budget + 0.005)


def test_kinematic_planning_time_is_honoured() -> None:
    grid = np.zeros((500, 500), dtype=bool)
    grid[:, 250] = True  # the goal side cannot be reached
    config = PlannerConfig(profile="kinematic", resolution=0.2, max_planning_time=0.05,
                           kinematic=bevplan.KinematicConfig(allow_reverse=True))
    result = bevplan.Planner(grid, config).plan_pose((20.0, 50.0, 0.0), (80.0, 50.0, 0.0))
    assert result.status in (Status.TIMEOUT, Status.NO_PATH)
    assert result.timings["search"] <= max(1.1 * 0.05, 0.05 + 0.005)


@pytest.mark.parametrize("profile", ["astar", "paper"])
def test_expansion_budget_is_exact(profile) -> None:
    s = bevplan.scenarios.generate(0)
    result = bevplan.plan(s.grid, s.start, s.goal, PlannerConfig(profile=profile, max_expansions=1234))
    assert result.status is Status.TIMEOUT and result.expansions == 1234
