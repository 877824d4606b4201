"""What the benchmark scripts share: peak memory of a plan in a fresh process, plans per second
on one and two threads (a planner each), the time spent in scipy's GIL-holding fit and in the
core's GIL-releasing calls, and writing a report."""

from __future__ import annotations

import concurrent.futures
import json
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, TypeVar

import numpy as np

T = TypeVar("T")

_PROBE = """
import json, sys, time
import numpy as np
import bevplan
from bevplan import PlannerConfig

def status_kb(key):
    for line in open("/proc/self/status"):
        if line.startswith(key):
            return int(line.split()[1])

grid = np.load(sys.argv[1])
profile, resolution = sys.argv[2], float(sys.argv[3])
n = [float(x) for x in sys.argv[4:]]
if profile == "kinematic":  # (row, col, yaw) each
    start, goal = (int(n[0]), int(n[1]), n[2]), (int(n[3]), int(n[4]), n[5])
else:
    start, goal = (int(n[0]), int(n[1])), (int(n[2]), int(n[3]))
with open("/proc/self/clear_refs", "w") as f:
    f.write("5")  # reset the peak resident set: measure the planner and the plan only
before = status_kb("VmRSS")
t0 = time.perf_counter()
planner = bevplan.Planner(grid, PlannerConfig(profile=profile, resolution=resolution))
plan = planner.plan(start, goal)
_ = (plan.trajectory, plan.metrics)  # made when first read: counted too
total = time.perf_counter() - t0
stages = sum(plan.timings[k] for k in ("field", "search", "smoothing"))
bytes_added = (status_kb("VmHWM") - before) * 1024
print(json.dumps({"total": total, "stages": stages, "bytes": bytes_added, "ok": plan.ok}))
"""


def fresh_process_plan(
    grid: np.ndarray, profile: str, resolution: float, start: Sequence[float], goal: Sequence[float]
) -> dict[str, float]:
    """Planner + plan (trajectory and metrics read) in a new Python process: its time all in
    ("total"), its stages, the peak memory it added ("bytes") and whether it succeeded."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "grid.npy"
        np.save(path, grid)
        args = [sys.executable, "-c", _PROBE, str(path), profile, str(resolution)]
        args += [str(x) for x in (*start, *goal)]
        run = subprocess.run(args, capture_output=True, text=True, check=True)
    result: dict[str, float] = json.loads(run.stdout)
    return result


def one_each(items: Sequence[T]) -> Callable[[], T]:
    """A function that gives each thread calling it the next of ``items`` in turn, and the same
    one on every later call: two threads of one pool hold two different planners, as a user's
    two threads would (a planner shared by threads takes their queries in turns)."""
    given = threading.local()
    lock = threading.Lock()
    handed = [0]

    def mine() -> T:
        if not hasattr(given, "item"):
            with lock:
                given.item = items[handed[0] % len(items)]
                handed[0] += 1
        return given.item  # type: ignore[no-any-return]

    return mine


def thread_ratios(work: Callable[[int], bool], count: int) -> tuple[float, float, list[float]]:
    """Plans per second on one and on two threads (medians), and the ratio of each pair. One
    and two threads alternate, three times each, after a warm-up: drift on a shared machine
    then weighs on both alike."""

    def throughput(threads: int) -> float:
        t = time.perf_counter()
        with concurrent.futures.ThreadPoolExecutor(threads) as pool:
            assert all(pool.map(work, range(count)))
        return count / (time.perf_counter() - t)

    throughput(2)
    ones, twos = [], []
    for _ in range(3):
        ones.append(throughput(1))
        twos.append(throughput(2))
    return statistics.median(ones), statistics.median(twos), [b / a for a, b in zip(ones, twos)]


def share_inside(
    work: Callable[[int], bool], count: int, calls: Sequence[tuple[Any, str]]
) -> float:
    """The share of one thread's time ``work`` (``count`` plans) spends inside the callables
    named by ``calls`` ((owner, attribute) pairs), each wrapped with a clock meanwhile. It runs
    on a worker thread, as the threads' plans do: the main thread's Ctrl-C helper would count
    as time outside."""
    spent = 0.0

    def timed(call: Callable[..., object]) -> Callable[..., object]:
        def wrapper(*args: object, **kwargs: object) -> object:
            nonlocal spent
            t = time.perf_counter()
            try:
                return call(*args, **kwargs)
            finally:
                spent += time.perf_counter() - t

        return wrapper

    def run() -> float:
        t = time.perf_counter()
        assert all(work(i) for i in range(count))
        return time.perf_counter() - t

    saved = [(owner, name, getattr(owner, name)) for owner, name in calls]
    for owner, name, call in saved:
        setattr(owner, name, timed(call))
    try:
        with concurrent.futures.ThreadPoolExecutor(1) as pool:
            total = pool.submit(run).result()
    finally:
        for owner, name, call in saved:
            setattr(owner, name, call)
    return spent / total


def fitpack_share(work: Callable[[int], bool], count: int) -> float | None:
    """The share of one thread's time ``work`` spends in FITPACK's parametric fit (the
    compiled part of scipy's splprep), which holds the GIL; None where this scipy has no such
    function to time."""
    from scipy.interpolate import _fitpack_impl

    module = getattr(_fitpack_impl, "_fitpack", None)
    if getattr(module, "_parcur", None) is None:
        return None
    return share_inside(work, count, [(module, "_parcur")])


#: The core's calls that release the GIL while they work: the Planner's methods and the
#: module's functions.
GIL_RELEASING_METHODS = (
    "plan",
    "plan_pose",
    "footprint_collides",
    "footprint_clearance",
    "footprint_min_clearance",
    "footprint_motion_collides",
    "min_clearance_along",
)
GIL_RELEASING_FUNCTIONS = ("point_motions_collide", "shape_problem", "time_parameterize")


def released_share(work: Callable[[int], bool], count: int) -> float:
    """The share of one thread's time ``work`` spends inside the core's GIL-releasing calls
    (their conversions of arguments and results, which hold it, included): what is left holds
    the GIL, so two threads' throughput is at most 1 / (1 - share) times one thread's."""
    from bevplan import _core

    calls: list[tuple[Any, str]] = [(_core.Planner, name) for name in GIL_RELEASING_METHODS]
    calls += [(_core, name) for name in GIL_RELEASING_FUNCTIONS]
    return share_inside(work, count, calls)


def write_report(out: str | Path, lines: Sequence[str]) -> None:
    """Writes the report, and shows it."""
    path = Path(out)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    print(f"wrote {path}", file=sys.stderr)
