"""The kinematic smoothing stretch by stretch: where paths are cut, what is fitted, and a
stretch that cannot be smoothed kept as the search drove it while the rest is smoothed."""

import math

import numpy as np

import bevplan
from bevplan import PlannerConfig, scenarios
from bevplan.trajectory import Trajectory
from bevplan.verified_smoothing import (
    STRAIGHT_SAMPLES,
    Endpoints,
    check,
    cut_points,
    make_drivable,
    stretches,
)


def along_x(curvature: np.ndarray, direction: np.ndarray | None = None) -> Trajectory:
    """Samples 0.1 m apart on the x axis carrying ``curvature``: cut_points and stretches read
    only the arc length, the curvature and the direction."""
    n = len(curvature)
    s = np.arange(n) / 10
    return Trajectory(
        x=s.copy(),
        y=np.zeros(n),
        yaw=np.zeros(n),
        curvature=np.asarray(curvature, dtype=np.float64),
        s=s,
        direction=np.ones(n, dtype=np.int8) if direction is None else direction,
    )


def test_cuts_move_to_the_middle_of_the_nearest_long_straight_run() -> None:
    curvature = np.full(601, 0.05)  # 60 m: three stretches of 20 m, cut near 20 m and 40 m
    curvature[180:200] = 0.0  # a straight run, middle 189 (18.9 m)
    curvature[395 : 395 + STRAIGHT_SAMPLES - 1] = 0.0  # too short to cut in, though nearest
    curvature[420:450] = 0.0  # middle 434 (43.4 m)
    assert cut_points(along_x(curvature), 0, 600, 20.0) == [0, 189, 434, 600]


def test_without_a_straight_run_near_cuts_fall_at_equal_lengths() -> None:
    curvature = np.full(601, -0.05)
    curvature[560:590] = 0.0  # farther than half a stretch from either cut
    assert cut_points(along_x(curvature), 0, 600, 20.0) == [0, 200, 400, 600]
    # A segment shorter than a stretch is one stretch; a single sample has no stretch.
    assert cut_points(along_x(curvature), 100, 180, 20.0) == [100, 180]
    assert cut_points(along_x(curvature), 5, 5, 20.0) == [5]


def test_stretches_keep_one_gear_each_and_the_approach_whole() -> None:
    direction = np.concatenate([np.ones(300), -np.ones(301)]).astype(np.int8)
    raw = along_x(np.full(601, 0.05), direction)
    parts = stretches(raw, 10.0, approach_length=5.0)
    fitted = [part for part, fit in parts if fit]
    assert [fit for _part, fit in parts] == [True] * (len(parts) - 1) + [False]
    approach = parts[-1][0]
    assert raw.s[-1] - raw.s[approach.start] >= 5.0 and approach.stop == len(raw)
    # Neighbours share their cut sample: the whole path, no sample missing.
    for (a, _), (b, _) in zip(parts, parts[1:]):
        assert a.stop - 1 == b.start
    assert parts[0][0].start == 0
    for part in fitted:  # the cusp sample (299) is shared by the last forward stretch
        assert len(set(direction[part][1:].tolist())) == 1
    assert [part.stop - 1 for part in fitted].count(299) == 1


def test_a_stretch_that_cannot_be_smoothed_is_kept_and_the_rest_smoothed() -> None:
    s = scenarios.drivable(scenarios.HAUL_SEED)
    planner = bevplan.Planner(s.grid, PlannerConfig(profile="kinematic"))
    plan = planner.plan(s.start_pose, s.goal_pose)
    raw = plan.raw_path
    assert plan.ok and raw is not None
    middle = raw.s[-1] / 2
    window = (raw.s > middle - 3.0) & (raw.s < middle + 3.0)
    on_path = {(round(x, 9), round(y, 9)) for x, y in zip(raw.x, raw.y)}

    def refuses_smoothed_poses_mid_way(poses: np.ndarray) -> np.ndarray:
        """Collides wherever a pose near the middle of the path is not one of the search's."""
        hits = planner.trajectory_collides(poses)
        near = np.abs(poses[:, 0] - raw.x[window][:, None]).min(axis=0) < 0.05
        near &= np.abs(poses[:, 1] - raw.y[window][:, None]).min(axis=0) < 0.05
        off_path = np.array([(round(x, 9), round(y, 9)) not in on_path for x, y, _ in poses])
        return hits | (near & off_path)

    r = planner.config.resolution
    goal = Endpoints(
        (s.start[1] * r, s.start[0] * r, s.start_yaw),
        (s.goal[1] * r, s.goal[0] * r, s.goal_yaw),
        0.5,
        math.radians(5.0),
    )
    limit = planner.config.vehicle.max_curvature
    result = make_drivable(raw, 1.0, refuses_smoothed_poses_mid_way, limit, goal, deadline=math.inf)
    assert result.source == "partly smoothed", result.attempts
    assert result.attempts and all("footprint collides" in a for a in result.attempts)
    assert len({a.split(",")[0] for a in result.attempts}) <= 2  # the stretches around it
    traj = result.trajectory
    assert traj is not None
    assert check(traj, refuses_smoothed_poses_mid_way, limit, goal) is None
    kept = np.abs(traj.s - middle) < 2.0
    assert all((round(x, 9), round(y, 9)) in on_path for x, y in zip(traj.x[kept], traj.y[kept]))
    assert not all((round(x, 9), round(y, 9)) in on_path for x, y in zip(traj.x, traj.y))
    # Unhindered, every stretch is smoothed.
    assert plan.trajectory_source == "smoothed"
