"""``bevplan plan`` and ``bevplan bench`` from the shell."""

import csv
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from bevplan.tools.cli import main
from conftest import REPO


def readme_plan_lines() -> list[str]:
    text = (REPO / "docs" / "maps.md").read_text()
    return re.findall(r"^bevplan plan \.\./shared/data/ros_maps/.*$", text, flags=re.M)


def run(args: list[str]) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "bevplan.tools.cli", *args], capture_output=True, text=True
    )


def test_readme_shows_a_line_for_every_ros_map(shared_data: Path) -> None:
    lines = readme_plan_lines()
    named = {re.search(r"ros_maps/(\S+)\.yaml", line).group(1) for line in lines}
    assert named == {p.stem for p in (shared_data / "ros_maps").glob("*.yaml")}


@pytest.mark.parametrize("line", readme_plan_lines())
def test_readme_plan_lines_work(shared_data: Path, tmp_path: Path, line: str) -> None:
    args = line.split()[1:]
    args[1] = str(shared_data / "ros_maps" / Path(args[1]).name)
    proc = run([*args, "--out", str(tmp_path / "t.csv"), "--json"])
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["status"] == "SUCCESS"
    assert (tmp_path / "t.csv").stat().st_size > 100


def make_map(tmp_path: Path) -> Path:
    pixels = np.full((60, 80), 255, dtype=np.uint8)
    pixels[:45, 40] = 0
    path = tmp_path / "m.png"
    Image.fromarray(pixels).save(path)
    return path


def test_csv_json_and_plot(tmp_path: Path, capsys) -> None:
    path = make_map(tmp_path)
    common = [str(path), "--resolution", "0.1", "--start", "0.5", "5.5", "--goal", "7.5", "5.5"]
    assert (
        main(["plan", *common, "--out", str(tmp_path / "t.csv"), "--plot", str(tmp_path / "f.png")])
        == 0
    )
    assert "SUCCESS" in capsys.readouterr().out
    text = (tmp_path / "t.csv").read_text().splitlines()
    assert any(line.startswith("# min_clearance:") for line in text)
    rows = list(csv.reader(line for line in text if not line.startswith("#")))
    header = ["x", "y", "yaw", "curvature", "s", "direction", "t", "v", "steering"]
    assert rows[0] == header and len(rows) > 50
    t = [float(row[6]) for row in rows[1:]]
    assert t[0] == 0.0 and all(b >= a for a, b in zip(t, t[1:])) and t[-1] > 0
    assert (tmp_path / "f.png").read_bytes()[:4] == b"\x89PNG"
    assert main(["plan", *common, "--profile", "astar", "--out", str(tmp_path / "t.json")]) == 0
    data = json.loads((tmp_path / "t.json").read_text())
    assert data["profile"] == "astar" and len(data["trajectory"]["x"]) > 50
    assert data["metrics"]["length"] > 7.0


def test_exit_codes_and_one_line_reasons(tmp_path: Path) -> None:
    path = make_map(tmp_path)
    base = [str(path), "--resolution", "0.1"]
    bad = run(["plan", *base, "--start", "4.0", "3.0", "--goal", "7.5", "5.5"])  # on the wall
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "obstacle" in bad.stderr
    outside = run(["plan", *base, "--start", "50", "5", "--goal", "7.5", "5.5"])
    assert outside.returncode == 2 and "outside" in outside.stderr
    no_res = run(["plan", str(path), "--start", "1", "1", "--goal", "2", "2"])
    assert no_res.returncode == 2 and "needs a resolution" in no_res.stderr
    missing = run(["plan", str(tmp_path / "none.yaml"), "--start", "1", "1", "--goal", "2", "2"])
    assert missing.returncode == 2 and "cannot read" in missing.stderr
    arity = run(["plan", *base, "--start", "1", "--goal", "2", "2"])
    assert arity.returncode == 2 and "X Y" in arity.stderr
    pixels = np.full((20, 20), 255, dtype=np.uint8)
    pixels[:, 10] = 0
    Image.fromarray(pixels).save(tmp_path / "split.png")
    none = run(
        [
            "plan",
            str(tmp_path / "split.png"),
            "--resolution",
            "0.1",
            "--start",
            "0.2",
            "1.0",
            "--goal",
            "1.8",
            "1.0",
            "--json",
        ]
    )
    assert none.returncode == 1 and "NO_PATH" in none.stderr
    assert json.loads(none.stdout)["status"] == "NO_PATH"
    cfg = tmp_path / "c.toml"
    cfg.write_text("alpha = -1\n")
    bad_cfg = run(
        ["plan", *base, "--config", str(cfg), "--start", "0.5", "5.5", "--goal", "7.5", "5.5"]
    )
    assert bad_cfg.returncode == 2 and "alpha" in bad_cfg.stderr


def test_bench_writes_table_and_figures(tmp_path: Path) -> None:
    proc = run(["bench", "--n", "2", "--drivable", "1", "--out", str(tmp_path), "--quiet"])
    assert proc.returncode == 0, proc.stderr
    assert "mean ± sd" in proc.stdout
    table = (tmp_path / "table2.md").read_text()
    for scenario in ("| a |", "| b |", "| c |", "| seed0 |", "| seed1 |", "| haul |", "| drive0 |"):
        assert scenario in table
    with (tmp_path / "table2.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == (5 + 2) * 3
    assert {r["profile"] for r in rows} == {"astar", "paper", "kinematic"}
    assert all(r["status"] == "SUCCESS" for r in rows if r["group"] == "drivable")
    for figure in ("fig2_potential_field.png", "fig3_paths.png", "fig4_drivable.png"):
        assert (tmp_path / figure).stat().st_size > 20_000


def test_kinematic_from_the_shell_in_the_map_frame(tmp_path: Path) -> None:
    from bevplan import scenarios
    from bevplan.maps import load

    s = scenarios.drivable(3)
    np.save(tmp_path / "road.npy", s.grid)
    grid_map = load(tmp_path / "road.npy", resolution=0.1)
    (sx, sy), (gx, gy) = grid_map.to_world(*s.start), grid_map.to_world(*s.goal)
    # Row 0 is the top of the image: a grid-frame yaw is mirrored in the map frame.
    truck = ["plan", str(tmp_path / "road.npy"), "--resolution", "0.1", "--profile", "kinematic"]
    start, goal = [str(sx), str(sy), str(-s.start_yaw)], [str(gx), str(gy), str(-s.goal_yaw)]
    out = ["--out", str(tmp_path / "t.json"), "--json"]
    proc = run([*truck, "--start", *start, "--goal", *goal, *out])
    assert proc.returncode == 0, proc.stderr
    data = json.loads((tmp_path / "t.json").read_text())
    traj = data["trajectory"]
    assert data["profile"] == "kinematic" and data["metrics"]["footprint_collisions"] == 0
    assert abs(traj["x"][0] - sx) < 0.01 and abs(traj["y"][0] - sy) < 0.01
    assert abs(traj["x"][-1] - gx) < 0.5 and abs(traj["y"][-1] - gy) < 0.5
    assert set(traj["direction"]) == {1}
    missing_yaw = run([*truck, "--start", *start[:2], "--goal", *goal[:2]])
    assert missing_yaw.returncode == 2 and "(x, y, yaw)" in missing_yaw.stderr


def test_plan_a_tpcap_case_with_its_own_poses_and_vehicle(
    shared_data: Path, tmp_path: Path
) -> None:
    proc = run(
        [
            "plan",
            str(shared_data / "tpcap" / "Case2.csv"),
            "--json",
            "--position-tolerance",
            "0.01",
            "--heading-tolerance",
            "0.1",
        ]
    )
    assert proc.returncode == 0, proc.stderr
    result = json.loads(proc.stdout)
    assert result["status"] == "SUCCESS" and result["metrics"]["cusps"] >= 1
    goal = [float(v) for v in (shared_data / "tpcap" / "Case2.csv").read_text().split(",")[3:6]]
    assert (
        main(
            [
                "plan",
                str(shared_data / "tpcap" / "Case2.csv"),
                "--position-tolerance",
                "0.01",
                "--out",
                str(tmp_path / "t.csv"),
            ]
        )
        == 0
    )
    rows = [
        line.split(",")
        for line in (tmp_path / "t.csv").read_text().splitlines()
        if line and line[0] not in "#x"
    ]
    assert abs(float(rows[-1][0]) - goal[0]) < 0.01 and abs(float(rows[-1][1]) - goal[1]) < 0.01


def test_plan_with_a_reverse_approach_from_the_shell(tmp_path: Path) -> None:
    grid = np.zeros((200, 300), dtype=bool)  # 60 m x 40 m at 0.2 m, a bay at the top
    grid[:8, :] = True
    grid[:70, 100:125] = True
    grid[:70, 162:187] = True
    np.save(tmp_path / "yard.npy", grid)
    config = tmp_path / "truck.toml"
    config.write_text('[planner]\nprofile = "kinematic"\n[kinematic]\nallow_reverse = true\n')
    # The map frame has y up: the bay's spot in map coordinates (row 0 is the top).
    args = [
        "plan",
        str(tmp_path / "yard.npy"),
        "--resolution",
        "0.2",
        "--config",
        str(config),
        "--start",
        "10.1",
        "10.1",
        "0.0",
        "--goal",
        "28.8",
        "32.1",
        "-1.5707963",
        "--approach-length",
        "9",
        "--approach-reverse",
        "--json",
    ]
    proc = run(args)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["metrics"]["cusps"] >= 1
    proc = run([*args[:-1], "--approach-length", "-1"])
    assert proc.returncode == 2 and "approach_length" in proc.stderr
