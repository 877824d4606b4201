"""Property tests over random maps (hypothesis). `make test` runs a short batch; `make stress`
sets BEVPLAN_HYPOTHESIS_EXAMPLES for a long one."""

import math
import os
import threading

import numpy as np
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

import bevplan
from bevplan import PlannerConfig, Status

EXAMPLES = int(os.environ.get("BEVPLAN_HYPOTHESIS_EXAMPLES", "60"))
MAX_SIDE = int(os.environ.get("BEVPLAN_HYPOTHESIS_MAX_SIDE", "60"))
SETTINGS = settings(
    max_examples=EXAMPLES,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)


@st.composite
def maps(draw, max_side: int = MAX_SIDE):
    rows = draw(st.integers(1, max_side))
    cols = draw(st.integers(1, max_side))
    density = draw(st.floats(0.0, 0.6))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    grid = rng.random((rows, cols)) < density
    start = (int(rng.integers(rows)), int(rng.integers(cols)))
    goal = (int(rng.integers(rows)), int(rng.integers(cols)))
    grid[start] = grid[goal] = False
    resolution = draw(st.sampled_from([0.05, 0.1, 0.2, 0.5, 1.0]))
    return grid, start, goal, resolution


def valid_path(grid: np.ndarray, cells: np.ndarray) -> bool:
    if len(cells) == 0 or grid[cells[:, 0], cells[:, 1]].any():
        return False
    steps = np.diff(cells, axis=0)
    if len(steps) and np.abs(steps).max() > 1:
        return False
    for (r0, c0), (dr, dc) in zip(cells[:-1], steps):
        if dr and dc and (grid[r0 + dr, c0] or grid[r0, c0 + dc]):
            return False  # a corner cut
    return True


@SETTINGS
@given(case=maps(), profile=st.sampled_from(["astar", "paper"]))
def test_every_outcome_is_valid_and_repeatable(case, profile) -> None:
    grid, start, goal, resolution = case
    planner = bevplan.Planner(grid, PlannerConfig(profile=profile, resolution=resolution))
    result = planner.plan(start, goal)
    assert result.status in (Status.SUCCESS, Status.NO_PATH)
    if result.ok:
        assert valid_path(grid, result.cells)
        assert tuple(result.cells[0]) == start and tuple(result.cells[-1]) == goal
        assert math.isfinite(result.cost) and result.cost >= 0
        traj = result.trajectory
        rows = np.rint(traj.y / resolution).astype(int)
        cols = np.rint(traj.x / resolution).astype(int)
        assert not grid[rows, cols].any()  # the smoothed samples stay in free cells
        if profile == "paper":
            assert result.metrics.max_heading_change_deg <= 45.0 + 1e-9
    else:
        assert result.message
    again = planner.plan(start, goal)
    assert again.status == result.status and again.cost == result.cost
    np.testing.assert_array_equal(again.cells, result.cells)


@settings(max_examples=max(5, EXAMPLES // 10), deadline=None)
@given(case=maps(max_side=120))
def test_threads_give_the_serial_results(case) -> None:
    grid, start, goal, resolution = case
    config = PlannerConfig(resolution=resolution)
    serial = bevplan.Planner(grid, config).plan(start, goal)
    shared = bevplan.Planner(grid, config)
    results = []
    threads = [
        threading.Thread(target=lambda: results.append(shared.plan(start, goal))) for _ in range(3)
    ]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results:
        assert r.status == serial.status and r.cost == serial.cost
        np.testing.assert_array_equal(r.cells, serial.cells)


@settings(
    max_examples=max(8, EXAMPLES // 4), deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
@given(seed=st.integers(0, 2**32 - 1), rocks=st.integers(0, 12), reverse=st.booleans())
@example(seed=316, rocks=0, reverse=True)  # a fit where splprep stops short of fp = s
def test_kinematic_successes_pass_every_drivability_check(seed, rocks, reverse) -> None:
    from test_kinematic import drivability_problems

    from oracles.timing_reference import timing_problems

    rng = np.random.default_rng(seed)
    grid = np.zeros((300, 300), dtype=bool)  # 60 m x 60 m at 0.2 m
    for _ in range(rocks):
        r, c = rng.integers(0, 300, size=2)
        half = rng.integers(5, 25)
        grid[max(r - half, 0) : r + half, max(c - half, 0) : c + half] = True
    config = PlannerConfig(
        profile="kinematic",
        resolution=0.2,
        max_planning_time=0.5,
        kinematic=bevplan.KinematicConfig(allow_reverse=reverse),
    )
    planner = bevplan.Planner(grid, config)
    poses = rng.uniform([12, 12, -np.pi], [48, 48, np.pi], size=(40, 3))
    free = poses[~planner.footprint_collides(poses)]
    if len(free) < 2:
        return
    start, goal = tuple(free[0]), tuple(free[1])
    plan = planner.plan_pose(start, goal)
    if plan.ok:
        assert drivability_problems(planner, plan, start, goal) == []
        assert timing_problems(plan.trajectory, config.vehicle) == []
    else:
        assert plan.status in (Status.NO_PATH, Status.TIMEOUT) and plan.message
