"""`make stress`: many plans on mixed maps without a crash, with memory watched for growth.

Plans --queries queries (default 100,000) through the public API on a rotating set of maps
(sizes 1 to 200 cells, densities 0-60 %, every grid profile, a kinematic share on drivable
maps), checks every result's invariants, and samples the resident set size: after warm-up it
must stay flat (growth under --max-growth-mb).
"""

from __future__ import annotations

import argparse
import resource
import time

import numpy as np

import bevplan
from bevplan import PlannerConfig, Status, scenarios


def rss_mb() -> float:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * resource.getpagesize() / 2**20


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--queries", type=int, default=100_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--max-growth-mb", type=float, default=20.0)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    planners = []
    for i in range(24):
        rows, cols = (int(v) for v in rng.integers(1, 200, size=2))
        grid = rng.random((rows, cols)) < rng.uniform(0.0, 0.6)
        profile = ("astar", "paper")[i % 2]
        planners.append(
            (grid, bevplan.Planner(grid, PlannerConfig(profile=profile, max_planning_time=1.0)))
        )
    drive = scenarios.drivable(1)
    truck = bevplan.Planner(drive.grid, PlannerConfig(profile="kinematic"))
    counts = {s: 0 for s in Status}
    warm, samples = None, []
    t0 = time.perf_counter()
    for q in range(args.queries):
        if q % 1000 == 999:
            plan = truck.plan(drive.start_pose, drive.goal_pose)
        else:
            grid, planner = planners[q % len(planners)]
            free = np.argwhere(~grid)
            if len(free) == 0:
                continue
            a, b = free[rng.integers(len(free))], free[rng.integers(len(free))]
            plan = planner.plan(tuple(a), tuple(b))
            if plan.ok:
                assert not grid[plan.cells[:, 0], plan.cells[:, 1]].any()
        counts[plan.status] += 1
        assert plan.ok or plan.message
        if q == min(2000, args.queries // 10):
            warm = rss_mb()
        if q % 5000 == 0:
            samples.append(rss_mb())
    elapsed = time.perf_counter() - t0
    final = rss_mb()
    growth = final - (warm if warm is not None else final)
    print(
        f"{args.queries} plans in {elapsed:.0f} s ({args.queries / elapsed:.0f} per second); "
        + ", ".join(f"{s.name} {n}" for s, n in counts.items())
    )
    print(
        f"resident memory: {warm:.1f} MB after warm-up, {final:.1f} MB at the end "
        f"(growth {growth:+.1f} MB); samples {', '.join(f'{m:.0f}' for m in samples)}"
    )
    if growth > args.max_growth_mb:
        raise SystemExit(f"memory grew by {growth:.1f} MB (limit {args.max_growth_mb})")


if __name__ == "__main__":
    main()
