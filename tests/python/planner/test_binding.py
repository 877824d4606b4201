"""The binding: one snapshot of the map, GIL released, fields exposed read-only."""

import threading

import numpy as np
import pytest

import bevplan
from bevplan import PlannerConfig, scenarios


def test_the_grid_is_copied_once_into_the_planner() -> None:
    grid = np.zeros((20, 30), dtype=np.uint8)
    grid[3, 4] = 7
    planner = bevplan.Planner(grid)
    assert not np.shares_memory(planner.grid, grid)
    np.testing.assert_array_equal(planner.grid, grid != 0)
    # The planner's copy is the one its views are made from: no second copy per access.
    assert np.shares_memory(planner.grid, planner.grid)
    assert not planner.grid.flags.writeable


def test_fields_are_read_only_views() -> None:
    grid = np.zeros((20, 30), dtype=bool)
    grid[10, 10] = True
    planner = bevplan.Planner(grid)
    d, p = planner.distance, planner.potential
    assert d.dtype == np.float32 and d.shape == (20, 30)
    assert d[10, 12] == 2.0
    assert p[10, 12] == pytest.approx(1.0 / (0.2 + 1.0))
    with pytest.raises(ValueError):
        d[0, 0] = 1.0


def test_threads_get_the_serial_results() -> None:
    s = scenarios.typical("a")
    planner = bevplan.Planner(s.grid)
    serial = planner.plan(s.start, s.goal)
    results = []

    def work() -> None:
        results.append(planner.plan(s.start, s.goal))

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(results) == 4
    for r in results:
        assert r.cost == serial.cost
        np.testing.assert_array_equal(r.cells, serial.cells)


def test_gil_is_released_while_planning() -> None:
    """A Python thread keeps running while another plans a long query."""
    s = scenarios.generate(3, size=1000)
    planner = bevplan.Planner(s.grid, PlannerConfig())
    ticks = 0
    done = threading.Event()

    def count() -> None:
        nonlocal ticks
        while not done.is_set():
            ticks += 1

    counter = threading.Thread(target=count)
    counter.start()
    try:
        before = ticks
        result = planner.plan(s.start, s.goal)
        during = ticks - before
    finally:
        done.set()
        counter.join()
    assert result.ok
    assert during > 1000  # the counter advanced during the C++ call
