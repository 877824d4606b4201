"""How soon a query stops when told to: ``Planner.cancel()`` from another thread, and Ctrl-C
(SIGINT) to a process planning on its main thread, at several points of a long search. The
search cannot end by itself: a car must reach a room whose doorway bends at a right angle in a
corridor its body cannot turn in, though the heuristic's disc can. Writes a dated markdown
report.

    python benchmarks/cancel_latency.py --out docs/benchmarks/cancel-latency.md
"""

from __future__ import annotations

import argparse
import datetime
import math
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

import bevplan
from bevplan import KinematicConfig, PlannerConfig
from bevplan.scenarios.walled_yards import CAR

sys.path.insert(0, str(Path(__file__).parent))
from measuring import write_report

#: Seconds into the search at which the stop comes.
DELAYS = (0.05, 0.5, 2.0, 6.0)
#: The car's start and the room's centre (m, grid frame).
START = (10.0, 10.0, 0.0)
GOAL = (140.0, 140.0, math.pi / 2)


def bent_doorway_yard(resolution: float = 0.1) -> np.ndarray:
    """150 m of open ground, and a closed room at its far corner (x, y > 121 m) whose only
    doorway, 2.4 m wide in its west wall, opens sideways off a 2.4 m corridor running north
    along that wall: the car's inscribed disc turns into it, its body cannot."""
    side = round(150.0 / resolution)
    grid = np.zeros((side, side), dtype=bool)
    grid[:3] = grid[-3:] = True
    grid[:, :3] = grid[:, -3:] = True

    def block(x0: float, y0: float, x1: float, y1: float, value: bool = True) -> None:
        rows = slice(round(y0 / resolution), round(y1 / resolution))
        grid[rows, round(x0 / resolution) : round(x1 / resolution)] = value

    block(120.0, 120.0, 150.0, 121.0)  # the room's south wall
    block(120.0, 120.0, 121.0, 150.0)  # its west wall
    block(120.0, 130.0, 121.0, 132.4, value=False)  # the doorway
    block(116.6, 128.0, 117.6, 146.0)  # the corridor's west wall
    block(116.6, 128.0, 120.0, 130.0)  # and its closed south end
    return grid


def config() -> PlannerConfig:
    """PythonRobotics' car, reverse allowed, with a budget longer than any stop comes."""
    return PlannerConfig(
        profile="kinematic",
        vehicle=CAR,
        max_planning_time=60.0,
        kinematic=KinematicConfig(allow_reverse=True),
    )


def cancel_latency(planner: bevplan.Planner, delay: float) -> tuple[float, str]:
    """Seconds from cancel() to the call's return, and the status it returned."""
    box: dict[str, object] = {}

    def run() -> None:
        box["plan"] = planner.plan_pose(START, GOAL)
        box["end"] = time.perf_counter()

    thread = threading.Thread(target=run)
    thread.start()
    time.sleep(delay)
    told = time.perf_counter()
    planner.cancel()
    thread.join()
    plan = box["plan"]
    assert isinstance(plan, bevplan.Plan)
    end = box["end"]
    assert isinstance(end, float)
    return end - told, plan.status.name


_CHILD = """
import sys, time
import numpy as np
import bevplan
sys.path.insert(0, sys.argv[2])
from cancel_latency import START, GOAL, config
planner = bevplan.Planner(np.load(sys.argv[1]), config())
print("ready", flush=True)
try:
    planner.plan_pose(START, GOAL)
    print("finished", flush=True)
except KeyboardInterrupt:
    print(time.monotonic(), flush=True)
"""


def interrupt_latency(grid_file: str, delay: float) -> float:
    """Seconds from SIGINT to KeyboardInterrupt in a process planning on its main thread."""
    child = subprocess.Popen(
        [sys.executable, "-c", _CHILD, grid_file, str(Path(__file__).parent)],
        stdout=subprocess.PIPE,
        text=True,
    )
    assert child.stdout is not None
    assert child.stdout.readline().strip() == "ready"
    time.sleep(delay + 0.05)  # the planner's field is built before the query starts
    sent = time.monotonic()
    child.send_signal(signal.SIGINT)
    line = child.stdout.readline().strip()
    child.wait()
    return float(line) - sent if line not in ("", "finished") else math.nan


def row(name: str, delay: float, seconds: list[float], note: str = "") -> str:
    ms = [1e3 * s for s in seconds]
    return (
        f"| {name} | {delay:g} | {statistics.median(ms):.1f} | {min(ms):.1f}-{max(ms):.1f} |"
        f" {note} |"
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default="docs/benchmarks/cancel-latency.md")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    grid = bent_doorway_yard()
    planner = bevplan.Planner(grid, config())
    lines = [
        f"# Cancel latency ({datetime.date.today().isoformat()})",
        "",
        "Written by `benchmarks/cancel_latency.py` (`make bench`) on this machine: the time "
        "from the stop to the planning call's return, at several points of a search that "
        "cannot end by itself (a car, PythonRobotics' 4.3 m one, bound for a room behind a "
        "bent 2.4 m corridor on 150 m of open ground). `cancel()` comes from a second thread "
        "of the same process; Ctrl-C is SIGINT to a process planning on its main thread, "
        f"until its KeyboardInterrupt. Median and range of {args.repeats} runs each.",
        "",
        "| stop | seconds into the search | latency (ms) | range (ms) | status |",
        "|---|---|---|---|---|",
    ]
    for delay in DELAYS:
        runs = [cancel_latency(planner, delay) for _ in range(args.repeats)]
        statuses = sorted({status for _, status in runs})
        lines.append(row("cancel()", delay, [s for s, _ in runs], ", ".join(statuses)))
    with tempfile.TemporaryDirectory() as tmp:
        grid_file = str(Path(tmp) / "grid.npy")
        np.save(grid_file, grid)
        for delay in DELAYS:
            seconds = [interrupt_latency(grid_file, delay) for _ in range(args.repeats)]
            lines.append(row("Ctrl-C", delay, seconds, "KeyboardInterrupt"))
    write_report(args.out, lines)
    return 0


if __name__ == "__main__":
    sys.exit(main())
