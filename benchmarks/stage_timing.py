"""Times each stage (set-up, search, smoothing, metrics) of both grid profiles on haul roads,
and of the kinematic profile on drivable roads (set-up, search, smoothing and verification,
and how many B-spline fits the verification needed).

Run: ``make bench`` or ``.venv/bin/python benchmarks/stage_timing.py [--sizes 400 1000 2000]``.
Figures are medians over ``--repeats`` runs in one process, so ratios between columns are fair
even on a shared, noisy machine.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

import bevplan
from bevplan import PlannerConfig, scenarios

sys.path.insert(0, str(Path(__file__).parent))
from measuring import write_report


def time_stages(size: int, profile: str, repeats: int) -> dict[str, float]:
    """Medians (ms) of each stage as a user meets it: the planner's set-up, the search (the
    call), then the smoothing and the metrics, each made when first read."""
    scenario = scenarios.generate(0, size=size)
    config = PlannerConfig(profile=profile, resolution=scenario.resolution, max_planning_time=30.0)
    field, search, smooth, measure, expansions = [], [], [], [], 0
    for _ in range(repeats):
        planner = bevplan.Planner(scenario.grid, config)
        field.append(planner.field_time)
        plan = planner.plan(scenario.start, scenario.goal)
        assert plan.ok, plan.message
        search.append(plan.timings["search"])
        assert plan.trajectory is not None
        smooth.append(plan.timings["smoothing"])
        t = time.perf_counter()
        assert plan.metrics is not None
        measure.append(time.perf_counter() - t)
        expansions = plan.expansions
    return {
        "field": statistics.median(field) * 1e3,
        "search": statistics.median(search) * 1e3,
        "smoothing": statistics.median(smooth) * 1e3,
        "metrics": statistics.median(measure) * 1e3,
        "expansions": expansions,
    }


def kinematic_stages(size: int, roads: int) -> dict[str, float]:
    """Medians (ms) over ``roads`` drivable roads of a one-shot kinematic plan's stages, as a
    user meets them: Planner(...) (the field, the footprint tables and the obstacle heuristic),
    the search, then the smoothing and its verification (made inside the call); and the
    B-spline fits the verification refused (each is fitted again, with less smoothing or in
    two pieces)."""
    config = PlannerConfig(profile="kinematic")
    setup, search, smooth, refused, smoothed = [], [], [], [], 0
    for seed in range(roads):
        road = scenarios.drivable(seed, size=size)
        t = time.perf_counter()
        planner = bevplan.Planner(road.grid, config)
        setup.append(time.perf_counter() - t)
        plan = planner.plan(road.start_pose, road.goal_pose)
        assert plan.ok, plan.message
        search.append(plan.timings["search"])
        smooth.append(plan.timings["smoothing"])
        smoothed += plan.trajectory_source == "smoothed"
        refused.append(sum(" s=" in attempt for attempt in plan.smoothing_attempts))
    return {
        "setup": statistics.median(setup) * 1e3,
        "search": statistics.median(search) * 1e3,
        "smoothing": statistics.median(smooth) * 1e3,
        "refused": statistics.mean(refused),
        "smoothed": smoothed / roads,
    }


def kinematic_lines(sizes: list[int], roads: int) -> list[str]:
    lines = [
        "",
        f"## The kinematic profile ({roads} drivable roads a size, one-shot)",
        "",
        "Medians in ms of `Planner(...)` (its set-up), the search and the smoothing with its "
        "verification (both inside `plan`). The path is fitted in stretches of about two "
        "turning radii; refused is the mean number of stretch fits a plan's verification "
        "refused (mostly for the curvature limit, which a smoothing spline through the "
        "search's turns can overshoot): each is fitted again with a smaller factor, or in two "
        "pieces; smoothed is the share of trajectories smoothed throughout.",
        "",
        "| roads | set-up | search | smoothing + verification | total | refused | smoothed |",
        "|---|---|---|---|---|---|---|",
    ]
    for size in sizes:
        k = kinematic_stages(size, roads)
        total = k["setup"] + k["search"] + k["smoothing"]
        lines.append(
            f"| {size // 10} m ({size}²) | {k['setup']:.1f} | {k['search']:.1f} | "
            f"{k['smoothing']:.1f} | {total:.1f} | {k['refused']:.1f} | "
            f"{100 * k['smoothed']:.0f} % |"
        )
        print(lines[-1], flush=True)
    return lines


def import_lines(repeats: int) -> list[str]:
    """What ``import bevplan`` costs a user who only plans: wall time of a fresh interpreter that
    imports it, less one that imports nothing, and which heavy modules it loaded."""
    probe = (
        "import sys, time; t = time.perf_counter(); import bevplan; "
        "print(time.perf_counter() - t, *[m for m in ('matplotlib', 'PIL', 'tqdm', 'scipy') "
        "if m in sys.modules])"
    )
    runs = [
        subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
        for _ in range(repeats)
    ]
    seconds = [float(r.stdout.split()[0]) for r in runs]
    loaded = runs[0].stdout.split()[1:]
    return [
        "",
        "## `import bevplan`",
        "",
        f"A fresh interpreter's `import bevplan`: median {1e3 * statistics.median(seconds):.0f} ms "
        f"({1e3 * min(seconds):.0f}-{1e3 * max(seconds):.0f} over {repeats} processes); of the "
        f"heavy modules it loads {', '.join(loaded) or 'none'} (matplotlib, Pillow and tqdm load "
        "with `bevplan.maps`, `bevplan.scenarios` and `bevplan.tools`, when first read).",
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--sizes", type=int, nargs="+", default=[400, 1000, 2000])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--roads", type=int, default=10, help="drivable roads a size (kinematic)")
    parser.add_argument("--out", default="docs/benchmarks/stages.md")
    args = parser.parse_args()
    lines = [
        f"# Stages of the profiles ({time.strftime('%Y-%m-%d')})",
        "",
        f"Written by `benchmarks/stage_timing.py --repeats {args.repeats}` (`make bench`): "
        "bevplan "
        f"{bevplan.__version__}, haul-road scenario seed 0, medians of "
        f"{args.repeats} runs in ms, a new planner per run in one process; the search "
        "includes the binding, smoothing is the Python B-spline (and the speed profile), "
        "made when the trajectory is first read, metrics when they are first read. `astar` "
        'sets up only the bit lines of the free cells (its "field" column); its metrics '
        "build the footprint's row tables, not the safety field.",
        "",
        "| map | profile | set-up (field) | search | smoothing | metrics | total | expansions |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for size in args.sizes:
        for profile in ("astar", "paper"):
            t = time_stages(size, profile, args.repeats)
            total = t["field"] + t["search"] + t["smoothing"] + t["metrics"]
            lines.append(
                f"| {size}² | {profile} | {t['field']:.1f} | {t['search']:.1f} | "
                f"{t['smoothing']:.1f} | {t['metrics']:.1f} | {total:.1f} | {t['expansions']} |"
            )
            print(lines[-1], flush=True)
    lines += kinematic_lines([1000, 2000], args.roads)
    lines += import_lines(args.repeats)
    write_report(args.out, lines)


if __name__ == "__main__":
    main()
