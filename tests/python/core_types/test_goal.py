"""Spotting goals: tolerances down to centimetres, straight approaches forward and in reverse,
blocked approaches, and the typed errors of bad goals."""

import math

import numpy as np
import pytest

import bevplan
from bevplan import Goal, KinematicConfig, PlannerConfig, Status, scenarios
from oracles.drivability import drivability_problems, grid_pose, tail_is_straight


def yard() -> np.ndarray:
    """A 60 m x 40 m yard at 0.2 m with a walled bay (7.5 m wide, 14 m deep) at its top."""
    grid = np.zeros((200, 300), dtype=bool)
    grid[:8, :] = grid[-3:, :] = grid[:, :3] = grid[:, -3:] = True
    grid[:70, 100:125] = True  # bay wall, x 20-25 m
    grid[:70, 162:187] = True  # bay wall, x 32.4-37.4 m: the bay is x 25-32.4 m
    return grid


def truck(**kinematic: object) -> PlannerConfig:
    return PlannerConfig(
        profile="kinematic",
        resolution=0.2,
        max_planning_time=5.0,
        kinematic=KinematicConfig(allow_reverse=True, **kinematic),
    )


@pytest.mark.parametrize("direction, yaw", [(-1, math.pi / 2), (1, -math.pi / 2)])
def test_straight_approach_into_a_bay_ends_exactly_on_the_spot(direction: int, yaw: float) -> None:
    # Reversing in: the truck faces out of the bay (+y, down the map) and backs in; driving in
    # forward: it faces into the bay.
    planner = bevplan.Planner(yard(), truck())
    start = (10.0, 30.0, 0.0)
    spot = (28.7, 8.0 if direction < 0 else 14.0, yaw)
    goal = Goal(
        pose=spot,
        position_tolerance=0.01,
        heading_tolerance_deg=0.1,
        approach_length=9.0,
        approach_direction=direction,
    )
    plan = planner.plan_pose(start, goal)
    assert plan.ok, plan.message
    traj = plan.trajectory
    assert math.hypot(traj.x[-1] - spot[0], traj.y[-1] - spot[1]) <= 0.01
    assert abs(math.remainder(traj.yaw[-1] - spot[2], 2 * math.pi)) <= math.radians(0.1)
    tail_is_straight(traj, 9.0, direction)
    assert drivability_problems(planner, plan, start, spot, tolerance=(0.01, 0.1)) == []


def test_tight_tolerances_without_approach_are_met_by_the_final_connection() -> None:
    s = scenarios.drivable(4)
    planner = bevplan.Planner(s.grid, PlannerConfig(profile="kinematic"))
    goal = grid_pose(s, "goal")
    plan = planner.plan_pose(
        grid_pose(s, "start"), Goal(goal, position_tolerance=0.01, heading_tolerance_deg=0.1)
    )
    assert plan.ok, plan.message
    traj = plan.trajectory
    assert math.hypot(traj.x[-1] - goal[0], traj.y[-1] - goal[1]) <= 0.01
    assert abs(math.remainder(traj.yaw[-1] - goal[2], 2 * math.pi)) <= math.radians(0.1)


def test_a_plain_pose_is_a_goal_with_the_configured_tolerances() -> None:
    s = scenarios.drivable(2)
    planner = bevplan.Planner(s.grid, PlannerConfig(profile="kinematic"))
    start, goal = grid_pose(s, "start"), grid_pose(s, "goal")
    a, b = planner.plan_pose(start, goal), planner.plan_pose(start, Goal(goal))
    assert a.ok and b.ok and a.cost == b.cost
    np.testing.assert_array_equal(a.poses, b.poses)


def test_lateral_and_longitudinal_tolerances_bound_the_end() -> None:
    s = scenarios.drivable(5)
    planner = bevplan.Planner(s.grid, PlannerConfig(profile="kinematic"))
    gx, gy, gyaw = grid_pose(s, "goal")
    plan = planner.plan_pose(
        grid_pose(s, "start"),
        Goal(
            (gx, gy, gyaw),
            position_tolerance=2.0,
            lateral_tolerance=0.05,
            longitudinal_tolerance=1.5,
        ),
    )
    assert plan.ok, plan.message
    dx, dy = plan.trajectory.x[-1] - gx, plan.trajectory.y[-1] - gy
    assert abs(-dx * math.sin(gyaw) + dy * math.cos(gyaw)) <= 0.05 + 1e-9
    assert abs(dx * math.cos(gyaw) + dy * math.sin(gyaw)) <= 1.5 + 1e-9


def test_a_blocked_approach_is_named_in_the_message() -> None:
    grid = yard()
    grid[85:90, 140:146] = True  # a boulder in the bay's mouth, clear of the spot itself
    planner = bevplan.Planner(grid, truck())
    plan = planner.plan_pose(
        (10.0, 30.0, 0.0),
        Goal((28.7, 3.0 + 5.0, math.pi / 2), approach_length=9.0, approach_direction=-1),
    )
    assert plan.status is Status.NO_PATH
    assert "approach" in plan.message and "blocked" in plan.message


def test_no_path_names_the_limits_it_searched_under() -> None:
    grid = yard()
    grid[:, 150:152] = True  # a wall from face to windrow: the goal side is cut off
    planner = bevplan.Planner(grid, truck())
    plan = planner.plan_pose((10.0, 30.0, 0.0), (50.0, 30.0, 0.0))
    assert plan.status is Status.NO_PATH
    assert "exhaust" not in plan.message
    assert "passage" in plan.message or "turning radius" in plan.message


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"position_tolerance": -1.0}, "goal.position_tolerance"),
        ({"heading_tolerance_deg": math.nan}, "goal.heading_tolerance_deg"),
        ({"heading_tolerance_deg": 270.0}, "goal.heading_tolerance_deg"),
        ({"approach_length": -2.0}, "goal.approach_length"),
        ({"approach_length": math.inf}, "goal.approach_length"),
        ({"approach_direction": 0}, "goal.approach_direction"),
        ({"approach_direction": True}, "goal.approach_direction"),
        ({"lateral_tolerance": "wide"}, "goal.lateral_tolerance"),
    ],
)
def test_bad_goals_raise_typed_errors(kwargs: dict, match: str) -> None:
    with pytest.raises(bevplan.InvalidConfigError, match=match):
        Goal((1.0, 2.0, 0.0), **kwargs)


def test_goal_fields_take_numpy_numbers_as_the_config_does() -> None:
    goal = Goal(
        (1.0, 2.0, 0.0),
        position_tolerance=np.float32(0.25),
        heading_tolerance_deg=np.int64(3),
        approach_length=np.float64(2.0),
        approach_direction=np.int64(-1),
    )
    core = goal.to_core()
    assert (core.position_tolerance, core.heading_tolerance_deg) == (0.25, 3.0)
    assert (core.approach_length, core.approach_direction) == (2.0, -1)
    with pytest.raises(bevplan.InvalidConfigError, match="goal.position_tolerance"):
        Goal((1.0, 2.0, 0.0), position_tolerance=np.bool_(True))


def test_bad_goal_poses_and_profiles_are_refused() -> None:
    with pytest.raises(bevplan.InvalidInputError, match="goal"):
        Goal((1.0, 2.0))
    with pytest.raises(bevplan.InvalidInputError, match="finite"):
        Goal((1.0, math.nan, 0.0))
    grid = np.zeros((50, 50), dtype=bool)
    with pytest.raises(bevplan.InvalidConfigError, match="approach_length needs the kinematic"):
        bevplan.Planner(grid).plan_pose((1.0, 1.0, 0.0), Goal((4.0, 4.0, 0.0), approach_length=1.0))
