"""The kinematic smoothing stretch by stretch: where paths are cut, what is fitted, and a
stretch that cannot be smoothed kept as the search drove it while the rest is smoothed."""

import dataclasses
import math

import numpy as np
import pytest

import bevplan
from bevplan import InvalidConfigError, InvalidInputError, PlannerConfig, _core, scenarios
from bevplan.processing.verified_smoothing import (
    RETRIES,
    STRAIGHT_SAMPLES,
    Endpoints,
    Stretch,
    check,
    cut_points,
    fit_stretch,
    largest_curvature_jump,
    make_drivable,
    shape_problem,
    stretches,
)
from bevplan.trajectory import Trajectory
from oracles.shape_reference import reference_shape_problem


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


def test_a_failed_stretch_is_split_where_the_curvature_jumps_most() -> None:
    curvature = np.zeros(101)
    curvature[31:] = 0.05  # the motion arriving at sample 31 turns: the jump is at sample 30
    curvature[71:] = -0.05  # a larger jump at sample 70
    raw = along_x(curvature)
    assert largest_curvature_jump(raw, slice(0, 101)) == 70
    # Each piece keeps the pinned samples: 70 is too near the end of 0..71, 30 of 29..32.
    assert largest_curvature_jump(raw, slice(0, 72)) == 30
    assert largest_curvature_jump(raw, slice(28, 33)) == 30
    assert largest_curvature_jump(raw, slice(29, 33)) is None
    assert largest_curvature_jump(raw, slice(35, 65)) is None  # no jump inside


def driven(curvature: np.ndarray, step: float = 0.1) -> Trajectory:
    """The path driven forward from the origin along x with ``curvature`` per sample (that of
    the motion arriving at it), each motion an exact arc."""
    n = len(curvature)
    x, y, yaw = np.zeros(n), np.zeros(n), np.zeros(n)
    for i in range(1, n):
        k, turn = curvature[i], curvature[i] * step
        yaw[i] = yaw[i - 1] + turn
        chord = step if k == 0 else 2 * math.sin(turn / 2) / k
        x[i] = x[i - 1] + chord * math.cos(yaw[i - 1] + turn / 2)
        y[i] = y[i - 1] + chord * math.sin(yaw[i - 1] + turn / 2)
    s = np.arange(n) * step
    return Trajectory(x=x, y=y, yaw=yaw, curvature=np.asarray(curvature, float), s=s)


def fit_in_the_open(curvature: np.ndarray, max_curvature: float) -> list[Stretch]:
    """The path ``driven`` with ``curvature``, fitted as one stretch (smoothing 1) where nothing
    collides."""
    free = lambda poses: np.zeros(len(poses), dtype=bool)
    raw = driven(curvature)
    return fit_stretch(raw, slice(0, len(raw)), 1.0, free, max_curvature, deadline=math.inf)


def test_a_stretch_whose_pinned_samples_change_curvature_is_cut_off_there() -> None:
    # A short turn at full lock, then straight: a spline pinned to the first three samples
    # leaves the start at a heading off the path's, which the start pose would refuse.
    curvature = np.zeros(60)
    curvature[1:3] = 0.5
    pieces = fit_in_the_open(curvature, 0.6)
    # Every factor failed: the heading, or the curvature once the spline follows the turn.
    failures = pieces[0].failures
    assert len(failures) == RETRIES + 2 and "first heading" in failures[0]
    assert all("first heading" in f or "curvature" in f for f in failures)
    # Cut where the turn ends: its three samples are the search's, the straight is fitted.
    assert len(pieces[0].trajectory) == 3
    assert pieces[0].factor is None and not pieces[0].kept
    assert pieces[1].factor == 1.0 and len(pieces) == 2


def test_a_stretch_verified_at_a_smaller_factor_tells_the_fits_refused_before() -> None:
    # An 8 m arc whose limit is 5 % above its curvature: the smoothing spline through the whole
    # stretch overshoots at every factor; after the cut at the arc's start, the second piece
    # verifies only at s = 1/256, and says why the four larger factors were refused.
    curvature = np.zeros(200)
    curvature[60:140] = 0.05
    pieces = fit_in_the_open(curvature, 0.0525)
    assert [piece.factor for piece in pieces] == [1.0, 1.0 / 256]
    refused = [failure.split(": ")[0].split(", ")[1] for failure in pieces[1].failures]
    assert refused == ["s=1", "s=0.25", "s=0.0625", "s=0.015625"]
    assert all("curvature" in failure for failure in pieces[1].failures)


def test_the_100_m_road_whose_s_turn_no_factor_fits_is_smoothed_in_pieces() -> None:
    s = scenarios.drivable(0)
    plan = bevplan.Planner(s.grid, PlannerConfig(profile="kinematic")).plan(
        s.start_pose, s.goal_pose
    )
    assert plan.trajectory_source == "smoothed", plan.smoothing_attempts
    # Its 25 m stretch failed at every factor, interpolation too; both halves then verified.
    failed = [attempt.split(",")[0] for attempt in plan.smoothing_attempts]
    assert failed == ["16.5-41.6 m"] * (RETRIES + 2), plan.smoothing_attempts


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
    # The refusal is what failed them (a spline through the search's arcs can also overshoot
    # the curvature limit, as smoothing less closely does), and only the stretches round it
    # failed (and the pieces they were split into).
    assert any("footprint collides" in a for a in result.attempts), result.attempts
    for attempt in result.attempts:
        begin, end = (float(v) for v in attempt.split(" m,")[0].split("-"))
        assert begin < middle + 3.0 and end > middle - 3.0, attempt
    traj = result.trajectory
    assert traj is not None
    assert check(traj, refuses_smoothed_poses_mid_way, limit, goal) is None
    kept = np.abs(traj.s - middle) < 2.0
    assert all((round(x, 9), round(y, 9)) in on_path for x, y in zip(traj.x[kept], traj.y[kept]))
    assert not all((round(x, 9), round(y, 9)) in on_path for x, y in zip(traj.x, traj.y))
    # Unhindered, every stretch is smoothed.
    assert plan.trajectory_source == "smoothed"


def wobbly(rng: np.random.Generator) -> Trajectory:
    """Random samples near the limits: arcs whose curvature steps, spacing near 0.1 m, heading
    noise and gear changes, so that every check both passes and fails now and then."""
    n = int(rng.integers(1, 120))
    step = rng.uniform(0.05, 0.1, n)
    if rng.random() < 0.1:
        step[rng.integers(n)] = 0.12
    curvature = np.repeat(rng.uniform(-0.1, 0.1, n // 10 + 1), 10)[:n]
    direction = np.where(np.cumsum(rng.random(n) < 0.03) % 2 == 0, 1, -1).astype(np.int8)
    heading = np.cumsum(curvature * step * direction) + rng.normal(0, 2e-4, n)
    x = np.cumsum(step * np.cos(heading) * direction)
    y = np.cumsum(step * np.sin(heading) * direction)
    yaw = np.angle(np.exp(1j * (heading + rng.normal(0, 5e-4, n))))
    return Trajectory(x=x, y=y, yaw=yaw, curvature=curvature, s=np.zeros(n), direction=direction)


def test_the_core_shape_checks_agree_with_numpy_on_random_samples() -> None:
    rng = np.random.default_rng(7)
    found: dict[str, int] = {}
    for _ in range(2000):
        traj = wobbly(rng)
        limit = float(rng.uniform(0.09, 0.11))
        expected = reference_shape_problem(traj, limit)
        assert shape_problem(traj, limit) == expected
        kind = "none" if expected is None else expected.split(" ")[0]
        found[kind] = found.get(kind, 0) + 1
    # Each check decided some of the cases.
    assert set(found) == {"none", "samples", "curvature", "sampled", "heading"}, found


def test_the_core_shape_checks_refuse_bad_input() -> None:
    with pytest.raises(InvalidConfigError, match="max_curvature"):
        _core.ShapeLimits(0.0)
    with pytest.raises(InvalidConfigError, match="max_spacing"):
        _core.ShapeLimits(0.1, float("nan"))
    with pytest.raises(InvalidInputError, match="N curvatures"):
        _core.shape_problem(np.zeros((3, 3)), np.zeros(2), np.ones(3), _core.ShapeLimits(0.1))
    with pytest.raises(InvalidInputError, match="N x 3 poses"):
        _core.shape_problem(np.zeros((3, 2)), np.zeros(3), np.ones(3), _core.ShapeLimits(0.1))


def test_the_verifier_holds_the_goal_to_its_lateral_and_longitudinal_tolerances() -> None:
    from bevplan.processing.verified_smoothing import Endpoints, check

    x = np.arange(0.0, 10.01, 0.1)
    line = Trajectory(
        x=x,
        y=np.zeros_like(x),
        yaw=np.zeros_like(x),
        curvature=np.zeros_like(x),
        s=x.copy(),
        direction=np.ones(len(x), dtype=np.int8),
    )
    free = lambda poses: np.zeros(len(poses), dtype=bool)
    # The goal lies 0.2 m to the left of where the line ends: within 0.5 m, but not laterally
    # within 0.1 m; 0.1 m beyond the end along the heading.
    goal = Endpoints((0.0, 0.0, 0.0), (10.1, 0.2, 0.0), 0.5, 0.1)
    assert check(line, free, 0.1, goal) is None
    lateral = dataclasses.replace(goal, lateral_tolerance=0.1)
    assert check(line, free, 0.1, lateral) == "the trajectory ends 0.200 m off the goal, laterally"
    along = dataclasses.replace(goal, longitudinal_tolerance=0.05)
    assert "0.100 m off the goal, longitudinally" in check(line, free, 0.1, along)
