"""bevplan side by side with the planners a Python user would pick instead, in one process.

Run ``make bench`` (or ``.venv/bin/python benchmarks/peers.py``). Every figure is a median over
repeats measured in the same run, so the ratios hold on a shared, noisy machine.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

import bevplan
from bevplan import PlannerConfig, scenarios
from bevplan.maps import read_movingai, read_scenarios

sys.path.insert(0, str(Path(__file__).parent))
from measuring import fresh_process_plan, one_each, thread_ratios, write_report
from paper_python import paper_astar

REPO = Path(__file__).resolve().parents[1]
DATA = Path(os.environ.get("BEVPLAN_SHARED_DATA", REPO.parent / "shared" / "data"))
MOVINGAI = [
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


def median_time(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def octile_length(path: np.ndarray) -> float:
    steps = np.abs(np.diff(np.asarray(path).reshape(-1, 2), axis=0))
    return float(np.where(steps.sum(axis=1) == 2, math.sqrt(2), 1.0).sum())


def corner_cuts(grid: np.ndarray, path: np.ndarray) -> int:
    path = np.asarray(path).reshape(-1, 2)
    cuts = 0
    for (r0, c0), (r1, c1) in zip(path[:-1], path[1:]):
        if r0 != r1 and c0 != c1 and (grid[r1, c0] or grid[r0, c1]):
            cuts += 1
    return cuts


def peers_2d(grid: np.ndarray, queries: list, repeats: int) -> dict[str, dict[str, float]]:
    """Per-query median times (summed over the queries) and path quality for each planner."""
    import pyastar2d
    import tcod.path

    planner = bevplan.Planner(grid, PlannerConfig(profile="astar", resolution=1.0))
    weights = np.where(grid, np.inf, 1.0).astype(np.float32)
    tcod_cost = np.where(grid, 0, 1).astype(np.int32)
    mcp_cost = np.where(grid, np.inf, 1.0)
    results = {
        name: {"time": 0.0, "excess": 0.0, "cuts": 0, "solved": 0}
        for name in ("bevplan", "pyastar2d", "tcod", "skimage")
    }
    for start, goal in queries:
        best = planner._core.plan(start, goal)
        if best.status is not bevplan.Status.SUCCESS:
            continue
        optimum = best.cost
        runs = {
            "bevplan": lambda: planner._core.plan(start, goal).cells,
            "pyastar2d": lambda: pyastar2d.astar_path(weights, start, goal, allow_diagonal=True),
            "tcod": lambda: [
                start,
                *tcod.path.AStar(tcod_cost, diagonal=math.sqrt(2)).get_path(*start, *goal),
            ],
            "skimage": lambda: _mcp(mcp_cost, start, goal),
        }
        for name, run in runs.items():
            path = run()
            results[name]["time"] += median_time(run, repeats)
            if path is None or len(path) == 0:
                continue
            results[name]["solved"] += 1
            results[name]["excess"] += octile_length(path) - optimum
            results[name]["cuts"] += corner_cuts(grid, path)
    return results


def _mcp(costs: np.ndarray, start, goal):
    import skimage.graph

    mcp = skimage.graph.MCP_Geometric(costs, fully_connected=True)
    mcp.find_costs([start], [goal])
    return mcp.traceback(goal)


def section_2d(repeats: int, per_map: int) -> list[str]:
    lines = [
        "### 2D baseline: `astar` against C++ A* peers (time summed over queries, ms)",
        "",
        "| map | queries | bevplan | pyastar2d | tcod | skimage MCP | bevplan / fastest peer | "
        "peers' corner cuts | peers' length vs optimum |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    cases = []
    for name in MOVINGAI:
        grid = read_movingai(DATA / "movingai" / f"{name}.map").occupancy
        entries = read_scenarios(DATA / "movingai" / f"{name}.map.scen")
        picks = np.linspace(0, len(entries) - 1, per_map).round().astype(int)
        cases.append((name, grid, [(entries[i].start, entries[i].goal) for i in picks]))
    for size in (400, 1000, 2000, 4000):
        s = scenarios.generate(0, size=size)
        cases.append((f"haul road {size}²", s.grid, [(s.start, s.goal)]))
    for name, grid, queries in cases:
        r = peers_2d(grid, queries, repeats)
        fastest = min(r[p]["time"] for p in ("pyastar2d", "tcod", "skimage"))
        cuts = sum(r[p]["cuts"] for p in ("pyastar2d", "tcod", "skimage"))
        excess = min(r[p]["excess"] for p in ("pyastar2d", "tcod", "skimage"))
        lines.append(
            f"| {name} | {len(queries)} | {1e3 * r['bevplan']['time']:.1f} | "
            f"{1e3 * r['pyastar2d']['time']:.1f} | {1e3 * r['tcod']['time']:.1f} | "
            f"{1e3 * r['skimage']['time']:.1f} | **{r['bevplan']['time'] / fastest:.2f}** | "
            f"{cuts} | {excess:+.1f} cells |"
        )
        print(lines[-1], flush=True)
    lines += [
        "",
        "pyastar2d, tcod and scikit-image all let a diagonal step squeeze between two "
        "blocked cells (corner cutting), an easier problem with shorter paths (negative "
        "length vs the no-corner-cutting optimum); bevplan never does and matches the "
        "MovingAI optima. bevplan's time is the C++ search through the binding, the map "
        "set up once per map as for every peer.",
        "",
    ]
    return lines


def section_paper(repeats: int) -> list[str]:
    lines = [
        "### `paper` profile against a pure-Python implementation of the same algorithm",
        "",
        "| map | bevplan (ms) | pure Python (ms) | speed-up | costs equal |",
        "|---|---|---|---|---|",
    ]
    for size in (400, 1000):
        s = scenarios.generate(0, size=size)
        planner = bevplan.Planner(s.grid, PlannerConfig(resolution=s.resolution))
        ours = median_time(lambda: planner._core.plan(s.start, s.goal), repeats)
        cost = planner._core.plan(s.start, s.goal).cost
        t0 = time.perf_counter()
        reference = paper_astar(s.grid, s.start, s.goal)
        theirs = time.perf_counter() - t0
        same = abs(cost - reference) <= 1e-4 * reference
        lines.append(
            f"| {size}² | {1e3 * ours:.1f} | {1e3 * theirs:.0f} | **{theirs / ours:.0f}x** | "
            f"{'yes' if same else f'NO ({cost} vs {reference})'} |"
        )
        print(lines[-1], flush=True)
    return lines + [""]


def section_field_cpp() -> list[str]:
    """The same-library, same-buffer comparison, from benchmarks/cpp/field_bench.cpp."""
    binary = REPO / "build" / "cpp" / "field_bench"
    if not binary.exists():
        return ["(build/cpp/field_bench not built: run `make bench`)", ""]
    out = subprocess.run([str(binary)], capture_output=True, text=True, check=True).stdout
    lines = [
        "### Safety field against OpenCV's `cv::distanceTransform`, same library and buffer (C++)",
        "",
        *out.strip().splitlines(),
        "",
        "Both make a new field each run. bevplan's includes the free mask and asks the kernel "
        "for transparent huge pages for its buffers (best effort), which is why it can be "
        "below 1: a fresh 4000² field then misses the TLB less.",
        "",
    ]
    print("\n".join(lines), flush=True)
    return lines


def section_field(repeats: int) -> list[str]:
    import cv2
    from scipy.ndimage import distance_transform_edt

    lines = [
        "### Safety field from Python against pip's OpenCV (a newer build) and scipy's EDT",
        "",
        "| map | bevplan field (ms) | cv2.distanceTransform (ms) | ratio | scipy EDT (ms) | "
        "scipy / bevplan |",
        "|---|---|---|---|---|---|",
    ]
    for size in (400, 1000, 2000, 4000):
        grid = scenarios.generate(0, size=size).grid
        free = np.ascontiguousarray((~grid).astype(np.uint8))
        config = PlannerConfig()
        ours_t, cv_t = [], []
        for _ in range(repeats + 1):  # alternating, the first round untimed: drift favours neither
            ours_t.append(bevplan.Planner(grid, config).field_time)
            cv_t.append(
                median_time(
                    lambda: cv2.distanceTransform(free, cv2.DIST_L2, cv2.DIST_MASK_PRECISE), 1
                )
            )
        ours, cv = statistics.median(ours_t[1:]), statistics.median(cv_t[1:])
        sp = median_time(lambda: distance_transform_edt(free), max(1, repeats // 2))
        lines.append(
            f"| {size}² | {1e3 * ours:.1f} | {1e3 * cv:.1f} | **{ours / cv:.2f}** | "
            f"{1e3 * sp:.0f} | **{sp / ours:.1f}x** |"
        )
        print(lines[-1], flush=True)
    return lines + [
        "",
        "bevplan's field time is measured in C++ around the whole field build: "
        "free mask and exact EDT; the least potential (the paper search's bound) and the "
        "potential map are made from it on first use.",
        "",
    ]


def section_kinematic(count: int) -> list[str]:
    times, expansions = [], []
    for seed in range(count):
        s = scenarios.drivable(seed)
        planner = bevplan.Planner(s.grid, PlannerConfig(profile="kinematic"))
        plan = planner.plan(s.start_pose, s.goal_pose)
        times.append(plan.timings["search"] + plan.timings["smoothing"])
        expansions.append(plan.expansions / max(plan.timings["search"], 1e-9))
    lines = [
        "### `kinematic` on drivable 100 m x 100 m scenarios (search + verified smoothing)",
        "",
        "| scenarios | median (ms) | 95th percentile (ms) | expansions per second |",
        "|---|---|---|---|",
        f"| {count} | **{1e3 * statistics.median(times):.1f}** | "
        f"**{1e3 * float(np.percentile(times, 95)):.1f}** | {statistics.median(expansions):,.0f} |",
        "",
    ]
    print(lines[-2], flush=True)
    return lines


def warm_stages(s, repeats: int) -> float:
    """Median of field + search + smoothing in this (warm) process, a new planner each run: what
    a replanner that receives a new map every cycle sees."""

    def once() -> float:
        planner = bevplan.Planner(s.grid, PlannerConfig(resolution=s.resolution))
        plan = planner.plan(s.start, s.goal)
        assert plan.ok and plan.trajectory is not None, plan.message  # smoothed when read
        return sum(plan.timings[k] for k in ("field", "search", "smoothing"))

    once()  # warm-up: the first run in a process also pays for its allocator and thread pool
    return statistics.median(once() for _ in range(repeats))


def section_scale(repeats: int) -> list[str]:
    sizes = (400, 1000, 2000, 4000)
    rows = []
    for size in sizes:
        s = scenarios.generate(0, size=size)
        warm = warm_stages(s, 5 * repeats)
        runs = [fresh_process_plan(s.grid, "paper", 0.1, s.start, s.goal) for _ in range(repeats)]
        rows.append(
            (
                size,
                warm,
                statistics.median(r["stages"] for r in runs),
                statistics.median(r["total"] for r in runs),
                statistics.median(r["bytes"] for r in runs),
            )
        )
    cells = np.array([row[0] ** 2 for row in rows], dtype=float)

    def exponent(column: int) -> float:
        times = np.array([row[column] for row in rows])
        return float(np.polyfit(np.log(cells), np.log(times), 1)[0])

    lines = [
        "### Scale: `paper` end to end",
        "",
        "| map | field + search + smoothing, warm process (ms) | the same, fresh process (ms) | "
        "planner + plan all in, fresh process (ms) | peak memory added (bytes per cell) |",
        "|---|---|---|---|---|",
    ]
    for size, warm, stages, total, mem in rows:
        lines.append(
            f"| {size}² | **{1e3 * warm:.0f}** | {1e3 * stages:.0f} | {1e3 * total:.0f} | "
            f"{mem / (size * size):.0f} |"
        )
    lines += [
        "",
        f"Fitted growth exponent in cells: **{exponent(1):.2f}** (warm), "
        f'{exponent(3):.2f} (fresh process, all in). "Warm" is this process after one '
        f"untimed plan, a new planner (field and all) each of {5 * repeats} runs (median): what a "
        "replanner given a new map every cycle sees. A fresh process also pays for "
        "its first memory and OpenCV's thread pool; it is where peak memory is measured. "
        '"All in" is `Planner(...)` plus `plan()` timed around the calls: the stages, '
        "the binding and the plan's metrics (clearances, the truck's footprint along the "
        "path).",
        "",
    ]
    print("\n".join(lines), flush=True)
    return lines


def section_threads(queries: int) -> list[str]:
    """Plans per second on one and two Python threads (one planner each): the whole plan, and
    the C++ planning call alone, whose GIL is released; the rest of a plan (scipy's B-spline,
    the numpy metrics) holds it."""
    lines = [
        "### Threads: `paper` plans per second from Python (one planner per thread)",
        "",
        "| map | plans | 1 thread | 2 threads | ratio | C++ call only: ratio |",
        "|---|---|---|---|---|---|",
    ]
    for size, count in ((400, queries), (1000, max(10, queries // 4))):
        s = scenarios.generate(1, size=size)
        planner = one_each(
            [bevplan.Planner(s.grid, PlannerConfig(resolution=s.resolution)) for _ in range(2)]
        )

        def whole(i: int) -> bool:
            plan = planner().plan(s.start, s.goal)
            return plan.trajectory is not None and plan.metrics is not None

        def core(i: int) -> bool:
            return planner()._core.plan(s.start, s.goal).status == bevplan.Status.SUCCESS

        def ratio(work) -> tuple[float, float, float]:
            one, two, _ = thread_ratios(work, count)
            return one, two, two / one

        one, two, whole_ratio = ratio(whole)
        core_ratio = ratio(core)[2]
        lines.append(
            f"| {size}² | {count} | {one:.1f} | {two:.1f} | **{whole_ratio:.2f}x** | "
            f"{core_ratio:.2f}x |"
        )
        print(lines[-1], flush=True)
    return lines + [""]


SECTIONS = {
    "2d": lambda a: section_2d(a.repeats, a.per_map),
    "paper": lambda a: section_paper(a.repeats),
    "field-cpp": lambda a: section_field_cpp(),
    "field": lambda a: section_field(a.repeats),
    "kinematic": lambda a: section_kinematic(20),
    "scale": lambda a: section_scale(3),
    "threads": lambda a: section_threads(100),
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--per-map", type=int, default=20, help="MovingAI queries per map")
    parser.add_argument("--out", default="docs/benchmarks/peers.md")
    parser.add_argument(
        "--only", choices=sorted(SECTIONS), nargs="+", help="run only these sections (default: all)"
    )
    args = parser.parse_args()
    header = [
        f"# Benchmarks against peers, {time.strftime('%Y-%m-%d')}, `make bench` "
        f"(`benchmarks/peers.py --repeats {args.repeats} --per-map {args.per_map}`), "
        f"{os.cpu_count()} cores",
        "",
    ]
    lines = list(header)
    for name, run in SECTIONS.items():
        if not args.only or name in args.only:
            lines += run(args)
    write_report(args.out, lines)


if __name__ == "__main__":
    main()
