"""Bounded work: max_planning_time and max_expansions are honoured on the hardest maps we can
build, cancel() and Ctrl-C stop a query at once, and a huge budget is no limit. The time contract
(the search stops within T + 10 %, or T + 5 ms) is measured by the planner's own clock. Each
timing case is built so that the search really needs longer than its budget (it must end in
TIMEOUT), and each unreachable case must be answered within the budget. Every budget test lives
here."""

import signal
import subprocess
import sys
import textwrap
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

import bevplan
from bevplan import KinematicConfig, PlannerConfig, Status, scenarios

BUDGET = 0.05
# Proving a goal unreachable takes up to ~40 ms of search on these maps: the budget that must
# not be reached leaves room for a busy machine.
UNREACHABLE_BUDGET = 1.0


def within_budget(result: bevplan.Plan, budget: float = BUDGET) -> bool:
    return result.timings["search"] <= max(1.1 * budget, budget + 0.005)


def seconds_of(call: Callable[[], object]) -> float:
    t = time.perf_counter()
    call()
    return time.perf_counter() - t


def maze(n: int = 401) -> np.ndarray:
    """A serpentine maze: one long corridor, every other row a wall with a gap at alternate ends."""
    grid = np.zeros((n, n), dtype=bool)
    for row in range(1, n - 1, 2):
        grid[row, :] = True
        grid[row, (n - 2) if (row // 2) % 2 == 0 else 1] = False
    return grid


def open_with_unreachable_goal(n: int = 2000) -> np.ndarray:
    grid = np.zeros((n, n), dtype=bool)
    grid[n - 10 : n - 9, n - 10 :] = True
    grid[n - 10 :, n - 10 : n - 9] = True  # a walled-off corner
    return grid


def wall_with_gap(gap_m: float | None) -> np.ndarray:
    """100 m x 100 m at 0.2 m, a wall across x = 50 m with an optional gap round y = 50 m."""
    grid = np.zeros((500, 500), dtype=bool)
    grid[:, 250] = True
    if gap_m is not None:
        half = int(gap_m / 0.2 / 2)
        grid[250 - half : 250 + half, 250] = False
    return grid


def random_with_unreachable_goal(n: int = 2000) -> np.ndarray:
    """20 % random obstacles: every few cells is a jump point, so jump point search must expand
    about 1.5 million of them (some 0.4 s here) to prove the walled-off corner unreachable."""
    grid = np.random.default_rng(0).random((n, n)) < 0.2
    grid |= open_with_unreachable_goal(n)
    grid[0, 0] = grid[n - 1, n - 1] = False
    return grid


def test_astar_stops_on_time_on_a_large_random_map() -> None:
    planner = bevplan.Planner(
        random_with_unreachable_goal(), PlannerConfig(profile="astar", max_planning_time=BUDGET)
    )
    result = planner.plan((0, 0), (1999, 1999))
    assert result.status is Status.TIMEOUT and "max_planning_time" in result.message
    assert within_budget(result)


def serpentine(side: int) -> np.ndarray:
    """Walls across the map every third row, open at alternate ends: the one path winds
    through all of them, side² / 3 cells long."""
    grid = np.zeros((side, side), dtype=bool)
    for k, row in enumerate(range(2, side - 1, 3)):
        grid[row, : side - 2] = k % 2 == 0
        if k % 2:
            grid[row, 2:] = True
    return grid


def test_astar_stops_on_time_while_it_writes_out_a_path_of_millions_of_cells() -> None:
    # Jump point search crosses each corridor in a few expansions; writing out the 5.3 million
    # cells of the path takes longer than the budget, and counts in it.
    planner = bevplan.Planner(serpentine(4001), PlannerConfig(profile="astar"))
    result = planner.plan((0, 0), (4000, 4000), max_planning_time=0.02)
    assert result.status is Status.TIMEOUT
    assert within_budget(result, 0.02)
    whole = planner.plan((0, 0), (4000, 4000), max_planning_time=60.0)
    assert whole.ok and len(whole.cells) == 5_332_003
    assert np.abs(np.diff(whole.cells, axis=0)).max() == 1  # every cell written, in order
    assert whole.cost == pytest.approx(0.1 * (len(whole.cells) - 1), rel=1e-3)


def test_paper_stops_on_time_on_a_long_road() -> None:
    s = scenarios.generate(0, size=4000)  # about 300 ms of search unbounded (2000²: about 65 ms)
    planner = bevplan.Planner(s.grid, PlannerConfig(max_planning_time=BUDGET))
    result = planner.plan(s.start, s.goal)
    assert result.status is Status.TIMEOUT and "max_planning_time" in result.message
    assert within_budget(result)


def test_kinematic_stops_on_time_at_a_gap_the_body_cannot_pass() -> None:
    # 6 m: wide enough for the heuristic (the rear axle fits), too narrow for a 6.7 m body.
    config = PlannerConfig(
        profile="kinematic",
        resolution=0.2,
        max_planning_time=BUDGET,
        kinematic=KinematicConfig(allow_reverse=True),
    )
    result = bevplan.Planner(wall_with_gap(6.0), config).plan_pose(
        (20.0, 50.0, 0.0), (80.0, 50.0, 0.0)
    )
    assert result.status is Status.TIMEOUT
    assert within_budget(result)


@pytest.mark.parametrize(
    "profile, grid, start, goal",
    [
        ("paper", maze(), (0, 0), (400, 400)),  # every U-turn is sharper than 45 degrees
        ("paper", open_with_unreachable_goal(), (0, 0), (1999, 1999)),
    ],
)
def test_unreachable_goals_are_answered_within_budget(profile, grid, start, goal) -> None:
    config = PlannerConfig(profile=profile, max_planning_time=UNREACHABLE_BUDGET)
    result = bevplan.Planner(grid, config).plan(start, goal)
    assert result.status is Status.NO_PATH and within_budget(result, UNREACHABLE_BUDGET)


def test_kinematic_unreachable_goal_is_answered_within_budget() -> None:
    config = PlannerConfig(
        profile="kinematic", resolution=0.2, max_planning_time=UNREACHABLE_BUDGET
    )
    result = bevplan.Planner(wall_with_gap(None), config).plan_pose(
        (20.0, 50.0, 0.0), (80.0, 50.0, 0.0)
    )
    assert result.status is Status.NO_PATH and within_budget(result, UNREACHABLE_BUDGET)


@pytest.mark.parametrize("profile", ["astar", "paper"])
def test_expansion_budget_is_exact(profile) -> None:
    s = scenarios.generate(0)
    needed = bevplan.plan(s.grid, s.start, s.goal, PlannerConfig(profile=profile)).expansions
    budget = needed // 2
    result = bevplan.plan(
        s.grid, s.start, s.goal, PlannerConfig(profile=profile, max_expansions=budget)
    )
    assert result.status is Status.TIMEOUT and result.expansions == budget


def test_a_query_may_bring_its_own_budget() -> None:
    s = scenarios.generate(0, size=4000)
    planner = bevplan.Planner(s.grid)  # the configured budget: 5 s, ample for this road
    result = planner.plan(s.start, s.goal, max_planning_time=BUDGET)
    assert result.status is Status.TIMEOUT and within_budget(result)
    # At 0 the search stops at its first look at the clock, before any expansion.
    none = planner.plan(s.start, s.goal, max_planning_time=0.0)
    assert none.status is Status.TIMEOUT and none.expansions == 0
    assert none.message == "max_planning_time reached after 0 expansions"


def test_a_kinematic_query_may_bring_its_own_budget() -> None:
    config = PlannerConfig(
        profile="kinematic", resolution=0.2, max_planning_time=UNREACHABLE_BUDGET
    )
    planner = bevplan.Planner(wall_with_gap(6.0), config)
    result = planner.plan_pose((20.0, 50.0, 0.0), (80.0, 50.0, 0.0), max_planning_time=BUDGET)
    assert result.status is Status.TIMEOUT and within_budget(result)


@pytest.mark.parametrize("budget", [-1.0, float("nan"), float("inf"), 10**400, "1", True])
def test_a_bad_query_budget_is_a_typed_error(budget: object) -> None:
    planner = bevplan.Planner(np.zeros((10, 10), dtype=bool))
    with pytest.raises(bevplan.InvalidConfigError, match="max_planning_time"):
        planner.plan((0, 0), (9, 9), max_planning_time=budget)  # type: ignore[arg-type]


def wide_serpentine(n: int = 3000, pitch: int = 20) -> np.ndarray:
    """Walls every ``pitch`` rows with a gap at alternate ends: a corridor wide enough for the
    paper search's turns, hundreds of thousands of cells long."""
    grid = np.zeros((n, n), dtype=bool)
    for k, row in enumerate(range(pitch, n - 1, pitch)):
        if k % 2 == 0:
            grid[row, : n - pitch] = True  # the gap at the right end
        else:
            grid[row, pitch:] = True  # at the left end
    return grid


def test_a_one_shot_plan_counts_its_set_up_in_the_budget() -> None:
    grid = wide_serpentine()
    # The budget is a few times this machine's set-up (the safety field of 3000²), so the
    # set-up is a third of it on a fast machine and a slow one alike; the search needs far
    # longer. Had the query been given the whole budget, the call would spend about 1.3 times it.
    set_up = min(seconds_of(lambda: bevplan.Planner(grid, PlannerConfig())) for _ in range(2))
    budget = 3 * set_up
    result = bevplan.plan(grid, (0, 0), (2999, 2999), PlannerConfig(max_planning_time=budget))
    assert result.status is Status.TIMEOUT
    assert 0.1 * budget < result.timings["field"] < budget
    spent = result.timings["field"] + result.timings["search"]
    assert spent <= max(1.1 * budget, budget + 0.005)


def test_a_one_shot_whose_set_up_takes_the_whole_budget_is_a_timeout_saying_so() -> None:
    s = scenarios.generate(0, size=2000)  # its safety field alone takes milliseconds
    result = bevplan.plan(s.grid, s.start, s.goal, PlannerConfig(max_planning_time=1e-4))
    assert result.status is Status.TIMEOUT and result.expansions == 0
    assert result.message.startswith(
        "max_planning_time (0.0001 s) ran out while the planner was set up on the map ("
    )


def test_a_huge_budget_is_no_limit_and_costs_that_would_overflow_are_refused() -> None:
    grid = np.zeros((30, 30), dtype=bool)
    assert bevplan.plan(grid, (1, 1), (28, 28), PlannerConfig(max_planning_time=1e12)).ok
    for name, value in (
        ("alpha", 1e38),
        ("steer_weight", 1e39),
        ("eps", 1e-300),
        ("resolution", 1e9),
        ("resolution", 5e-324),
        ("sample_spacing", 1e-9),
        ("smoothing", 1e300),
    ):
        with pytest.raises(bevplan.InvalidConfigError, match=name) as info:
            PlannerConfig(**{name: value})
        assert len(str(info.value)) < 200
    with pytest.raises(bevplan.InvalidConfigError, match="kinematic.reverse_penalty"):
        KinematicConfig(reverse_penalty=1e30)


def test_a_wide_goal_tolerance_keeps_the_heading_astar_in_its_budget() -> None:
    grid = np.zeros((1500, 1500), dtype=bool)
    grid[:, 700] = True
    config = PlannerConfig(goal_tolerance=1e12, max_planning_time=0.05)
    planner = bevplan.Planner(grid, config)
    t = time.perf_counter()
    plan = planner.plan((10, 10), (10, 1400))
    assert time.perf_counter() - t < 0.05 * 1.1 + 0.5  # the search, and Python round it
    assert plan.status in (Status.SUCCESS, Status.TIMEOUT)


def test_ctrl_c_stops_a_plan_within_a_tenth_of_a_second(tmp_path: Path) -> None:
    script = textwrap.dedent("""
        import sys, time, numpy as np, bevplan
        side = 1200
        grid = np.zeros((side, side), dtype=bool)
        for k, r in enumerate(range(5, side - 1, 6)):
            if k % 2 == 0: grid[r, :side - 5] = True
            else: grid[r, 5:] = True
        planner = bevplan.Planner(grid, bevplan.PlannerConfig(max_planning_time=60))
        print("ready", flush=True)
        try:
            # A plan takes about half a second here, and the signal comes after that: plan
            # after plan, so that it meets one running however fast the search gets.
            for _ in range(200):
                planner.plan((0, 0), (side - 2, side - 1))
        except KeyboardInterrupt:
            print("interrupted", time.perf_counter(), flush=True)
            sys.exit(3)
        print("finished", flush=True)
    """)
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "ready"
    time.sleep(0.5)
    sent = time.perf_counter()
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=20)
    assert proc.returncode == 3, out
    stopped = float(out.split()[1])
    assert stopped - sent < 0.1


def test_cancel_from_another_thread_returns_cancelled() -> None:
    import threading

    side = 1200
    grid = np.zeros((side, side), dtype=bool)
    for k, r in enumerate(range(5, side - 1, 6)):
        grid[r, : side - 5] = k % 2 == 0
        if k % 2:
            grid[r, 5:] = True
    planner = bevplan.Planner(grid, PlannerConfig(max_planning_time=60))
    done = threading.Event()

    def cancel_until_done() -> None:
        # A cancel reaches only the queries running then: it is repeated, and the plans follow
        # one another, so that one meets it however fast the search gets (about 0.5 s here).
        while not done.wait(0.05):
            planner.cancel()

    canceller = threading.Thread(target=cancel_until_done)
    canceller.start()
    try:
        statuses = []
        while not statuses or (statuses[-1] is Status.SUCCESS and len(statuses) < 100):
            plan = planner.plan((0, 0), (side - 2, side - 1))
            statuses.append(plan.status)
    finally:
        done.set()
        canceller.join()
    assert plan.status is Status.CANCELLED and "cancel" in plan.message, statuses


def test_a_cancel_after_the_search_still_cancels_the_query() -> None:
    area = scenarios.pocket(0)
    planner = bevplan.Planner(area.grid, area.config())
    checked = planner.trajectory_collides

    def cancel_then_check(poses):
        planner.cancel()  # from inside the smoothing's checks: the C++ search is over by then
        return checked(poses)

    planner.trajectory_collides = cancel_then_check
    plan = planner.plan_pose(area.start, area.goal)
    assert plan.status is Status.CANCELLED, plan.status
    assert "cancelled while the trajectory was smoothed" in plan.message
    assert plan.trajectory is None
    del planner.trajectory_collides
    assert planner.plan_pose(area.start, area.goal).ok  # a cancel reaches only running queries
