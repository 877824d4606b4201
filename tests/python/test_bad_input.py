"""Bad input gets a typed error that says what was wrong."""

from collections.abc import Callable

import numpy as np
import pytest

import bevplan
from bevplan import (
    InvalidConfigError,
    InvalidInputError,
    InvalidMapError,
    OccupiedError,
    OutOfBoundsError,
    PlannerConfig,
    Status,
    _core,
    scenarios,
)

GRID = np.zeros((10, 12), dtype=bool)
GRID[4, 4] = True


@pytest.mark.parametrize(
    "grid, problem",
    [
        (np.zeros((10, 12), dtype=np.float64), "dtype bool or uint8"),
        (np.zeros((10, 12), dtype=np.int32), "dtype bool or uint8"),
        (np.zeros((2, 3, 4), dtype=bool), "2-D"),
        (np.zeros(5, dtype=bool), "2-D"),
        (np.zeros((0, 5), dtype=bool), "empty"),
        ([[0, 1], [2, 3]], "dtype"),
        ([[False, True], [True]], "must be a 2-D array: "),
    ],
)
def test_bad_grids(grid: object, problem: str) -> None:
    with pytest.raises(InvalidMapError, match=problem):
        bevplan.plan(grid, (0, 0), (1, 1))


def test_absurd_sizes_are_refused_before_any_allocation() -> None:
    huge = np.broadcast_to(np.zeros(1, dtype=bool), (20000, 20000))  # no memory behind it
    with pytest.raises(InvalidMapError, match="exceeds the limit"):
        bevplan.plan(huge, (0, 0), (1, 1))


def test_core_refuses_a_strided_grid_the_package_copies_it() -> None:
    strided = np.zeros((10, 24), dtype=bool)[:, ::2]
    with pytest.raises(InvalidMapError, match="contiguous"):
        _core.Planner(strided, 0.1, _core.PlannerConfig())
    assert bevplan.plan(strided, (0, 0), (9, 11)).ok


@pytest.mark.parametrize(
    "start, goal, error, problem",
    [
        ((-1, 0), (9, 11), OutOfBoundsError, r"start \(-1, 0\) is outside"),
        ((0, 0), (10, 0), OutOfBoundsError, r"goal \(10, 0\) is outside"),
        ((0, 12), (9, 11), OutOfBoundsError, "outside"),
        ((0, 0), (2**40, 0), OutOfBoundsError, "outside"),
        ((4, 4), (9, 11), OccupiedError, r"start \(4, 4\) is on an obstacle"),
        ((0, 0), (4, 4), OccupiedError, r"goal \(4, 4\) is on an obstacle"),
        ((0.5, 0), (9, 11), InvalidInputError, "two integers"),
        ((0.5, 0), (9, 11), InvalidInputError, r"metres go to plan_pose as \(x, y, yaw\)"),
        ((0, 0, 0), (9, 11), InvalidInputError, r"\(row, col\) pair"),
        ("ab", (9, 11), InvalidInputError, "two integers"),
        (None, (9, 11), InvalidInputError, "pair"),
    ],
)
def test_bad_endpoints(start: object, goal: object, error: type, problem: str) -> None:
    with pytest.raises(error, match=problem):
        bevplan.plan(GRID, start, goal)


def test_a_kinematic_plan_given_a_pose_in_metres_names_plan_pose() -> None:
    planner = bevplan.Planner(np.zeros((40, 40), bool), PlannerConfig(profile="kinematic"))
    with pytest.raises(InvalidInputError, match=r"got \(1.5, 2.0\); positions in metres go to "):
        planner.plan((1.5, 2.0, 0.0), (30, 30, 0.0))


def test_error_hierarchy() -> None:
    for error in (InvalidMapError, InvalidConfigError, OutOfBoundsError, OccupiedError):
        assert issubclass(error, InvalidInputError)
    assert issubclass(InvalidInputError, ValueError)


def test_config_of_the_wrong_type() -> None:
    with pytest.raises(InvalidInputError, match="PlannerConfig"):
        bevplan.plan(GRID, (0, 0), (9, 11), config={"alpha": 1.0})  # type: ignore[arg-type]


def test_bad_resolution_in_the_core() -> None:
    with pytest.raises(InvalidMapError, match="resolution"):
        _core.Planner(GRID, 0.0, _core.PlannerConfig())


def test_unreachable_goal_is_a_status_not_an_error() -> None:
    grid = np.zeros((10, 10), dtype=bool)
    grid[5, :] = True
    result = bevplan.plan(grid, (0, 0), (9, 9))
    assert result.status is Status.NO_PATH and result.message


def test_tiny_budgets_give_timeout() -> None:
    scenario = scenarios.typical("a")
    result = bevplan.plan(
        scenario.grid, scenario.start, scenario.goal, PlannerConfig(max_expansions=100)
    )
    assert result.status is Status.TIMEOUT
    assert result.expansions == 100
    assert "max_expansions" in result.message


@pytest.mark.parametrize(
    "kwargs, problem",
    [
        ({"size": 100}, "size must be"),
        ({"size": 5000}, "size must be"),
        ({"size": 400, "resolution": 0.0}, "resolution"),
        ({"size": 400, "resolution": 10**400}, "resolution must be positive and finite"),
        ({"size": 200, "resolution": 0.05}, "haul road needs"),  # 10 m
    ],
)
def test_bad_scenario_arguments(kwargs: dict, problem: str) -> None:
    with pytest.raises(InvalidInputError, match=problem):
        scenarios.generate(0, **kwargs)


@pytest.mark.parametrize("seed", [-1, True, "a", 1.5])
@pytest.mark.parametrize("make", [scenarios.generate, scenarios.drivable, scenarios.pocket])
def test_bad_scenario_seeds(make: Callable[[object], object], seed: object) -> None:
    with pytest.raises(InvalidInputError, match="seed must be a non-negative integer"):
        make(seed)


def test_a_numpy_resolution_and_seed_are_taken() -> None:
    s = scenarios.generate(np.int64(3), size=200, resolution=np.float32(0.1))
    assert s.grid.shape == (200, 200) and s.resolution == pytest.approx(0.1)
    # The loading areas take the same kinds of number as the road generators.
    area = scenarios.pocket(np.int64(0), resolution=np.float32(0.1))  # type: ignore[arg-type]
    assert area.grid.shape == scenarios.pocket(0).grid.shape


@pytest.mark.parametrize("resolution", [True, np.nan, 0.01, "0.1"])
def test_a_loading_area_refuses_a_resolution_that_is_not_a_real_number_in_range(
    resolution: object,
) -> None:
    with pytest.raises(InvalidInputError, match=r"resolution must be in \[0.02, 0.5\] m"):
        scenarios.pocket(0, resolution=resolution)  # type: ignore[arg-type]


def test_unknown_typical_scenario() -> None:
    with pytest.raises(InvalidInputError, match="unknown scenario 'z'"):
        scenarios.typical("z")
