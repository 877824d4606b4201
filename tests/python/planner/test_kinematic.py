"""The kinematic profile from Python: drivable scenarios, the independent drivability checks,
verification and its fallback."""

import math

import numpy as np
import pytest

import bevplan
from bevplan import KinematicConfig, PlannerConfig, Status, VehicleConfig, scenarios
from bevplan.processing.verified_smoothing import Endpoints, check, make_drivable, segments
from oracles.drivability import drivability_problems, grid_pose
from oracles.shape_reference import menger_curvature

N_SCENARIOS = 100


def test_vehicle_defaults_and_radius() -> None:
    v = VehicleConfig()
    assert v.length == pytest.approx(10.5) and v.width == pytest.approx(6.5)
    assert v.min_turning_radius == pytest.approx(4.6 / math.tan(math.radians(24.0)))
    assert v.min_turning_radius > 10.0


def test_drivable_scenarios_are_sized_to_the_truck() -> None:
    v = VehicleConfig()
    s = scenarios.drivable(3)
    assert s.grid.shape == (1000, 1000) and s.resolution == 0.1
    assert s.road_width.min() >= v.width + 3.0 - 1e-9
    x, y = s.centreline[:, 0], s.centreline[:, 1]
    kappa = menger_curvature(x, y)
    assert kappa.max() <= 1.0 / (1.5 * v.min_turning_radius) * 1.01
    planner = bevplan.Planner(s.grid, PlannerConfig(profile="kinematic"))
    assert not planner.footprint_collides([grid_pose(s, "start"), grid_pose(s, "goal")]).any()


def test_kinematic_succeeds_on_100_seeded_drivable_scenarios() -> None:
    failures, problems, not_smoothed = [], [], []
    for seed in range(N_SCENARIOS):
        s = scenarios.drivable(seed)
        planner = bevplan.Planner(s.grid, PlannerConfig(profile="kinematic"))
        plan = planner.plan(s.start_pose, s.goal_pose)
        if not plan.ok:
            failures.append((seed, plan.status, plan.message))
            continue
        found = drivability_problems(planner, plan, grid_pose(s, "start"), grid_pose(s, "goal"))
        if found:
            problems.append((seed, found))
        if plan.trajectory_source != "smoothed":
            not_smoothed.append((seed, plan.trajectory_source))
    assert len(failures) <= 2, failures
    assert problems == []
    assert len(not_smoothed) <= 5, not_smoothed


def test_built_in_haul_scenario_and_trajectory_columns() -> None:
    s = scenarios.drivable(scenarios.HAUL_SEED, name="haul")
    planner = bevplan.Planner(s.grid, PlannerConfig(profile="kinematic"))
    plan = planner.plan(s.start_pose, s.goal_pose)
    assert plan.ok and plan.trajectory_source in ("smoothed", "raw")
    assert drivability_problems(planner, plan, grid_pose(s, "start"), grid_pose(s, "goal")) == []
    m = plan.metrics
    assert m.footprint_collisions == 0 and m.min_footprint_clearance > 0
    assert m.max_curvature <= m.curvature_limit * (1 + 1e-4)
    assert m.cusps == 0
    assert set(np.unique(plan.trajectory.direction)) == {1}
    assert plan.poses.shape[1] == 3 and len(plan.poses) > 100


def test_grid_profile_paths_are_not_truck_drivable() -> None:
    """The point of the kinematic profile: the paper's path makes the truck's body hit rock."""
    s = scenarios.drivable(scenarios.HAUL_SEED)
    plan = bevplan.plan(s.grid, s.start, s.goal, PlannerConfig(profile="paper"))
    assert plan.ok and plan.metrics.footprint_collisions > 0


def dead_end():
    grid = np.zeros((150, 400), dtype=bool)  # 80 m x 30 m at 0.2 m
    grid[:51, :] = True  # y <= 10 m
    grid[100:, :] = True  # y >= 20 m
    grid[:, 350:] = True  # x >= 70 m
    return grid


def test_reverse_out_of_a_dead_end() -> None:
    config = PlannerConfig(
        profile="kinematic",
        resolution=0.2,
        max_planning_time=2.0,
        kinematic=KinematicConfig(allow_reverse=True),
    )
    planner = bevplan.Planner(dead_end(), config)
    start, goal = (40.0, 15.0, 0.0), (15.0, 15.0, 0.0)
    plan = planner.plan_pose(start, goal)
    assert plan.ok, plan.message
    assert (plan.trajectory.direction == -1).any()
    assert drivability_problems(planner, plan, start, goal) == []
    forward_only = bevplan.Planner(dead_end(), config.replace(kinematic=KinematicConfig()))
    stuck = forward_only.plan_pose(start, goal)
    assert stuck.status is Status.NO_PATH
    # Both passes said what they searched under: the finer one's limits, the first one's step.
    assert "primitives of 0.53 m" in stuck.message
    assert "a first pass with primitives of 1.06 m" in stuck.message


def test_200_m_roads_are_driven_where_bins_prune_a_narrow_passage() -> None:
    # On seed 0 the first pass's bins prune the one pose that passes a narrow stretch; the finer
    # pass drives it.
    for seed in range(3):
        s = scenarios.drivable(seed, size=2000)
        planner = bevplan.Planner(s.grid, PlannerConfig(profile="kinematic"))
        plan = planner.plan(s.start_pose, s.goal_pose)
        assert plan.ok, (seed, plan.message)
        found = drivability_problems(planner, plan, grid_pose(s, "start"), grid_pose(s, "goal"))
        assert found == [], (seed, found)
        # Smoothed stretch by stretch: one factor for all of a 200 m path often fails them all.
        assert plan.trajectory_source == "smoothed", (seed, plan.smoothing_attempts)


def yard_and_dead_end() -> np.ndarray:
    """An open yard (x < 30 m) and a 10 m wide dead-end corridor off it (30-70 m)."""
    grid = np.ones((300, 400), dtype=bool)  # 80 m x 60 m at 0.2 m
    grid[:, :150] = False  # the yard
    grid[125:176, 150:350] = False  # the corridor, y 25-35 m
    return grid


def test_cusps_respect_the_minimum_segment_length() -> None:
    # Facing into the dead end, the goal in the yard facing north: reverse out, then forward.
    config = PlannerConfig(
        profile="kinematic",
        resolution=0.2,
        max_planning_time=5.0,
        kinematic=KinematicConfig(allow_reverse=True, min_segment_length=4.0),
    )
    planner = bevplan.Planner(yard_and_dead_end(), config)
    start, goal = (55.0, 30.0, 0.0), (12.0, 45.0, math.pi / 2)
    plan = planner.plan_pose(start, goal)
    assert plan.ok, plan.message
    traj = plan.trajectory
    assert traj.cusps >= 1 and plan.metrics.cusps == traj.cusps
    parts = segments(traj.direction)
    for part in parts[:-1]:  # every stretch that ends in a cusp
        assert traj.s[part][-1] - traj.s[part][0] >= 4.0 - 1e-6
    assert drivability_problems(planner, plan, start, goal) == []


def test_trajectory_collides_is_each_pose_or_its_motion_on() -> None:
    """The per-pose answer, each pose or the motion on to the next, without testing the poses
    whose motion on is free (such a motion is free at its first pose too)."""
    rng = np.random.default_rng(9)
    grid = rng.random((500, 500)) < 0.0002  # scattered rocks: walks that hit some, miss others
    planner = bevplan.Planner(grid, PlannerConfig(profile="kinematic"))
    reported, mixed = 0, 0
    for _ in range(40):
        start = rng.uniform([10.0, 10.0, -np.pi], [40.0, 40.0, np.pi])
        poses = start + np.cumsum(rng.normal(0.0, [0.4, 0.4, 0.05], size=(30, 3)), axis=0)
        expected = planner.footprint_collides(poses)
        expected[:-1] |= planner.footprint_motion_collides(poses)
        hits = planner.trajectory_collides(poses)
        assert hits.dtype == np.bool_
        assert np.array_equal(hits, expected)
        reported += int(hits.sum())
        mixed += 0 < hits.sum() < len(poses)
    assert 200 < reported < 1000 and mixed >= 5
    single = poses[:1]
    assert np.array_equal(planner.trajectory_collides(single), planner.footprint_collides(single))


def test_verification_rejects_and_falls_back_to_raw() -> None:
    s = scenarios.drivable(scenarios.HAUL_SEED)
    planner = bevplan.Planner(s.grid, PlannerConfig(profile="kinematic"))
    plan = planner.plan(s.start_pose, s.goal_pose)
    from bevplan.trajectory import Trajectory, arc_length

    raw = Trajectory(
        x=plan.poses[:, 0],
        y=plan.poses[:, 1],
        yaw=plan.poses[:, 2],
        curvature=np.zeros(len(plan.poses)),
        s=arc_length(plan.poses[:, 0], plan.poses[:, 1]),
    )
    goal = Endpoints(grid_pose(s, "start"), grid_pose(s, "goal"), 0.5, math.radians(5))
    assert check(raw, planner.trajectory_collides, 0.0969, goal) is None
    # A curvature limit no smoothing can meet: every smoothed candidate is refused.
    strict = make_drivable(raw, 1.0, planner.trajectory_collides, 0.01, goal, deadline=math.inf)
    assert strict.source == "none" or strict.source == "raw"
    assert all("curvature" in a for a in strict.attempts)
    # A collision check that refuses everything leaves nothing to return.
    always = make_drivable(
        raw, 1.0, lambda p: np.ones(len(p), dtype=bool), 0.0969, goal, deadline=math.inf
    )
    assert always.trajectory is None and always.source == "none"
    assert always.attempts[-1].startswith("raw: footprint collides")
    # An expired budget stops the smoothing.
    late = make_drivable(raw, 1.0, planner.trajectory_collides, 0.0969, goal, deadline=0.0)
    assert late.timed_out and late.trajectory is None


def test_check_names_each_problem() -> None:
    x = np.linspace(0, 5, 51)
    from bevplan.trajectory import Trajectory

    ok = Trajectory(
        x=x, y=np.zeros_like(x), yaw=np.zeros_like(x), curvature=np.zeros_like(x), s=x.copy()
    )
    free = lambda p: np.zeros(len(p), dtype=bool)
    goal = Endpoints((0, 0, 0), (5, 0, 0), 0.5, 0.1)
    assert check(ok, free, 0.1, goal) is None
    sparse = Trajectory(
        x=x[::3], y=np.zeros(17), yaw=np.zeros(17), curvature=np.zeros(17), s=x[::3]
    )
    assert "apart" in check(sparse, free, 0.1, goal)
    bent = Trajectory(
        x=x, y=np.zeros_like(x), yaw=np.zeros_like(x), curvature=np.full_like(x, 0.2), s=x.copy()
    )
    assert "curvature" in check(bent, free, 0.1, goal)
    jump = Trajectory(
        x=x,
        y=np.zeros_like(x),
        yaw=np.where(x > 2, 0.3, 0.0),
        curvature=np.zeros_like(x),
        s=x.copy(),
    )
    assert "heading jumps" in check(jump, free, 0.1, goal)
    assert "end at the goal" in check(ok, free, 0.1, Endpoints((0, 0, 0), (9, 0, 0), 0.5, 0.1))


def test_kinematic_needs_poses_and_fitting_endpoints() -> None:
    s = scenarios.drivable(3)
    planner = bevplan.Planner(s.grid, PlannerConfig(profile="kinematic"))
    with pytest.raises(bevplan.InvalidInputError, match=r"\(row, col, yaw\)"):
        planner.plan(s.start, s.goal)
    with pytest.raises(bevplan.OccupiedError, match="footprint"):
        planner.plan_pose((0.5, 50.0, 0.0), grid_pose(s, "goal"))
    with pytest.raises(bevplan.OutOfBoundsError):
        planner.plan_pose((-5.0, 50.0, 0.0), grid_pose(s, "goal"))
    with pytest.raises(bevplan.InvalidInputError, match="finite"):
        planner.plan_pose((math.nan, 50.0, 0.0), grid_pose(s, "goal"))


@pytest.mark.parametrize(
    "section, field, value",
    [
        ("vehicle", "length", 0.0),
        ("vehicle", "wheelbase", 50.0),
        ("vehicle", "max_steer_deg", 90.0),
        ("vehicle", "rear_overhang", -1.0),
        ("kinematic", "heading_bins", 4),
        ("kinematic", "steer_fraction", 1.5),
        ("kinematic", "collision_step", 0.5),
        ("kinematic", "reverse_penalty", 0.5),
        ("kinematic", "heuristic_weight", 0.5),
        ("kinematic", "allow_reverse", 1),
        ("kinematic", "heading_bins", 2**40),
    ],
)
def test_bad_vehicle_and_kinematic_values(section: str, field: str, value: object) -> None:
    cls = VehicleConfig if section == "vehicle" else KinematicConfig
    with pytest.raises(bevplan.InvalidConfigError, match=f"{section}.{field}"):
        cls(**{field: value})


def test_nested_config_round_trip(tmp_path) -> None:
    c = PlannerConfig(
        profile="kinematic",
        vehicle=VehicleConfig(width=5.0),
        kinematic=KinematicConfig(allow_reverse=True),
    )
    assert PlannerConfig.from_dict(c.to_dict()) == c
    path = tmp_path / "truck.toml"
    path.write_text(
        '[planner]\nprofile = "kinematic"\n[vehicle]\nwidth = 5.5\n'
        "[kinematic]\nallow_reverse = true\n"
    )
    loaded = PlannerConfig.from_toml(path)
    assert loaded.vehicle.width == 5.5 and loaded.kinematic.allow_reverse
    with pytest.raises(bevplan.InvalidConfigError, match="vehicle.colour"):
        PlannerConfig.from_dict({"vehicle": {"colour": "yellow"}})


def test_a_car_crosses_open_walled_yards_in_few_expansions() -> None:
    """PythonRobotics' scene and seeded yards like it. The obstacle heuristic does not see that
    a car must swing wide round a wall's end, so each tree used to flood the near side of the
    wall (114,394 expansions on PythonRobotics' scene); now the trees join there, and the open
    ground is crossed in doubled primitives."""
    yards = [scenarios.python_robotics()] + [scenarios.walled_yard(seed) for seed in range(8)]
    expansions = []
    for yard in yards:
        planner = bevplan.Planner(yard.grid, yard.config().replace(max_planning_time=60.0))
        plan = planner.plan_pose(yard.start, yard.goal)
        assert plan.ok, (yard.name, plan.message)
        assert drivability_problems(planner, plan, yard.start, yard.goal) == [], yard.name
        expansions.append(plan.expansions)
    assert max(expansions) < 10_000 and float(np.median(expansions)) < 3_000, expansions
