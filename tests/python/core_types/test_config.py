"""PlannerConfig: defaults, validation, dict and TOML round trips."""

import math
from pathlib import Path

import pytest

from bevplan import InvalidConfigError, KinematicConfig, PlannerConfig, VehicleConfig


def test_defaults_are_the_papers() -> None:
    c = PlannerConfig()
    assert (c.profile, c.resolution, c.alpha, c.eps, c.steer_weight, c.max_steer_diff_deg) == (
        "paper",
        0.1,
        1.0,
        1.0,
        0.5,
        45.0,
    )


@pytest.mark.parametrize(
    "field, value",
    [
        ("alpha", math.nan),
        ("alpha", -1.0),
        ("eps", 0.0),
        ("eps", math.inf),
        ("steer_weight", -0.5),
        ("max_steer_diff_deg", 181.0),
        ("goal_tolerance", -1.0),
        ("max_expansions", -1),
        ("max_planning_time", 0.0),
        ("max_planning_time", math.nan),
        ("resolution", 0.0),
        ("resolution", -0.1),
        ("smoothing", -1.0),
        ("sample_spacing", 0.0),
        ("alpha", "1.0"),
        ("max_expansions", 2.5),
        ("alpha", True),
        ("profile", "dijkstra"),
        ("search_threads", 0),
        ("search_threads", 3),
        ("search_threads", 2.0),
        ("search_threads", 2**40),
        ("max_expansions", 2**70),
    ],
)
def test_bad_values_are_refused_by_name(field: str, value: object) -> None:
    with pytest.raises(InvalidConfigError, match=field if field != "profile" else "profile"):
        PlannerConfig(**{field: value})


def test_invalid_config_is_a_value_error() -> None:
    with pytest.raises(ValueError):
        PlannerConfig(alpha=-1)


def test_dict_round_trip_and_unknown_keys() -> None:
    c = PlannerConfig(profile="astar", alpha=2.0, max_expansions=10)
    assert PlannerConfig.from_dict(c.to_dict()) == c
    with pytest.raises(InvalidConfigError, match="unknown config key.*alpah"):
        PlannerConfig.from_dict({"alpah": 1.0})


def test_from_toml(tmp_path: Path) -> None:
    path = tmp_path / "cfg.toml"
    path.write_text('[planner]\nprofile = "astar"\nalpha = 3.0\nmax_planning_time = 0.5\n')
    c = PlannerConfig.from_toml(path)
    assert (c.profile, c.alpha, c.max_planning_time) == ("astar", 3.0, 0.5)
    path.write_text("alpha = 2.0\n")
    assert PlannerConfig.from_toml(path).alpha == 2.0


@pytest.mark.parametrize(
    "text, problem",
    [
        ("alpha = = 1", "not valid TOML"),
        ("alpha = -2.0", "alpha"),
        ("colour = 'red'", "unknown config key"),
    ],
)
def test_bad_toml_names_file_and_problem(tmp_path: Path, text: str, problem: str) -> None:
    path = tmp_path / "cfg.toml"
    path.write_text(text)
    with pytest.raises(InvalidConfigError, match=problem) as info:
        PlannerConfig.from_toml(path)
    assert str(path) in str(info.value)


def test_missing_toml(tmp_path: Path) -> None:
    with pytest.raises(InvalidConfigError, match="cannot read"):
        PlannerConfig.from_toml(tmp_path / "none.toml")


@pytest.mark.parametrize(
    "python_type, core_type",
    [
        (PlannerConfig, "PlannerConfig"),
        (KinematicConfig, "KinematicConfig"),
        (VehicleConfig, "VehicleConfig"),
    ],
)
def test_every_cpp_field_has_its_python_twin_with_the_same_default(python_type, core_type) -> None:
    import dataclasses

    from bevplan import _core
    from bevplan.config import core_fields

    core = getattr(_core, core_type)()
    python = python_type()
    names = {f.name for f in dataclasses.fields(python_type)}
    for name in core_fields(core):
        assert name in names, f"{core_type}.{name} has no Python twin"
        if name in ("profile", "vehicle", "kinematic"):
            continue
        assert getattr(python, name) == getattr(core, name), name
    # The Python-only settings are the ones the C++ core does not use.
    assert names - set(core_fields(core)) <= {"resolution", "smoothing", "sample_spacing"}
    round_trip = python.to_core()
    for name in core_fields(core):
        if name not in ("profile", "vehicle", "kinematic"):
            assert getattr(round_trip, name) == getattr(core, name), name
