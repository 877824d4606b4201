"""Timed trajectories: every rule of the speed profile checked from the samples by an
independent implementation, on drivable roads, loading areas, TPCAP cases and crafted paths."""

import math

import numpy as np
import pytest

import bevplan
from bevplan import PlannerConfig, VehicleConfig, scenarios
from bevplan.processing.speed_profile import time_parameterize
from bevplan.trajectory import Trajectory, arc_length
from oracles.drivability import grid_pose
from oracles.timing_reference import timing_problems


def arcs(*pieces: tuple[float, float, int]) -> Trajectory:
    """A path of (curvature, length, direction) arcs sampled every 0.1 m."""
    from bevplan.processing.arcs import drive_segments

    poses, directions = [np.array([[0.0, 0.0, 0.0]])], [np.array([pieces[0][2]])]
    for curvature, length, direction in pieces:
        part = drive_segments(poses[-1][-1], [(curvature, direction * length)], step=0.1)[1:]
        poses.append(part)
        directions.append(np.full(len(part), direction))
    p = np.vstack(poses)
    x, y = p[:, 0], p[:, 1]
    return Trajectory(
        x=x,
        y=y,
        yaw=p[:, 2],
        curvature=np.zeros(len(p)),
        s=arc_length(x, y),
        direction=np.concatenate(directions).astype(np.int8),
    )


def test_a_straight_line_accelerates_cruises_and_brakes_exactly() -> None:
    v = VehicleConfig()
    traj = time_parameterize(arcs((0.0, 100.0, 1)), v)
    assert timing_problems(traj, v) == []
    assert traj.v.max() == pytest.approx(v.max_speed)
    # Accelerate to 4 m/s (16 m, 8 s), brake (11.43 m, 5.71 s), cruise the rest.
    cruise = 100 - 16.0 - 16 / (2 * 0.7)
    expected = 8.0 + 4 / 0.7 + cruise / 4.0
    assert traj.execution_time == pytest.approx(expected, rel=1e-3)
    assert traj.stops == 0


def test_a_change_of_gear_stands_still_for_the_gear_change_time() -> None:
    v = VehicleConfig()
    traj = time_parameterize(arcs((0.0, 20.0, 1), (0.0, 10.0, -1)), v)
    assert timing_problems(traj, v) == []
    assert traj.stops == 1
    i = int(np.flatnonzero(np.diff(traj.direction) != 0)[0])
    assert traj.t[i + 1] - traj.t[i] == pytest.approx(v.gear_change_time)
    assert traj.v[i] == traj.v[i + 1] == 0.0
    assert traj.v[traj.direction < 0].max() <= v.max_reverse_speed


def test_a_curvature_jump_is_a_crawl_and_a_stop_when_asked() -> None:
    v = VehicleConfig()
    path = arcs((0.0, 20.0, 1), (v.max_curvature, 15.0, 1), (0.0, 20.0, 1))
    crawl = time_parameterize(path, v)
    assert timing_problems(crawl, v) == []
    assert crawl.stops == 0
    stop = time_parameterize(path, v, stop_to_steer_above=math.radians(1.0))
    assert stop.stops >= 2
    # Steering in place at the jump takes the same seconds the crawl takes there, plus the
    # braking and starting again; either is slower than a path without the jump.
    assert crawl.execution_time < stop.execution_time + 10 * stop.stops


def test_the_timed_samples_hold_every_sample_they_were_given() -> None:
    # The grid profiles' smoothing refuses a fit with a sample outside free space before it is
    # timed: that is the answer only while timing keeps every sample (adding stops, and the
    # midpoint of a run of one interval), on gear changes, steering stops, repeats and all.
    v = VehicleConfig()
    path = arcs((0.0, 20.0, 1), (v.max_curvature, 15.0, 1), (0.0, 0.1, -1), (0.0, 20.0, 1))
    repeated = Trajectory(
        x=np.repeat(path.x, 2),
        y=np.repeat(path.y, 2),
        yaw=np.repeat(path.yaw, 2),
        curvature=np.repeat(path.curvature, 2),
        s=np.repeat(path.s, 2),
        direction=np.repeat(path.direction, 2),
    )
    for given in (path, repeated):
        for stop_above in (math.inf, math.radians(1.0)):
            out = time_parameterize(given, v, stop_to_steer_above=stop_above)
            kept = {(x, y) for x, y in zip(out.x.tolist(), out.y.tolist())}
            assert all((x, y) in kept for x, y in zip(given.x.tolist(), given.y.tolist()))
            assert len(out) > len(path)  # the stops, and the one-interval run's midpoint


def test_lateral_acceleration_caps_the_speed_on_a_bend() -> None:
    v = VehicleConfig()
    traj = time_parameterize(arcs((0.0, 30.0, 1), (v.max_curvature * 0.9, 40.0, 1)), v)
    assert timing_problems(traj, v) == []
    on_bend = traj.s > 40.0
    assert (
        traj.v[on_bend][:-20].max()
        <= math.sqrt(v.max_lateral_acceleration / (v.max_curvature * 0.9)) * 1.01
    )


@pytest.mark.parametrize("seed", range(12))
def test_drivable_roads_are_timed_by_the_rules(seed: int) -> None:
    s = scenarios.drivable(seed)
    planner = bevplan.Planner(s.grid, PlannerConfig(profile="kinematic"))
    plan = planner.plan(s.start_pose, s.goal_pose)
    assert plan.ok, plan.message
    assert timing_problems(plan.trajectory, planner.config.vehicle) == []
    assert plan.metrics.execution_time == pytest.approx(plan.trajectory.t[-1])


@pytest.mark.parametrize("seed", range(8))
def test_loading_areas_are_timed_by_the_rules(seed: int) -> None:
    area = scenarios.pocket(seed)
    planner = bevplan.Planner(area.grid, area.config())
    for goal in (area.goal, area.dump_goal):
        plan = planner.plan_pose(area.start, goal)
        assert plan.ok, plan.message
        assert timing_problems(plan.trajectory, area.vehicle) == []
        assert plan.trajectory.stops == plan.trajectory.cusps >= 1
        assert plan.metrics.execution_cost == pytest.approx(
            plan.execution_time + planner.config.kinematic.stop_penalty * plan.trajectory.stops
        )
        # The same manoeuvre as the search found it, stopping to steer at every curvature
        # jump, takes longer and costs more.
        jerky = time_parameterize(
            plan.raw_path, area.vehicle, stop_to_steer_above=math.radians(1.0)
        )
        assert timing_problems(jerky, area.vehicle) == []
        assert jerky.stops > plan.trajectory.stops
        penalty = planner.config.kinematic.stop_penalty
        assert jerky.execution_time + penalty * jerky.stops > plan.metrics.execution_cost


def test_the_cpp_result_carries_the_raw_path_in_time() -> None:
    s = scenarios.drivable(1)
    planner = bevplan.Planner(s.grid, PlannerConfig(profile="kinematic"))
    raw = planner._core.plan_pose(
        grid_pose(s, "start"), bevplan.Goal(grid_pose(s, "goal")).to_core()
    )
    assert raw.execution_time > 0 and raw.stops == 0


def test_bad_dynamics_are_refused_by_name() -> None:
    for name in ("max_speed", "max_deceleration", "max_steering_rate_deg"):
        with pytest.raises(bevplan.InvalidConfigError, match=f"vehicle.{name}"):
            VehicleConfig(**{name: 0.0})
    with pytest.raises(bevplan.InvalidConfigError, match="vehicle.gear_change_time"):
        VehicleConfig(gear_change_time=-1.0)


def test_the_check_catches_each_broken_rule() -> None:
    import dataclasses

    v = VehicleConfig()
    good = time_parameterize(arcs((0.0, 20.0, 1), (v.max_curvature, 10.0, 1), (0.0, 10.0, -1)), v)
    assert timing_problems(good, v) == []
    hurried = dataclasses.replace(good, t=good.t * 0.5, v=good.v * 2)
    assert any("faster" in p or "accelerates" in p for p in timing_problems(hurried, v))
    sloppy = dataclasses.replace(good, v=good.v * 1.01)
    assert any("mean speed" in p for p in timing_problems(sloppy, v))
    i = int(np.flatnonzero(np.diff(good.direction) != 0)[0])
    rushed = good.t.copy()
    rushed[i + 1 :] -= rushed[i + 1] - rushed[i] - 0.5  # the gear change in 0.5 s
    assert any(
        "change of gear" in p for p in timing_problems(dataclasses.replace(good, t=rushed), v)
    )
    steered = dataclasses.replace(good, steering=good.steering * 0)
    assert any("steering" in p for p in timing_problems(steered, v))


@pytest.mark.parametrize("seed", range(4))
def test_curvature_and_wheel_angle_say_one_thing_and_keep_the_steering_rate(seed: int) -> None:
    # Loading areas have cusps (wheels turned standing) and curvature jumps where the smoothed
    # stretches meet the kept approach (crawled through): the two places the fields could part.
    area = scenarios.pocket(seed)
    v = area.vehicle
    planner = bevplan.Planner(area.grid, area.config())
    rate = math.radians(v.max_steering_rate_deg)
    for goal in (area.goal, area.dump_goal):
        traj = planner.plan_pose(area.start, goal).trajectory
        assert traj is not None and traj.cusps >= 1
        np.testing.assert_allclose(traj.curvature, np.tan(traj.steering) / v.wheelbase, atol=1e-12)
        # A controller that feeds forward the curvature turns the wheels to atan(L * curvature):
        # no interval asks more of them than the steering rate.
        wheels = np.arctan(v.wheelbase * traj.curvature)
        asked = np.abs(np.diff(wheels)) - rate * np.diff(traj.t)
        assert asked.max() <= 1e-6, f"{asked.max():.4f} rad beyond the rate"
        assert np.abs(traj.curvature).max() <= v.max_curvature * (1 + 1e-3)
