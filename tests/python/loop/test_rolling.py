"""The rolling planner in the loop: stitches without a jolt, never keeps a blocked trajectory,
and drives every seeded closed-loop run to its goal without touching the truth."""

import math

import numpy as np
import pytest

import bevplan
from bevplan import RollingEvent, RollingOptions, RollingPlanner, VehicleState, sim
from bevplan.config import KinematicConfig, PlannerConfig

#: The closed-loop runs' cycle budget: twice the default, so that a loaded machine plans as
#: this one does; the default's cycle times are measured in benchmarks/closed_loop.py.
RUNS = RollingOptions(cycle_budget=0.2)


def truck_config(margin: float = 0.3) -> PlannerConfig:
    return PlannerConfig(
        profile="kinematic",
        kinematic=KinematicConfig(allow_reverse=True, footprint_margin=margin),
    )


def yard() -> np.ndarray:
    grid = np.zeros((300, 800), dtype=bool)  # 80 m x 30 m at 0.1 m
    grid[[0, -1], :] = grid[:, [0, -1]] = True
    return grid


def due(trajectory: bevplan.Trajectory, t: float) -> VehicleState:
    i = max(0, int(np.searchsorted(trajectory.t, t, side="right")) - 1)
    return VehicleState(
        float(trajectory.x[i]),
        float(trajectory.y[i]),
        float(trajectory.yaw[i]),
        float(trajectory.v[i]),
        float(trajectory.steering[i]),
        int(trajectory.direction[i]),
    )


def limits_problems(trajectory: bevplan.Trajectory, vehicle: bevplan.VehicleConfig) -> list[str]:
    """Every interval within the steering rate, the acceleration and braking limits, t and v
    agreeing with the distance driven, and the curvature the wheels'."""
    dt = np.diff(trajectory.t)
    ds = np.hypot(np.diff(trajectory.x), np.diff(trajectory.y))
    dv = np.diff(trajectory.v)
    rate = math.radians(vehicle.max_steering_rate_deg)
    problems = []
    if (dt < -1e-12).any():
        problems.append("time runs backwards")
    if (np.abs(np.diff(trajectory.steering)) > rate * dt + 1e-9).any():
        problems.append("wheels faster than the steering rate")
    if (dv > vehicle.max_acceleration * dt + 1e-6).any():
        problems.append("accelerates too hard")
    if (-dv > vehicle.max_deceleration * dt + 1e-6).any():
        problems.append("brakes too hard")
    moving = dt > 1e-9
    driven = 0.5 * (trajectory.v[:-1] + trajectory.v[1:]) * dt
    if (np.abs(driven[moving] - ds[moving]) > 1e-6 + 1e-6 * ds[moving]).any():
        problems.append("t and v disagree with the distance")
    wheels = np.tan(trajectory.steering) / vehicle.wheelbase
    if not np.allclose(trajectory.curvature, wheels, atol=1e-12):
        problems.append("curvature is not the wheels'")
    return problems


def test_a_rock_on_the_trajectory_is_replanned_round_or_stopped_for_in_the_same_call() -> None:
    grid = yard()
    config = truck_config()
    rolling = RollingPlanner(config, (70.0, 15.0, 0.0), RollingOptions(cycle_budget=1.0))
    first = rolling.update(grid, VehicleState(8.0, 15.0, 0.0), 0.0)
    assert first.event is RollingEvent.REPLANNED and first.reason == "first plan"
    assert limits_problems(first.trajectory, config.vehicle) == []
    kept = rolling.update(grid, due(first.trajectory, 3.0), 3.0)
    assert kept.event is RollingEvent.KEPT
    grid[140:160, 400:420] = True  # 40 m along, on the straight line to the goal
    state = due(first.trajectory, 6.0)
    step = rolling.update(grid, state, 6.0)
    assert step.event in (RollingEvent.REPLANNED, RollingEvent.STOPPING)
    assert step.reason.startswith("blocked ")
    checker = bevplan.Planner(grid, config)
    assert not checker.trajectory_collides(step.trajectory.poses).any()
    assert limits_problems(step.trajectory, config.vehicle) == []
    # The stitch: the new trajectory starts where the truck is due, with its speed and wheels.
    assert step.trajectory.t[0] <= 6.0
    np.testing.assert_allclose(step.trajectory.poses[0][:2], (state.x, state.y), atol=0.2)


def test_the_loop_never_raises_for_what_it_meets() -> None:
    grid = yard()
    rolling = RollingPlanner(truck_config(), (70.0, 15.0, 0.0), RollingOptions(cycle_budget=1.0))
    grid[140:160, 680:720] = True  # the goal covered
    step = rolling.update(grid, VehicleState(8.0, 15.0, 0.0), 0.0)
    assert step.event is RollingEvent.FAILED and "goal" in step.reason
    grid[140:160, 680:720] = False
    grid[118:120, 5:15] = True  # inside the 0.3 m margin beside the truck, clear of the body
    step = rolling.update(grid, VehicleState(8.0, 15.0, 0.0), 0.1)
    assert step.event is RollingEvent.REPLANNED, step.reason


def stitch_problems(result: sim.RunResult) -> list[str]:
    """At every replan, the new trajectory runs on from the one before at the time it starts:
    the same pose, speed and wheel angle there."""
    problems, previous = [], None
    for t, step in result.steps:
        if step.trajectory is None:
            continue
        if step.event is RollingEvent.REPLANNED and previous is not None:
            new = step.trajectory
            if not new.t[0] <= t + 1e-9:
                problems.append(f"{t:.1f} s: starts later than now")
            i = int(np.searchsorted(previous.t, new.t[0]))
            if i < len(previous) and abs(previous.t[i] - new.t[0]) < 1e-9 and previous.v[i] > 0:
                jump = (
                    math.hypot(previous.x[i] - new.x[0], previous.y[i] - new.y[0]),
                    abs(previous.v[i] - new.v[0]),
                    abs(previous.steering[i] - new.steering[0]),
                )
                if max(jump) > 1e-9:
                    problems.append(f"{t:.1f} s: jumps {jump}")
        problems += [
            f"{t:.1f} s: {p}" for p in limits_problems(step.trajectory, result.scenario.vehicle)
        ]
        previous = step.trajectory
    return problems


@pytest.mark.parametrize("seed", range(50))
def test_seeded_haul_roads_with_rocks_are_driven_to_the_goal_untouched(seed: int) -> None:
    result = sim.run(sim.haul(seed), RUNS)
    m = result.metrics
    assert m.arrived, m.summary()
    assert m.collisions == 0 and m.min_clearance > 0.0
    assert stitch_problems(result) == []


@pytest.mark.parametrize("seed", range(20))
def test_loading_areas_with_a_crossing_vehicle_are_driven_to_the_pocket(seed: int) -> None:
    m = sim.run(sim.pocket(seed), RUNS).metrics
    assert m.arrived, m.summary()
    assert m.collisions == 0


@pytest.mark.parametrize("seed", range(8))
def test_flickering_detections_neither_stop_a_run_for_good_nor_cause_a_collision(
    seed: int,
) -> None:
    scenario = sim.haul(seed)
    sensor = sim.Sensor(scenario.config.resolution, flicker=10, seed=seed)
    m = sim.run(scenario, RollingOptions(cycle_budget=0.2, confirm_updates=3), sensor).metrics
    assert m.arrived, m.summary()
    assert m.collisions == 0


@pytest.mark.parametrize("make", [sim.haul, sim.pocket])
def test_a_pure_pursuit_tracker_drives_the_runs_too(make) -> None:
    scenario = make(1)
    m = sim.run(scenario, RUNS, tracker=sim.PurePursuit(scenario.vehicle)).metrics
    assert m.arrived, m.summary()
    assert m.collisions == 0


def test_a_window_that_moves_with_the_truck_on_a_route() -> None:
    # A 200 m road with a rock at 100 m, seen through a 60 m window that follows the truck;
    # states, route and trajectories in the map frame (GridMap: y up, row 0 at the top).
    r, rows = 0.1, 400
    world = np.zeros((rows, 2000), dtype=bool)
    world[[0, -1], :] = True
    world[170:230, 1000:1020] = True  # 6 m across the middle of the road at x = 100 m
    route = bevplan.Route(
        np.array([(x, 20.0, 0.0) for x in np.arange(10.0, 181.0, 5.0)]),
        bevplan.Goal((180.0, 20.0, 0.0)),
    )
    config = truck_config(0.3)
    rolling = RollingPlanner(config, route, RollingOptions(cycle_budget=0.5))
    truth = bevplan.Planner(world, config.replace(kinematic=KinematicConfig(footprint_margin=0.0)))
    frame = bevplan.maps.GridMap(world, r)
    state, driven, now = VehicleState(10.0, 20.0, 0.0), [], 0.0
    while state.x < 130.0 and now < 120.0:
        c0 = int(max(0.0, state.x - 10.0) / r)
        window = bevplan.maps.GridMap(world[:, c0 : c0 + 600], r, (c0 * r, 0.0, 0.0))
        step = rolling.update(window, state, now)
        assert step.event is not RollingEvent.FAILED, step.reason
        now += 0.5
        state = due(step.trajectory, now)  # a perfect tracker
        driven.append(frame.to_grid_pose((state.x, state.y, state.yaw)))
    assert state.x >= 130.0
    assert not truth.trajectory_collides(np.array(driven)).any()
