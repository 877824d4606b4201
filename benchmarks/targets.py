"""The performance targets, measured as a user calls the public API, one row per target with
the figure measured, the spread over repeats, and whether it is met (or by how much it is
missed). Writes a dated markdown report.

    python benchmarks/targets.py --out docs/benchmarks/targets.md
"""

from __future__ import annotations

import argparse
import dataclasses
import datetime
import os
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

import bevplan
from bevplan import PlannerConfig, scenarios
from bevplan.maps import read_movingai, read_scenarios
from bevplan.processing.smoothing import bspline

sys.path.insert(0, str(Path(__file__).parent))
from measuring import (
    fitpack_share,
    fresh_process_plan,
    one_each,
    released_share,
    thread_ratios,
    write_report,
)
from paper_python import paper_astar

REPO = Path(__file__).resolve().parents[1]
DATA = Path(os.environ.get("BEVPLAN_SHARED_DATA", REPO.parent / "shared" / "data"))
MOVINGAI = ["Berlin_0_256", "Paris_0_512", "den520d", "maze512-8-0", "random512-10-0"]


@dataclasses.dataclass
class Row:
    target: str
    measured: str
    spread: str
    met: bool
    note: str = ""
    gap: str = ""  # how far a missed target is, as a share of it

    def line(self) -> str:
        verdict = "met" if self.met else f"**missed** ({self.gap})" if self.gap else "**missed**"
        return f"| {self.target} | {self.measured} | {self.spread} | {verdict} | {self.note} |"


def over(measured: float, ceiling: float) -> str:
    """How far a figure that should be at most ``ceiling`` is, as a multiple of it."""
    return f"{measured / ceiling:.2f}x the target"


def reached(measured: float, floor: float) -> str:
    """How far a figure that should be at least ``floor`` got, as a share of it."""
    return f"{measured / floor:.0%} of the target"


def median_and_p95_over(median: float, p95: float, median_target: float, p95_target: float) -> str:
    return f"median {median / median_target:.2f}x, p95 {p95 / p95_target:.2f}x the target"


def timed_call(fn: Callable[[], object]) -> float:
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


def median_of_runs(fn: Callable[[], object], repeats: int) -> tuple[float, float, float]:
    """Median, fastest and slowest of `repeats` timed calls."""
    times = [timed_call(fn) for _ in range(repeats)]
    return statistics.median(times), min(times), max(times)


def movingai_queries(per_map: int) -> list[tuple[str, np.ndarray, tuple, tuple]]:
    out = []
    for name in MOVINGAI:
        grid = read_movingai(DATA / "movingai" / f"{name}.map").occupancy
        entries = read_scenarios(DATA / "movingai" / f"{name}.map.scen")
        # The longer queries of each map: where the search, not the call's overhead, is timed.
        for e in entries[-per_map:]:
            out.append((name, grid, e.start, e.goal))
    for size in (1000, 2000):
        s = scenarios.generate(0, size=size)
        out.append((f"haul road {size}²", s.grid, s.start, s.goal))
    return out


def fit_times(grid: np.ndarray, start: tuple, goal: tuple, config: PlannerConfig) -> str:
    """How long scipy's B-spline takes through this query's path: with the configured smoothing
    factor, and interpolating (s = 0)."""
    points = bevplan.plan(grid, start, goal, config).points
    at = lambda s: timed_call(lambda: bspline(points, s, config.sample_spacing))
    return (
        f"{at(config.smoothing):.2f} s for {len(points)} cells at s = {config.smoothing:g} m², "
        f"against {1e3 * at(0.0):.1f} ms to interpolate"
    )


def astar_rows(repeats: int, per_map: int) -> list[Row]:
    import pyastar2d

    path_only, with_all = [], []
    maze = ""
    for name, grid, start, goal in movingai_queries(per_map):
        weights = np.where(grid, np.inf, 1.0).astype(np.float32)
        config = PlannerConfig(profile="astar", resolution=1.0)
        peer = median_of_runs(
            lambda: pyastar2d.astar_path(weights, start, goal, allow_diagonal=True), repeats
        )[0]
        ours = median_of_runs(lambda: bevplan.plan(grid, start, goal, config).cells, repeats)[0]

        def everything() -> None:
            p = bevplan.plan(grid, start, goal, config)
            _ = (p.cells, p.trajectory, p.metrics)

        full = median_of_runs(everything, repeats)[0]
        path_only.append(ours / peer)
        with_all.append(full / peer)
        if name == "maze512-8-0":  # the longest of its queries comes last
            maze = fit_times(grid, start, goal, config)
    spread = lambda r: f"{min(r):.2f}-{max(r):.2f} over {len(r)} queries"
    return [
        Row(
            "`astar` one-shot `bevplan.plan(...).cells` / pyastar2d one call ≤ 1.0x",
            f"{statistics.median(path_only):.2f}x",
            spread(path_only),
            statistics.median(path_only) <= 1.0,
            "no safety field, no smoothing, no metrics until they are read",
            over(statistics.median(path_only), 1.0),
        ),
        Row(
            "`astar` with `.trajectory` and `.metrics` read / pyastar2d ≤ 2x",
            f"{statistics.median(with_all):.2f}x",
            spread(with_all),
            statistics.median(with_all) <= 2.0,
            "scipy's B-spline through every cell of the path: one fit a query, but at 1 m cells "
            f"the default s leaves FITPACK nearly a knot per cell (on maze512: {maze}); then "
            "the speed profile, and the truck's footprint along every trajectory sample; "
            "pyastar2d returns the cells alone (stages.md)",
            over(statistics.median(with_all), 2.0),
        ),
    ]


def pure_python_time() -> float:
    """Seconds of the pure-Python paper algorithm at 400² (one run): the speed of this machine
    beside the absolute targets, and the reference of the speed-up row."""
    s = scenarios.generate(0, size=400)
    return timed_call(lambda: paper_astar(s.grid, s.start, s.goal, resolution=s.resolution))


def one_call_stages(s: scenarios.Scenario) -> str:
    """The field's and the search's share of one call (a warm-up before the timed runs)."""
    timings = bevplan.plan(s.grid, s.start, s.goal).timings
    return (
        f"the field {1e3 * timings['field']:.0f} ms and the search "
        f"{1e3 * timings['search']:.0f} ms of one call"
    )


def paper_rows(repeats: int, python_time: float) -> list[Row]:
    sizes = (400, 1000, 2000, 4000)
    medians, spreads, stages = {}, {}, {}
    for size in sizes:
        s = scenarios.generate(0, size=size)
        stages[size] = one_call_stages(s)
        m, lo, hi = median_of_runs(lambda: bevplan.plan(s.grid, s.start, s.goal), repeats)
        medians[size], spreads[size] = m, f"{1e3 * lo:.0f}-{1e3 * hi:.0f} ms"
    styles, style_stages = {}, {}
    for name in scenarios.TYPICAL:
        s = scenarios.typical(name, size=2000)
        style_stages[name] = one_call_stages(s)
        styles[name] = median_of_runs(lambda: bevplan.plan(s.grid, s.start, s.goal), repeats)[0]
    slowest_style = max(styles, key=lambda name: styles[name])
    cells = np.log([float(n * n) for n in sizes])
    exponent = float(np.polyfit(cells, np.log([medians[n] for n in sizes]), 1)[0])
    speedup = python_time / medians[400]
    return [
        Row(
            "`paper` one-shot `bevplan.plan` at 2000² ≤ 100 ms (moonshot 60)",
            f"{1e3 * medians[2000]:.0f} ms",
            spreads[2000],
            medians[2000] <= 0.1,
            f"{stages[2000]} (stages.md)"
            if medians[2000] <= 0.1
            else f"the field and the search alone take longer: {stages[2000]} (stages.md)",
            over(medians[2000], 0.1),
        ),
        Row(
            "`paper` one-shot at 2000² on the paper's three road styles (a: gently winding, "
            "b: strongly winding, c: dense intrusions) ≤ 100 ms",
            ", ".join(f"{name}: {1e3 * t:.0f} ms" for name, t in styles.items()),
            f"medians of {repeats} runs each",
            max(styles.values()) <= 0.1,
            ""
            if max(styles.values()) <= 0.1
            else f"the search expands more on the winding roads than on the default one: on "
            f"{slowest_style}, {style_stages[slowest_style]}",
            f"the slowest style {over(max(styles.values()), 0.1)}",
        ),
        Row(
            "`paper` one-shot at 4000² ≤ 400 ms",
            f"{1e3 * medians[4000]:.0f} ms",
            spreads[4000],
            medians[4000] <= 0.4,
            stages[4000] if medians[4000] <= 0.4 else f"as at 2000²: {stages[4000]}",
            over(medians[4000], 0.4),
        ),
        Row(
            "`paper` growth exponent in cells (400²-4000²) ≤ 1.1",
            f"{exponent:.2f}",
            ", ".join(f"{n}²: {1e3 * medians[n]:.0f} ms" for n in sizes),
            exponent <= 1.1,
            gap=over(exponent, 1.1),
        ),
        Row(
            "`paper` whole call ≥ 100x the pure-Python algorithm (400²)",
            f"{speedup:.0f}x",
            f"pure Python {python_time:.1f} s (one run)",
            speedup >= 100,
            gap=reached(speedup, 100),
        ),
    ]


def kinematic_rows(count_100: int, count_200: int) -> list[Row]:
    rows = []
    for size, count, median_target, p95_target in (
        (1000, count_100, 0.012, 0.030),
        (2000, count_200, 0.040, 0.100),
    ):
        times, parts, smoothed, verified, ok = [], [], 0, 0, 0
        config = PlannerConfig(profile="kinematic")
        for seed in range(count):
            s = scenarios.drivable(seed, size=size)
            t = time.perf_counter()
            planner = bevplan.Planner(s.grid, config)
            set_up = time.perf_counter() - t
            plan = planner.plan(s.start_pose, s.goal_pose)
            times.append(time.perf_counter() - t)
            parts.append((set_up, plan.timings["search"], plan.timings["smoothing"]))
            if plan.ok and plan.trajectory is not None:
                ok += 1
                smoothed += plan.trajectory_source == "smoothed"
                verified += not planner.trajectory_collides(plan.trajectory.poses).any()
        median, p95 = statistics.median(times), float(np.percentile(times, 95))
        road = f"{size // 10} m roads"
        rows += [
            Row(
                f"`kinematic` one-shot (Planner + plan) on {road}: median ≤ "
                f"{1e3 * median_target:.0f} ms, p95 ≤ {1e3 * p95_target:.0f} ms",
                f"{1e3 * median:.1f} / {1e3 * p95:.1f} ms",
                f"{1e3 * min(times):.0f}-{1e3 * max(times):.0f} ms over {count} roads",
                median <= median_target and p95 <= p95_target,
                kinematic_reason(parts, times),
                median_and_p95_over(median, p95, median_target, p95_target),
            ),
            Row(
                f"`kinematic` on {road}: every success verified between samples"
                + (", ≥ 95 % smoothed" if size == 2000 else ""),
                f"{ok}/{count} succeed, {verified}/{ok} verified, {smoothed}/{ok} smoothed",
                "",
                verified == ok and (size != 2000 or smoothed >= 0.95 * ok),
                "stretches where no B-spline kept within the curvature limit were kept as the "
                "search drove them, or the raw path returned"
                if size == 2000 and smoothed < 0.95 * ok
                else "",
            ),
        ]
    return rows


def tpcap_rows(repeats: int) -> list[Row]:
    """The kinematic one-shot on maps not made by the project's generator: the TPCAP parking
    cases (tight manoeuvres with reverse, the competition's car, the tight-manoeuvre benchmark's
    1 s budget), held to the 100 m roads' target."""
    from tight_manoeuvres import escape_words, tpcap_queries

    times, ok, outcomes, sealed = [], 0, [], []
    for q in tpcap_queries(0.1):
        plans = []
        one_shot = lambda: plans.append(
            bevplan.Planner(q.grid, q.config).plan_pose(q.start, q.goal)
        )
        times.append(median_of_runs(one_shot, repeats)[0])
        ok += plans[-1].ok
        outcomes.append(f"{q.name} ({plans[-1].status.name})")
        # A failure's evidence: how far its goal can be left at all.
        if plans[-1].ok:
            sealed.append("")
        else:
            moved = escape_words(bevplan.Planner(q.grid, q.config), q.goal.pose)
            sealed.append(f" (wiggles driven to contact move the car {moved} from its goal)")
    median, p95 = statistics.median(times), float(np.percentile(times, 95))
    slowest = int(np.argmax(times))
    others = max(t for i, t in enumerate(times) if i != slowest)
    return [
        Row(
            "`kinematic` one-shot (Planner + plan_pose) on the TPCAP cases (not our generator): "
            "median ≤ 12 ms, p95 ≤ 30 ms",
            f"{1e3 * median:.1f} / {1e3 * p95:.1f} ms",
            f"{1e3 * min(times):.0f}-{1e3 * max(times):.0f} ms over {len(times)} cases, "
            f"{ok} succeed",
            median <= 0.012 and p95 <= 0.030,
            "parking with reverse: the search expands hundreds to thousands of bins near the car "
            f"(tight-manoeuvres.md gives each case); the slowest, {outcomes[slowest]}, took "
            f"{1e3 * times[slowest]:.0f} ms of the 1 s budget{sealed[slowest]}; the others "
            f"took at most {1e3 * others:.0f} ms",
            median_and_p95_over(median, p95, 0.012, 0.030),
        )
    ]


def yard_rows(repeats: int, count: int) -> list[Row]:
    """The kinematic one-shot for a car on open walled yards: PythonRobotics' Hybrid A* scene
    and seeded ones like it, where a wall's end must be swung wide round."""
    from tight_manoeuvres import yard_queries

    times, expansions, ok = [], [], 0
    for q in yard_queries(count):
        plans = []
        one_shot = lambda: plans.append(
            bevplan.Planner(q.grid, q.config).plan_pose(q.start, q.goal)
        )
        times.append(median_of_runs(one_shot, repeats)[0])
        ok += plans[-1].ok
        expansions.append(plans[-1].expansions)
    median = statistics.median(times)
    return [
        Row(
            "`kinematic` one-shot for a car on open walled yards of 50-80 m (PythonRobotics' "
            "scene and seeded ones): median ≤ 100 ms",
            f"{1e3 * median:.1f} ms",
            f"{1e3 * min(times):.0f}-{1e3 * max(times):.0f} ms over {len(times)} yards, "
            f"{ok} succeed",
            median <= 0.100,
            f"median {statistics.median(expansions):.0f} expansions, at most {max(expansions)}; "
            "open-yards.md gives each yard beside OMPL",
            over(median, 0.100),
        )
    ]


def kinematic_reason(parts: list[tuple[float, float, float]], times: list[float]) -> str:
    """Where a one-shot kinematic plan's time goes: medians over the roads, and the slowest."""
    set_up, search, smoothing = (1e3 * statistics.median(p[i] for p in parts) for i in range(3))
    slowest = [1e3 * t for t in parts[int(np.argmax(times))]]
    return (
        f"median set-up {set_up:.0f} ms (the field's EDT, the obstacle heuristic), search "
        f"{search:.0f} ms (its footprint checks), smoothing and verification {smoothing:.0f} ms "
        "(B-spline fits, one or more a stretch of two turning radii); the slowest road: "
        f"{slowest[0]:.0f}, {slowest[1]:.0f} and {slowest[2]:.0f} ms (stages.md)"
    )


#: What holds the GIL in each profile's plan beside the fit (stages.md shows the stages).
THREAD_REASONS = {
    "astar": "the numpy that samples the curve through every cell of the path and builds the "
    "metrics",
    "paper": "the numpy that builds the trajectory and the metrics",
    "kinematic": "the numpy that makes and checks each stretch's trajectory",
}


#: The share of a plan that may hold the GIL for two threads to reach 1.8x by Amdahl's law.
GIL_SHARE_FOR_1_8X = 1 / 9


def amdahl(held: float) -> float:
    """Two threads' throughput over one's when ``held`` of a plan runs one thread at a time."""
    return 1.0 / (held + (1.0 - held) / 2.0)


def thread_reason(profile: str, held: float, fit: float | None) -> str:
    """Why two threads fall short: the share of a plan that holds the GIL, and the ratio
    Amdahl's law gives for it (which the measured ratios follow)."""
    fit_part = "" if fit is None else f"FITPACK's fit inside scipy's splprep {fit:.0%}, "
    needs = f"1.8x needs at most {GIL_SHARE_FOR_1_8X:.0%}"
    if fit is not None and fit > GIL_SHARE_FOR_1_8X:
        needs += ", less than the fit alone"
    return (
        f"{held:.0%} of a plan on one thread holds the GIL: {fit_part}the rest "
        f"{THREAD_REASONS[profile]}. Amdahl's law gives two threads {amdahl(held):.2f}x for "
        f"that; {needs}"
    )


def thread_rows(plans: int) -> list[Row]:
    rows = []
    for profile in ("astar", "paper", "kinematic"):
        for size in (400, 1000):
            count = plans if size == 400 else max(8, plans // 4)
            if profile == "kinematic":
                # 100 m roads both: a truck-sized road needs more than 40 m.
                s = scenarios.drivable(0, size=size, resolution=100.0 / size)
                config = PlannerConfig(profile="kinematic", resolution=s.resolution)
                planner = one_each([bevplan.Planner(s.grid, config) for _ in range(2)])
                query = lambda: planner().plan(s.start_pose, s.goal_pose)
            else:
                g = scenarios.generate(1, size=size)
                config = PlannerConfig(profile=profile, resolution=g.resolution)
                planner = one_each([bevplan.Planner(g.grid, config) for _ in range(2)])
                query = lambda: planner().plan(g.start, g.goal)

            def work(i: int) -> bool:
                plan = query()  # the whole result read, as a user reads it
                return plan.trajectory is not None and plan.metrics is not None

            _, _, ratios = thread_ratios(work, count)
            ratio = statistics.median(ratios)
            reason = (
                thread_reason(
                    profile, 1.0 - released_share(work, count), fitpack_share(work, count)
                )
                if ratio < 1.8
                else ""
            )
            rows.append(
                Row(
                    f"`{profile}` at {size}²: two threads ≥ 1.8x one thread's plans per second",
                    f"{ratio:.2f}x",
                    f"{min(ratios):.2f}-{max(ratios):.2f}",
                    ratio >= 1.8,
                    reason,
                    reached(ratio, 1.8),
                )
            )
    return rows


def memory_rows() -> list[Row]:
    rows = []
    size = 4000
    for profile in ("astar", "paper", "kinematic"):
        if profile == "kinematic":
            road = scenarios.drivable(0, size=size)
            grid, start, goal = road.grid, road.start_pose, road.goal_pose
        else:
            s = scenarios.generate(0, size=size)
            grid, start, goal = s.grid, s.start, s.goal
        result = fresh_process_plan(grid, profile, 0.1, start, goal)
        per_cell = result["bytes"] / (size * size)
        rows.append(
            Row(
                f"`{profile}` peak memory at {size}² ≤ 64 bytes a cell (plan, trajectory and "
                "metrics)",
                f"{per_cell:.0f} B/cell",
                "one fresh process" + ("" if result["ok"] else ", the plan failed"),
                per_cell <= 64,
                gap=over(per_cell, 64),
            )
        )
    return rows


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default="docs/benchmarks/targets.md")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--per-map", type=int, default=4, help="MovingAI queries per map")
    args = parser.parse_args()
    python_time = pure_python_time()
    sections = [
        ("astar", lambda: astar_rows(args.repeats, args.per_map)),
        ("paper", lambda: paper_rows(args.repeats, python_time)),
        ("kinematic", lambda: kinematic_rows(20, 8) + tpcap_rows(3) + yard_rows(3, 15)),
        ("threads", lambda: thread_rows(40)),
        ("memory", memory_rows),
    ]
    rows: list[Row] = []
    for name, run in sections:
        print(f"{name} ...", file=sys.stderr, flush=True)
        section = run()
        print("\n".join(r.line() for r in section), file=sys.stderr, flush=True)
        rows += section
    met = sum(r.met for r in rows)
    text = [
        f"# Performance targets ({datetime.date.today().isoformat()})",
        "",
        "Written by `benchmarks/targets.py` (`make bench`) on this machine "
        f"({os.cpu_count()} cores, shared). Each figure is the public API timed as a user calls "
        f"it, the median of {args.repeats} runs unless said; the spread is fastest-slowest. "
        f"{met} of {len(rows)} targets met. The absolute targets depend on the machine: this "
        f"one ran the pure-Python paper algorithm at 400² in {python_time:.1f} s (a gauge to "
        "set beside another run's). Where the time goes: "
        "[stages.md](stages.md).",
        "",
        "| target | measured | spread | verdict | why |",
        "|---|---|---|---|---|",
        *(r.line() for r in rows),
        "",
    ]
    write_report(args.out, text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
