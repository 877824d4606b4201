"""Recorded drives in and logs out: a simulated run to a bag and back through replay, a bag of
50 grids replayed, and closed-loop sweeps on a process pool and on Ray."""

from pathlib import Path

import numpy as np
import pytest

from bevplan import RollingEvent
from bevplan.config import KinematicConfig, PlannerConfig
from bevplan.io import bags
from bevplan.maps import GridMap
from bevplan.tools.cli import main
from bevplan.tools.recording import replay
from bevplan.tools.sweep import parse_seeds, summary, sweep, write_table


def test_a_simulated_run_is_logged_to_a_bag_that_replays(tmp_path: Path, capsys) -> None:
    bag = tmp_path / "run.mcap"
    assert (
        main(
            ["sim", "--scenario", "haul", "--seed", "3", "--out", str(tmp_path), "--bag", str(bag)]
        )
        == 0
    )
    assert (tmp_path / "haul3.png").is_file() and (tmp_path / "haul3.gif").is_file()
    assert set(bags.topics(bag)) == {
        bags.GRID_TOPIC,
        bags.TRUTH_TOPIC,
        bags.POSE_TOPIC,
        bags.GOAL_TOPIC,
        bags.PLAN_TOPIC,
        bags.FOOTPRINT_TOPIC,
    }
    capsys.readouterr()
    assert main(["replay", str(bag), "--out", str(tmp_path / "plans.mcap")]) == 0
    table = capsys.readouterr().out
    assert "REPLANNED" in table and "first plan" in table
    assert bags.topics(tmp_path / "plans.mcap")[bags.PLAN_TOPIC] == bags.PATH_TYPE


def test_a_bag_of_fifty_grids_is_replayed_cycle_by_cycle(tmp_path: Path) -> None:
    occupancy = np.zeros((300, 800), dtype=bool)
    occupancy[[0, -1], :] = occupancy[:, [0, -1]] = True
    bag = tmp_path / "yard.mcap"
    with bags.BagWriter(bag) as writer:
        writer.pose(bags.GOAL_TOPIC, 0, (70.0, 15.0, 0.0))
        for k in range(50):
            stamp = 10**8 * k
            grid = occupancy.copy()
            if k >= 25:
                grid[140:160, 400:420] = True  # a rock that appears half-way
            writer.grid("/bev", stamp, GridMap(grid, 0.1, (0.0, 0.0, 0.0)))
            writer.odometry("/odom", stamp, (8.0, 15.0, 0.0), 0.0)
    config = PlannerConfig(profile="kinematic", kinematic=KinematicConfig(allow_reverse=True))
    cycles = replay(bag, config, None, "/bev", "/odom", tmp_path / "out.mcap")
    assert len(cycles) == 50
    events = [c.step.event for c in cycles]
    assert events[0] is RollingEvent.REPLANNED and RollingEvent.FAILED not in events
    assert events[25] in (RollingEvent.REPLANNED, RollingEvent.STOPPING)
    written = bags.read_grids(tmp_path / "out.mcap", bags.GRID_TOPIC)
    assert len(written) == 50 and written[0][0] == 0


def test_seeds_are_parsed_and_bad_ones_refused() -> None:
    assert parse_seeds("1-3,7") == [1, 2, 3, 7]
    with pytest.raises(ValueError, match="seeds must be like"):
        parse_seeds("3-1")


def test_a_sweep_on_the_process_pool_writes_its_table_and_summary(tmp_path: Path) -> None:
    rows = sweep("haul", range(20), workers=2, progress=False)
    assert [r["seed"] for r in rows] == list(range(20))
    assert all(r["arrived"] and r["collisions"] == 0 and not r["error"] for r in rows)
    table = write_table(rows, tmp_path / "runs.csv").read_text().splitlines()
    assert len(table) == 21 and table[0].startswith("scenario,seed,arrived")
    assert summary(rows).startswith("runs 20: arrived 20 (100.0 %)")


def test_a_sweep_runs_as_ray_tasks_on_a_local_ray() -> None:
    ray = pytest.importorskip("ray")
    try:
        ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    except Exception as exc:  # a machine where Ray cannot start: say why, do not pass
        pytest.skip(f"Ray cannot start here: {exc}")
    try:
        rows = sweep("haul", range(8), ray_address=None, progress=False)
    finally:
        ray.shutdown()
    assert [r["seed"] for r in rows] == list(range(8))
    assert all(r["arrived"] and r["collisions"] == 0 and not r["error"] for r in rows)
