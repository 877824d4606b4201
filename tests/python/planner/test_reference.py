"""Both profiles against the independent pure-Python implementations on random maps."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import bevplan
from bevplan import PlannerConfig, Status
from oracles.reference_planner import astar_length, paper_cost


@st.composite
def random_query(draw):
    rows = draw(st.integers(3, 14))
    cols = draw(st.integers(3, 14))
    density = draw(st.sampled_from([0.0, 0.1, 0.2, 0.3, 0.4]))
    seed = draw(st.integers(0, 2**31 - 1))
    rng = np.random.default_rng(seed)
    grid = rng.random((rows, cols)) < density
    start = (int(rng.integers(rows)), int(rng.integers(cols)))
    goal = (int(rng.integers(rows)), int(rng.integers(cols)))
    grid[start] = False
    grid[goal] = False
    return grid, start, goal


@settings(max_examples=150, deadline=None)
@given(
    query=random_query(),
    alpha=st.sampled_from([0.5, 1.0, 2.0]),
    steer_weight=st.sampled_from([0.0, 0.5, 1.5]),
    max_steer=st.sampled_from([45.0, 90.0, 135.0]),
    resolution=st.sampled_from([0.1, 0.25]),
)
def test_paper_cost_matches_reference(query, alpha, steer_weight, max_steer, resolution):
    grid, start, goal = query
    config = PlannerConfig(
        resolution=resolution, alpha=alpha, steer_weight=steer_weight, max_steer_diff_deg=max_steer
    )
    result = bevplan.plan(grid, start, goal, config)
    expected = paper_cost(grid, start, goal, resolution, alpha, 1.0, steer_weight, max_steer)
    if math.isinf(expected):
        assert result.status is Status.NO_PATH
    else:
        assert result.status is Status.SUCCESS
        assert result.cost == pytest.approx(expected, rel=1e-4, abs=1e-9)


@settings(max_examples=150, deadline=None)
@given(query=random_query())
def test_astar_length_matches_reference(query):
    grid, start, goal = query
    result = bevplan.plan(grid, start, goal, PlannerConfig(profile="astar", resolution=1.0))
    expected = astar_length(grid, start, goal)
    if math.isinf(expected):
        assert result.status is Status.NO_PATH
    else:
        assert result.ok
        assert result.cost == pytest.approx(expected, rel=1e-12, abs=1e-12)
        assert result.metrics.path_length == pytest.approx(expected)
