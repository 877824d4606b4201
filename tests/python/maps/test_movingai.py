"""The baseline against real data: MovingAI optimal lengths, and the loader's errors."""

from pathlib import Path

import numpy as np
import pytest

import bevplan
from bevplan import PlannerConfig
from bevplan.maps import MapFormatError, read_movingai, read_scenarios

MAPS = [
    "Berlin_0_256",
    "Boston_0_256",
    "Paris_0_512",
    "NewYork_0_1024",
    "den520d",
    "brc202d",
    "maze512-8-0",
    "random512-10-0",
    "32room_000",
]
LINES_PER_MAP = 200


@pytest.mark.parametrize("name", MAPS)
def test_astar_matches_movingai_optima(shared_data: Path, name: str) -> None:
    grid_map = read_movingai(shared_data / "movingai" / f"{name}.map")
    entries = read_scenarios(shared_data / "movingai" / f"{name}.map.scen")
    assert len(entries) >= LINES_PER_MAP
    # Evenly spread over the file, so every bucket (short to long) is sampled.
    picks = np.linspace(0, len(entries) - 1, LINES_PER_MAP).round().astype(int)
    # Interpolating splines (s = 0) keep the smoothing step cheap on these long unit-cell paths.
    config = PlannerConfig(profile="astar", resolution=1.0, smoothing=0.0)
    planner = bevplan.Planner(grid_map.occupancy, config)
    for i in picks:
        entry = entries[i]
        assert (entry.height, entry.width) == grid_map.shape
        result = planner.plan(entry.start, entry.goal)
        assert result.ok, (name, i, result.message)
        # City files print 8 decimals; the others about 6 significant digits.
        assert result.cost == pytest.approx(entry.optimal_length, rel=1e-5, abs=5e-3), (name, i)
        if name in ("Berlin_0_256", "Boston_0_256", "Paris_0_512", "NewYork_0_1024"):
            assert abs(result.cost - entry.optimal_length) < 1e-6, (name, i)


def test_crlf_and_lf_maps_read_alike(tmp_path: Path) -> None:
    body = "type octile\nheight 2\nwidth 3\nmap\n.@T\nGS.\n"
    (tmp_path / "lf.map").write_bytes(body.encode())
    (tmp_path / "crlf.map").write_bytes(body.replace("\n", "\r\n").encode())
    a = read_movingai(tmp_path / "lf.map")
    b = read_movingai(tmp_path / "crlf.map")
    np.testing.assert_array_equal(a.occupancy, [[False, True, True], [False, False, False]])
    np.testing.assert_array_equal(a.occupancy, b.occupancy)


@pytest.mark.parametrize(
    "content, problem",
    [
        ("type octile\nheight 2\nwidth 2\nmap\n..\n", "header says 2 rows"),
        ("type octile\nheight 1\nwidth 3\nmap\n..\n", "row 1 has 2 characters"),
        ("type octile\nheight 1\nwidth 2\nmap\n.X\n", "unknown map character"),
        ("type hex\nheight 1\nwidth 2\nmap\n..\n", "type must be 'octile'"),
        ("type octile\nheight one\nwidth 2\nmap\n..\n", "must be integers"),
        ("type octile\nwidth 2\nmap\n..\n", "lacks 'height'"),
        ("type octile\nheight 1\nwidth 2\n..\n", "line 4: expected a 'key value'"),
        ("type octile\nheight 1\nwidth 2\n", "no 'map' line"),
    ],
)
def test_malformed_map_names_file_and_problem(tmp_path: Path, content: str, problem: str) -> None:
    path = tmp_path / "bad.map"
    path.write_text(content)
    with pytest.raises(MapFormatError, match=problem) as info:
        read_movingai(path)
    assert str(path) in str(info.value)
    assert isinstance(info.value, ValueError)


def test_missing_file_is_a_format_error(tmp_path: Path) -> None:
    with pytest.raises(MapFormatError, match="cannot read"):
        read_movingai(tmp_path / "absent.map")


def test_malformed_scenario_lines(tmp_path: Path) -> None:
    path = tmp_path / "bad.map.scen"
    path.write_text("version 1\n0\tm.map\t3\t3\t0\t0\t2\tx\t2.8\n")
    with pytest.raises(MapFormatError, match="line 2: expected 9 fields|bad number"):
        read_scenarios(path)
    path.write_text("0\tm.map\t3\t3\t0\t0\t2\t2\t2.8\n")
    with pytest.raises(MapFormatError, match="version 1"):
        read_scenarios(path)
