"""Bad input gets a typed error that says what was wrong: every public entry point (the
planner, goals, configs, scenarios, map files that attack, the CLI), fuzzed too; never a crash,
a traceback or a silent wrong answer. Every test of bad input lives here."""

import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from PIL import Image

import bevplan
from bevplan import (
    Goal,
    InvalidConfigError,
    InvalidInputError,
    InvalidMapError,
    KinematicConfig,
    OccupiedError,
    OutOfBoundsError,
    PlannerConfig,
    Status,
    _core,
    scenarios,
)
from bevplan.maps import MapFormatError, load
from bevplan.tools.cli import main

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


def alias_bomb(levels: int) -> str:
    lines = ['a0: &a0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    for i in range(1, levels):
        lines.append(f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]")
    return (
        "\n".join(lines) + f"\nimage: m.png\nresolution: *a{levels - 1}\norigin: [0, 0, 0]\n"
        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.2\n"
    )


def test_map_files_that_attack_are_refused_cheaply(tmp_path: Path) -> None:
    (tmp_path / "bomb.yaml").write_text(alias_bomb(9))
    t = time.perf_counter()
    with pytest.raises(MapFormatError, match="anchors or aliases") as info:
        load(tmp_path / "bomb.yaml")
    assert time.perf_counter() - t < 1.0 and len(str(info.value)) < 300
    # A PNG whose header claims ~120 M pixels: refused from the header, without decoding.
    big = Image.new("1", (11000, 11000))
    big.save(tmp_path / "big.png", optimize=True)
    t = time.perf_counter()
    with pytest.raises(MapFormatError, match="exceeds the planner's limit"):
        load(tmp_path / "big.png", resolution=0.1)
    assert time.perf_counter() - t < 1.0
    # map_server reads `resolution: 1e-1` as a number; so does bevplan.
    Image.fromarray(np.full((10, 10), 255, dtype=np.uint8)).save(tmp_path / "m.png")
    (tmp_path / "m.yaml").write_text(
        "image: m.png\nresolution: 1e-1\norigin: [0, 0, 0]\n"
        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
    )
    assert load(tmp_path / "m.yaml").resolution == pytest.approx(0.1)


def plan_args(tmp_path: Path) -> list[str]:
    Image.fromarray(np.full((40, 60), 255, dtype=np.uint8)).save(tmp_path / "m.png")
    return [
        "plan",
        str(tmp_path / "m.png"),
        "--resolution",
        "0.1",
        "--start",
        "0.5",
        "0.5",
        "--goal",
        "5.5",
        "3.5",
    ]


@pytest.mark.parametrize(
    "extra, match",
    [
        (["--out", "{tmp}"], "is a folder"),
        (["--out", "/proc/nope/t.csv"], "cannot make the folder"),
        (["--out", "{tmp}/t.txt"], "suffix"),
        (["--plot", "{tmp}/f.xyz"], "suffix"),
        (["--plot", "/proc/nope/f.png"], "cannot make the folder"),
    ],
)
def test_the_cli_says_one_line_for_an_output_it_cannot_write(
    tmp_path: Path, capsys, extra, match
) -> None:
    args = plan_args(tmp_path) + [e.replace("{tmp}", str(tmp_path)) for e in extra]
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert match in err and "\n" not in err and "Traceback" not in err


class _no_raise:
    def __enter__(self) -> None:
        return None

    def __exit__(self, *exc: object) -> bool:
        return False


def test_the_cli_refuses_bad_counts_and_keeps_usage_errors_short(tmp_path: Path, capsys) -> None:
    for args in (
        ["bench", "--n", "-1"],
        ["plan"],
        ["demo", "--scenario", "zzz"],
        ["demo", "--out", "/proc/nope"],
    ):
        with pytest.raises(SystemExit) if args[0] != "demo" or "--out" not in args else _no_raise():
            code = main(args)
            assert code == 2
        err = capsys.readouterr().err.strip()
        assert err.startswith("bevplan") and "\n" not in err and "Traceback" not in err


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda p, k: k.plan(5, (1, 1, 0)), "start"),
        (lambda p, k: k.plan((1, 2), (3, 4, 0)), "start"),
        (lambda p, k: k.footprint_collides([1, 2]), "N x 3"),
        (lambda p, k: k.footprint_collides([["a", "b", "c"]]), "numbers"),
        (lambda p, k: k.footprint_collides(np.zeros((2, 3), dtype=complex)), "numbers"),
        (lambda p, k: k.plan((5, 5, 0j), (9, 9, 0.0)), "start yaw must be a number, got 0j"),
        (lambda p, k: k.plan((5, 5, 0.0), (9, 9, np.nan)), "goal yaw must be finite, got nan"),
        (lambda p, k: k.plan_pose(np.array([1, 1, 0], dtype=complex), (2, 2, 0)), "start must"),
        (lambda p, k: k.footprint_clearance(np.zeros((2, 4))), "N x 3"),
        (lambda p, k: p.min_clearance_along(np.zeros((2, 3))), "N x 2"),
        (lambda p, k: k.min_clearance_along([["a", "b"]]), "numbers"),
        (lambda p, k: p.min_clearance_along([[0.0, 0.0], [np.nan, 1.0]]), "not finite"),
        (lambda p, k: p.plan((1.5, 2), (3, 4)), "integers"),
        (lambda p, k: p.plan((1, 2, 3), (3, 4)), "pair"),
        (lambda p, k: PlannerConfig(alpha=10**400), "alpha"),
        (lambda p, k: PlannerConfig(max_expansions=10**400), "max_expansions"),
        (lambda p, k: bevplan.VehicleConfig(length=10**400), "vehicle.length"),
        (
            lambda p, k: k.plan_pose(
                (1.0, 1.0, 0.0), Goal((2.0, 2.0, 0.0), approach_length=10**400)
            ),
            r"goal\.approach_length is out of range, got 10{56}\.\.\.$",
        ),
    ],
)
def test_bad_arguments_raise_typed_errors(call, match) -> None:
    grid = np.zeros((60, 60), dtype=bool)
    grid_planner = bevplan.Planner(grid)
    truck = bevplan.Planner(grid, PlannerConfig(profile="kinematic", resolution=1.0))
    with pytest.raises(bevplan.InvalidInputError, match=match):
        call(grid_planner, truck)


def test_a_400_digit_integer_in_a_toml_config_is_a_typed_error(tmp_path: Path, capsys) -> None:
    path = tmp_path / "c.toml"
    path.write_text("alpha = " + "9" * 400 + "\n")
    with pytest.raises(bevplan.InvalidConfigError, match="alpha") as info:
        PlannerConfig.from_toml(path)
    assert len(str(info.value)) < 200
    Image.fromarray(np.full((10, 10), 255, dtype=np.uint8)).save(tmp_path / "m.png")
    assert (
        main(
            [
                "plan",
                str(tmp_path / "m.png"),
                "--resolution",
                "0.1",
                "--config",
                str(path),
                "--start",
                "0.1",
                "0.1",
                "--goal",
                "0.5",
                "0.5",
            ]
        )
        == 2
    )
    assert "Traceback" not in capsys.readouterr().err


def test_the_core_refuses_a_grid_whose_size_does_not_fit() -> None:
    from bevplan import _core

    # A view numpy would never read: only its shape reaches the core, which refuses it from that.
    big = np.lib.stride_tricks.as_strided(
        np.zeros(9, dtype=np.uint8), shape=(2**32 + 3, 3), strides=(3, 1)
    )
    with pytest.raises(bevplan.InvalidMapError, match="4294967299 x 3"):
        _core.Planner(big, 0.1, PlannerConfig().to_core())


# --- every public entry point, fuzzed: a result or a typed error, within the budget -----------


ANY_NUMBER = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-(10**30), 10**30),
    st.sampled_from([0, 1, -1, 1e-300, 1e300, 10**400]),
)
ANY_VALUE = st.one_of(
    ANY_NUMBER, st.booleans(), st.none(), st.text(max_size=5), st.lists(st.floats(), max_size=4)
)


def typed_or_result(call) -> None:
    try:
        result = call()
    except bevplan.InvalidInputError:
        return
    if isinstance(result, bevplan.Plan):
        assert result.status in tuple(Status)
        assert result.ok or result.message


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    values=st.dictionaries(
        st.sampled_from(
            [
                "alpha",
                "eps",
                "steer_weight",
                "max_steer_diff_deg",
                "goal_tolerance",
                "max_expansions",
                "max_planning_time",
                "search_threads",
                "smoothing",
                "sample_spacing",
                "resolution",
                "profile",
            ]
        ),
        ANY_VALUE,
        max_size=3,
    )
)
def test_fuzzed_planner_configs(values) -> None:
    typed_or_result(lambda: PlannerConfig(**values))


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    values=st.dictionaries(
        st.sampled_from([f.name for f in __import__("dataclasses").fields(KinematicConfig)]),
        ANY_VALUE,
        max_size=3,
    ),
    vehicle=st.dictionaries(
        st.sampled_from(["length", "width", "wheelbase", "rear_overhang", "max_steer_deg"]),
        ANY_VALUE,
        max_size=2,
    ),
)
def test_fuzzed_kinematic_and_vehicle_configs(values, vehicle) -> None:
    typed_or_result(lambda: KinematicConfig(**values))
    typed_or_result(lambda: bevplan.VehicleConfig(**vehicle))


SMALL_GRID = np.zeros((40, 40), dtype=bool)
SMALL_GRID[10:30, 20] = True
GRID_PLANNER = bevplan.Planner(SMALL_GRID, PlannerConfig(max_planning_time=0.5))
TRUCK = bevplan.Planner(
    np.zeros((120, 120), dtype=bool),
    PlannerConfig(
        profile="kinematic",
        resolution=0.5,
        max_planning_time=0.5,
        kinematic=KinematicConfig(allow_reverse=True),
    ),
)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    start=st.one_of(
        st.tuples(ANY_NUMBER, ANY_NUMBER), st.tuples(ANY_NUMBER, ANY_NUMBER, ANY_NUMBER), ANY_VALUE
    ),
    goal=st.one_of(st.tuples(ANY_NUMBER, ANY_NUMBER, ANY_NUMBER), ANY_VALUE),
    goal_fields=st.fixed_dictionaries(
        {
            "position_tolerance": ANY_NUMBER,
            "approach_length": ANY_NUMBER,
            "approach_direction": ANY_VALUE,
        }
    ),
)
def test_fuzzed_queries(start, goal, goal_fields) -> None:
    t = time.perf_counter()
    typed_or_result(lambda: GRID_PLANNER.plan(start, goal))
    typed_or_result(lambda: TRUCK.plan_pose(start, goal))
    typed_or_result(lambda: TRUCK.plan_pose(start, Goal(goal, **goal_fields)))
    typed_or_result(lambda: TRUCK.footprint_collides(start))
    typed_or_result(lambda: GRID_PLANNER.min_clearance_along([start, goal]))
    typed_or_result(lambda: TRUCK.min_clearance_along(start))
    assert time.perf_counter() - t < 2 * (0.5 * 1.1 + 0.2)


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    shape=st.tuples(st.integers(0, 5), st.integers(0, 5)),
    dtype=st.sampled_from([np.bool_, np.uint8, np.float32, np.int64, object]),
    resolution=ANY_NUMBER,
)
def test_fuzzed_grids(shape, dtype, resolution) -> None:
    typed_or_result(
        lambda: bevplan.Planner(np.zeros(shape, dtype=dtype), PlannerConfig(resolution=resolution))
    )


def test_an_array_of_the_wrong_shape_is_an_invalid_array_error_at_every_level() -> None:
    planner = bevplan.Planner(np.zeros((20, 20), dtype=bool))
    for check in (planner.footprint_collides, planner.footprint_motion_collides):
        with pytest.raises(bevplan.InvalidArrayError, match="N x 3"):
            check(np.zeros((4, 2)))
    with pytest.raises(bevplan.InvalidArrayError, match="N x 2"):
        planner.min_clearance_along(np.zeros((4, 3)))
    # The binding itself, past the package's checks, says the same and not InvalidMapError.
    core = planner._core
    for call in (core.footprint_collides, core.footprint_motion_collides):
        with pytest.raises(bevplan.InvalidArrayError, match="N x 3"):
            call(np.zeros((4, 2)))
    with pytest.raises(bevplan.InvalidArrayError, match="N x 2"):
        core.min_clearance_along(np.zeros((4, 3)))
    assert issubclass(bevplan.InvalidArrayError, bevplan.InvalidInputError)
    assert not issubclass(bevplan.InvalidArrayError, bevplan.InvalidMapError)


def _kinematic_planner(size: int = 200) -> bevplan.Planner:
    return bevplan.Planner(
        np.zeros((size, size), dtype=bool),
        PlannerConfig(profile="kinematic", vehicle=bevplan.maps.TPCAP_VEHICLE),
    )


@pytest.mark.parametrize("length", [1e7, 1e9, 1e10, 1e300])
def test_an_approach_longer_than_the_map_is_refused_at_once_and_said_briefly(length) -> None:
    planner = _kinematic_planner()
    goal = Goal((15.0, 10.0, 0.0), approach_length=length)
    t = time.perf_counter()
    with pytest.raises(bevplan.InvalidConfigError, match="longer than the map's diagonal") as e:
        planner.plan_pose((3.0, 10.0, 0.0), goal, max_planning_time=0.01)
    assert time.perf_counter() - t < 0.5
    assert len(str(e.value)) < 120


@pytest.mark.parametrize("yaw", [2 * np.pi * 1e15, 1e16, 1e300, -1e300])
def test_a_yaw_that_is_no_heading_is_refused_by_name(yaw: float) -> None:
    planner = _kinematic_planner()
    with pytest.raises(bevplan.OutOfBoundsError, match="goal yaw .* is not a heading"):
        planner.plan_pose((3.0, 10.0, 0.0), (15.0, 10.0, yaw))
    with pytest.raises(bevplan.OutOfBoundsError, match="start yaw .* is not a heading"):
        planner.plan_pose((3.0, 10.0, yaw), (15.0, 10.0, 0.0))
    # The core refuses it too, for callers that do not come through the package.
    core_goal = Goal((15.0, 10.0, 0.0)).to_core()
    core_goal.pose = (15.0, 10.0, yaw)
    with pytest.raises(bevplan.OutOfBoundsError, match="goal yaw"):
        planner._core.plan_pose((3.0, 10.0, 0.0), core_goal, None)
    # A heading of many turns within the limit is a heading: it plans.
    assert planner.plan_pose((3.0, 10.0, 0.0), (15.0, 10.0, 2 * np.pi * 1000)).ok


@pytest.mark.parametrize(
    "field", ["position_tolerance", "heading_tolerance_deg", "lateral_tolerance"]
)
def test_the_grid_profiles_refuse_goal_tolerances_they_cannot_honour(field: str) -> None:
    goal = Goal((5.0, 5.0, 0.0), **{field: 0.5})
    planner = bevplan.Planner(np.zeros((100, 100), dtype=bool))
    with pytest.raises(bevplan.InvalidConfigError, match=f"goal.{field} needs the kinematic"):
        planner.plan_pose((1.0, 1.0, 0.0), goal)
    grid_map = bevplan.maps.GridMap(np.zeros((100, 100), dtype=bool), 0.1)
    with pytest.raises(bevplan.InvalidConfigError, match=f"goal.{field} needs the kinematic"):
        grid_map.plan((1.0, 1.0), goal)


def _core_time(poses, directions, vehicle=None):
    return _core.time_parameterize(
        np.asarray(poses, dtype=np.float64),
        np.asarray(directions, dtype=np.int32),
        (vehicle or bevplan.VehicleConfig()).to_core(),
        np.inf,
    )


def test_the_speed_profile_refuses_what_no_vehicle_can_drive() -> None:
    from bevplan.processing.speed_profile import time_parameterize

    turn = bevplan.Trajectory(
        x=np.zeros(2),
        y=np.zeros(2),
        yaw=np.array([0.0, 1.0]),
        curvature=np.zeros(2),
        s=np.zeros(2),
        direction=np.ones(2, dtype=np.int8),
    )
    with pytest.raises(bevplan.InvalidArrayError, match="sample 1 turns in place"):
        time_parameterize(turn, bevplan.VehicleConfig())
    line = [[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.2, 0.0, 0.0]]
    with pytest.raises(bevplan.InvalidArrayError, match="sample 1 is not finite"):
        _core_time([line[0], [np.nan, 0.0, 0.0], line[2]], [1, 1, 1])
    with pytest.raises(bevplan.InvalidArrayError, match="sample 2 has direction 7"):
        _core_time(line, [1, 1, 7])
    bad = bevplan.VehicleConfig().to_core()
    bad.max_speed = -1.0
    with pytest.raises(bevplan.InvalidConfigError, match="vehicle.max_speed"):
        _core.time_parameterize(np.asarray(line), np.ones(3, dtype=np.int32), bad, np.inf)


def _tpcap_file(path: Path, polygons, start=(1.0, 1.0, 0.0), goal=(2.0, 2.0, 0.0)) -> Path:
    values = [*start, *goal, len(polygons), *[len(p) for p in polygons]]
    for p in polygons:
        values += list(np.asarray(p, dtype=float).ravel())
    path.write_text(",".join(f"{v:.9g}" for v in values))
    return path


def _star(vertices: int) -> np.ndarray:
    angle = np.linspace(0, 2 * np.pi, vertices, endpoint=False)
    radius = np.where(np.arange(vertices) % 2 == 0, 40.0, 5.0)
    return np.column_stack([50 + radius * np.cos(angle), 50 + radius * np.sin(angle)])


def test_tpcap_files_that_attack_are_read_or_refused_in_bounded_time(tmp_path: Path) -> None:
    from bevplan.maps import load_tpcap

    square = _tpcap_file(tmp_path / "square.csv", [[(0, 0), (780, 0), (780, 780), (0, 780)]])
    t = time.perf_counter()
    assert load_tpcap(square).grid_map.occupancy.mean() > 0.9  # 7960² cells
    star = _tpcap_file(tmp_path / "star.csv", [_star(1000)])
    assert load_tpcap(star).grid_map.occupancy.any()
    spikes = _tpcap_file(tmp_path / "spikes.csv", [_star(30000)])
    with pytest.raises(MapFormatError, match="polygon edges cross .* cells, more than 4 times"):
        load_tpcap(spikes)
    assert time.perf_counter() - t < 10.0
    far = _tpcap_file(tmp_path / "far.csv", [[(-1e308, 0), (1e308, 0), (0, 1e308)]])
    with pytest.raises(MapFormatError, match="exceeds the planner's limit"):
        load_tpcap(far)
    with pytest.raises(MapFormatError, match="exceeds the planner's limit"):
        load_tpcap(star, resolution=1e-310)
    counts = tmp_path / "counts.csv"
    counts.write_text("1,1,0,2,2,0,1,1e300," + ",".join(["0"] * 6))
    with pytest.raises(MapFormatError, match="add up to more vertices") as error:
        load_tpcap(counts)
    assert len(str(error.value)) < 160


def test_the_cli_refuses_a_zero_resolution_for_a_tpcap_case(tmp_path: Path, capsys) -> None:
    case = _tpcap_file(tmp_path / "case.csv", [[(4, 4), (6, 4), (6, 6)]])
    assert main(["plan", str(case), "--resolution", "0"]) == 2
    assert "resolution must be a positive number" in capsys.readouterr().err
