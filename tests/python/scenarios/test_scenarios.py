"""Scenario generator, and the paper's claims on the three typical scenarios."""

import numpy as np
import pytest

import bevplan
from bevplan import PlannerConfig, scenarios
from bevplan.tools import report


def test_generation_is_seeded() -> None:
    a, b, c = scenarios.generate(5), scenarios.generate(5), scenarios.generate(6)
    np.testing.assert_array_equal(a.grid, b.grid)
    assert (a.start, a.goal) == (b.start, b.goal)
    assert not np.array_equal(a.grid, c.grid)


@pytest.mark.parametrize("seed", range(6))
def test_road_shape(seed: int) -> None:
    s = scenarios.generate(seed)
    assert s.grid.shape == (400, 400) and s.grid.dtype == bool
    assert not s.grid[s.start] and not s.grid[s.goal]
    assert s.start[1] * s.resolution < 5.0  # near the left end
    assert s.goal[1] * s.resolution > 40.0 - 6.0  # near the other
    assert s.road_width.min() >= 6.0 and s.road_width.max() <= 12.0
    # Obstacles intrude: the road is not just the clean band.
    assert 0.2 < s.grid.mean() < 0.9


@pytest.mark.parametrize("size", [200, 1000])
def test_sizes(size: int) -> None:
    s = scenarios.generate(1, size=size)  # 20 m and 100 m at the default 0.1 m
    assert s.grid.shape == (size, size)
    assert bevplan.plan(
        s.grid, s.start, s.goal, PlannerConfig(profile="astar", resolution=s.resolution)
    ).ok


@pytest.mark.parametrize("name", ["a", "b", "c"])
def test_paper_claims_on_typical_scenarios(name: str) -> None:
    s = scenarios.typical(name)
    plans = report.run_profiles(s)
    baseline, ours = plans["astar"], plans["paper"]
    assert baseline.ok and ours.ok
    assert ours.metrics.min_clearance >= 10 * baseline.metrics.path_min_clearance
    assert ours.metrics.length <= 1.10 * baseline.metrics.path_length
    assert ours.metrics.max_heading_change_deg <= 45.0 + 1e-9
    rows = np.rint(ours.trajectory.y / s.resolution).astype(int)
    cols = np.rint(ours.trajectory.x / s.resolution).astype(int)
    assert not s.grid[rows, cols].any()
