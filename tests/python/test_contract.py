"""The contract under attack: one consistent map, budgets and huge values, map files that
attack, the CLI without tracebacks, Ctrl-C, and typed errors for every kind of bad argument."""

import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from PIL import Image

import bevplan
from bevplan import Goal, KinematicConfig, PlannerConfig, Status
from bevplan.cli import main
from bevplan.maps import MapFormatError, load


@pytest.mark.parametrize("layout", ["contiguous", "strided"])
def test_the_planner_searches_and_checks_the_map_it_copied(layout: str) -> None:
    base = np.zeros((40, 60), dtype=bool)
    grid = base if layout == "contiguous" else np.zeros((40, 120), dtype=bool)[:, ::2]
    planner = bevplan.Planner(grid, PlannerConfig(profile="astar"))
    grid[:, 30] = True  # a wall after construction: the planner does not see it
    grid[5, 5] = True  # nor an obstacle on the start
    plan = planner.plan((5, 5), (5, 55))
    assert plan.ok and len(plan.cells) == 51
    assert not planner.grid.any()
    with pytest.raises(ValueError):
        planner.grid[0, 0] = True  # the snapshot is read-only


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


def test_a_wide_goal_tolerance_keeps_the_paper_search_in_its_budget() -> None:
    grid = np.zeros((1500, 1500), dtype=bool)
    grid[:, 700] = True
    config = PlannerConfig(goal_tolerance=1e12, max_planning_time=0.05)
    planner = bevplan.Planner(grid, config)
    t = time.perf_counter()
    plan = planner.plan((10, 10), (10, 1400))
    assert time.perf_counter() - t < 0.05 * 1.1 + 0.5  # the search, and Python round it
    assert plan.status in (Status.SUCCESS, Status.TIMEOUT)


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


class _no_raise:
    def __enter__(self) -> None:
        return None

    def __exit__(self, *exc: object) -> bool:
        return False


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
