"""Tight manoeuvres, side by side: bevplan's kinematic profile and OMPL (RRTConnect over
Reeds-Shepp curves, the same footprint rule as its validity checker) on the shared TPCAP parking
cases, on bevplan's loading areas and on open walled yards for a car (PythonRobotics' Hybrid A*
scene and seeded ones like it). Every path either planner returns is checked by bevplan's
verifier between its samples. Writes a dated markdown report.

    python benchmarks/tight_manoeuvres.py --out docs/benchmarks/tight-manoeuvres.md
"""

from __future__ import annotations

import argparse
import dataclasses
import datetime
import math
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import bevplan
from bevplan import Goal, KinematicConfig, PlannerConfig, Trajectory, scenarios
from bevplan.maps import load_tpcap
from bevplan.processing.speed_profile import time_parameterize
from bevplan.trajectory import arc_length

sys.path.insert(0, str(Path(__file__).parent))
from measuring import write_report
from slot_escape import ENOUGH, RUNS, STEP, escape_distance

DATA = Path(
    os.environ.get("BEVPLAN_SHARED_DATA", Path(__file__).resolve().parents[2] / "shared" / "data")
)
#: Every query's budget, for both planners: a replanning cycle's worth.
BUDGET = 1.0
#: A jump in the wheel angle above this is driven by stopping to steer in place: how a
#: path whose curvature jumps is driven when nothing plans for the steering rate.
JUMP = math.radians(1.0)


@dataclasses.dataclass
class Outcome:
    ok: bool = False
    verified: bool = False
    seconds: list[float] = dataclasses.field(default_factory=list)
    length: float = math.nan
    cusps: int | None = None
    execution_time: float = math.nan  # s, driven under the vehicle's limits
    stops: int | None = None
    cost: float = math.nan  # J = execution_time + stop_penalty x stops
    cost_stopping: float = math.nan  # J of the search's path, stopping at every curvature jump
    note: str = ""

    @property
    def time(self) -> float:
        return statistics.median(self.seconds) if self.seconds else math.nan

    @property
    def spread(self) -> str:
        if len(self.seconds) < 2:
            return ""
        return f"{1e3 * min(self.seconds):.0f}-{1e3 * max(self.seconds):.0f}"


@dataclasses.dataclass
class Query:
    name: str
    grid: np.ndarray
    resolution: float
    start: tuple[float, float, float]  # grid frame
    goal: Goal  # grid frame
    config: PlannerConfig


def execution(out: Outcome, driven: Trajectory, stop_penalty: float) -> None:
    out.execution_time, out.stops = driven.execution_time, driven.stops
    out.cost = driven.execution_time + stop_penalty * driven.stops


def directions_of(poses: np.ndarray) -> np.ndarray:
    """+1 where a pose is reached moving along its heading, -1 against it; a pose reached
    without moving keeps the direction before it."""
    step = np.diff(poses[:, :2], axis=0)
    along = step[:, 0] * np.cos(poses[1:, 2]) + step[:, 1] * np.sin(poses[1:, 2])
    sign = np.sign(np.where(np.abs(along) > 1e-9, along, 0.0))
    moving = np.flatnonzero(sign)
    if len(moving) == 0:
        return np.ones(len(poses), dtype=np.int8)
    # Each step takes the sign of the last moving step at or before it (the first moving
    # step's for those before it).
    last = np.maximum.accumulate(np.where(sign != 0, np.arange(len(sign)), -1))
    filled = sign[np.where(last < 0, moving[0], last)].astype(np.int8)
    return np.concatenate([filled[:1], filled])


def run_bevplan(q: Query, repeats: int, reuse: bool) -> Outcome:
    """One-shot (a planner per query, as ``GridMap.plan`` does) or a reused planner."""
    out = Outcome()
    planner = bevplan.Planner(q.grid, q.config) if reuse else None
    for _ in range(repeats):
        t = time.perf_counter()
        p = (planner or bevplan.Planner(q.grid, q.config)).plan_pose(q.start, q.goal)
        out.seconds.append(time.perf_counter() - t)
    checker = planner or bevplan.Planner(q.grid, q.config)
    out.ok = p.ok
    if p.ok and p.trajectory is not None:
        traj = p.trajectory
        out.verified = not checker.trajectory_collides(traj.poses).any()
        out.length, out.cusps = traj.length, traj.cusps
        stop_penalty = q.config.kinematic.stop_penalty
        execution(out, traj, stop_penalty)
        if p.raw_path is not None:
            stopping = time_parameterize(p.raw_path, q.config.vehicle, stop_to_steer_above=JUMP)
            out.cost_stopping = stopping.execution_time + stop_penalty * stopping.stops
    else:
        out.note = p.status.name
    return out


def run_ompl(q: Query, repeats: int) -> Outcome:
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    ou.setLogLevel(ou.LOG_NONE)
    checker = bevplan.Planner(q.grid, q.config)
    out = Outcome()
    v = q.config.vehicle
    rows, cols = q.grid.shape
    for _ in range(repeats):
        t = time.perf_counter()
        space = ob.ReedsSheppStateSpace(v.min_turning_radius)
        bounds = ob.RealVectorBounds(2)
        bounds.setLow(0, 0.0)
        bounds.setHigh(0, cols * q.resolution)
        bounds.setLow(1, 0.0)
        bounds.setHigh(1, rows * q.resolution)
        space.setBounds(bounds)
        setup = og.SimpleSetup(space)
        setup.setStateValidityChecker(
            lambda s: not checker.footprint_collides([(s.getX(), s.getY(), s.getYaw())])[0]
        )
        info = setup.getSpaceInformation()
        info.setStateValidityCheckingResolution(
            q.config.kinematic.collision_step / space.getMaximumExtent()
        )
        start, goal = space.allocState(), space.allocState()
        for state, (x, y, yaw) in ((start, q.start), (goal, q.goal.pose)):
            state.setX(x)
            state.setY(y)
            state.setYaw((yaw + math.pi) % (2 * math.pi) - math.pi)  # SO(2) bounds: [-pi, pi)
        setup.setStartAndGoalStates(start, goal)
        setup.setPlanner(og.RRTConnect(info))
        solved = setup.solve(BUDGET)
        exact = bool(solved) and setup.haveExactSolutionPath()
        if exact:
            path = setup.getSolutionPath()
            path.interpolate(max(2, int(math.ceil(path.length() / 0.05)) + 1))
            poses = np.array([(s.getX(), s.getY(), s.getYaw()) for s in path.getStates()])
        out.seconds.append(time.perf_counter() - t)
    out.ok = exact
    if exact:
        out.verified = not checker.trajectory_collides(poses).any()
        out.length = float(np.hypot(*np.diff(poses[:, :2], axis=0).T).sum())
        path = Trajectory(
            x=poses[:, 0],
            y=poses[:, 1],
            yaw=poses[:, 2],
            curvature=np.zeros(len(poses)),
            s=arc_length(poses[:, 0], poses[:, 1]),
            direction=directions_of(poses),
        )
        out.cusps = path.cusps
        execution(out, time_parameterize(path, v), q.config.kinematic.stop_penalty)
    else:
        out.note = "no exact solution"
    return out


def tpcap_queries(resolution: float) -> list[Query]:
    out = []
    for path in sorted((DATA / "tpcap").glob("Case*.csv"), key=lambda p: int(p.stem[4:])):
        case = load_tpcap(path, resolution=resolution)
        gm = case.grid_map
        start, goal = gm.to_grid_pose(case.start), gm.to_grid_pose(case.goal)
        # The rule: margin 0.1 m, or 0.05 m where start or goal is closer than that.
        probe = bevplan.Planner(
            gm.occupancy,
            PlannerConfig(
                profile="kinematic",
                resolution=gm.resolution,
                vehicle=case.vehicle,
                kinematic=KinematicConfig(footprint_margin=0.0),
            ),
        )
        margin = 0.1 if probe.footprint_clearance([start, goal]).min() >= 0.1 else 0.05
        config = PlannerConfig(
            profile="kinematic",
            resolution=gm.resolution,
            vehicle=case.vehicle,
            max_planning_time=BUDGET,
            kinematic=KinematicConfig(allow_reverse=True, footprint_margin=margin),
        )
        out.append(Query(path.stem, gm.occupancy, gm.resolution, start, Goal(goal), config))
    return out


def pocket_queries(count: int) -> list[Query]:
    out = []
    for seed in range(count):
        area = scenarios.pocket(seed)
        config = area.config().replace(max_planning_time=BUDGET)
        out.append(
            Query(f"pocket {seed}", area.grid, area.resolution, area.start, area.goal, config)
        )
        out.append(
            Query(f"dump {seed}", area.grid, area.resolution, area.start, area.dump_goal, config)
        )
    return out


def yard_queries(count: int) -> list[Query]:
    yards = [scenarios.python_robotics()] + [scenarios.walled_yard(s) for s in range(count)]
    return [
        Query(
            y.name,
            y.grid,
            y.resolution,
            y.start,
            Goal(y.goal),
            y.config().replace(max_planning_time=BUDGET),
        )
        for y in yards
    ]


def percentile(values: list[float], q: float) -> float:
    return float(np.percentile(values, q)) if values else math.nan


def summary_rows(name: str, results: list[Outcome]) -> str:
    times = [r.time for r in results]
    ok = sum(r.ok for r in results)
    verified = sum(r.ok and r.verified for r in results)
    lengths = [r.length for r in results if r.ok]
    cusps = [r.cusps for r in results if r.ok and r.cusps is not None]
    return (
        f"| {name} | {ok}/{len(results)} | {verified}/{len(results)} | "
        f"{1e3 * statistics.median(times):.1f} | {1e3 * percentile(times, 95):.1f} | "
        f"{statistics.median(lengths) if lengths else math.nan:.1f} | "
        f"{statistics.median(cusps) if cusps else math.nan:.1f} |"
    )


def median_of(values: list[float]) -> float:
    values = [x for x in values if not math.isnan(x)]
    return statistics.median(values) if values else math.nan


def driving_rows(queries: list[Query], ours: list[Outcome], ompl: list[Outcome]) -> list[str]:
    """What driving each trajectory takes under the vehicle's limits, and its cost J."""
    lines = [
        "| query | bevplan: driven (s) | stops | cusps | J (s) | J, stopping at every "
        "curvature jump (s) | OMPL: driven (s) | stops | J (s) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]

    def num(x: float) -> str:
        return "-" if math.isnan(x) else f"{x:.1f}"

    for i, q in enumerate(queries):
        b, o = ours[i], ompl[i] if ompl else Outcome()
        lines.append(
            f"| {q.name} | {num(b.execution_time)} | {b.stops if b.stops is not None else '-'} | "
            f"{b.cusps if b.cusps is not None else '-'} | {num(b.cost)} | "
            f"{num(b.cost_stopping)} | {num(o.execution_time)} | "
            f"{o.stops if o.stops is not None else '-'} | {num(o.cost)} |"
        )
    lines.append(
        f"| median | {num(median_of([b.execution_time for b in ours]))} | | | "
        f"{num(median_of([b.cost for b in ours]))} | "
        f"{num(median_of([b.cost_stopping for b in ours]))} | "
        f"{num(median_of([o.execution_time for o in ompl]))} | | "
        f"{num(median_of([o.cost for o in ompl]))} |"
    )
    return lines


def cell(o: Outcome) -> str:
    """One planner's columns of a query row: time (spread), verified, length, cusps."""
    cusps = o.cusps if o.cusps is not None else "-"
    return (
        f"{1e3 * o.time:.1f} ({o.spread}) {'' if o.ok else o.note} | "
        f"{'yes' if o.verified else 'no'} | {o.length:.1f} | {cusps}"
    )


def escape_words(planner: bevplan.Planner, pose: tuple[float, float, float]) -> str:
    """How far the brute-force probe (slot_escape.py) wiggles the body from one of a query's
    ends (``planner``: the query's), in words: the evidence for a failure whose end is sealed
    in."""
    metres = escape_distance(planner, pose)
    return f"{ENOUGH:.0f} m or more" if metres >= ENOUGH else f"at most {metres:.2f} m"


def failures(queries: list[Query], outcomes: list[Outcome]) -> list[str]:
    """A line on each query bevplan fails: how far its ends can be left at all."""
    lines = []
    for q, o in zip(queries, outcomes, strict=True):
        if o.ok:
            continue
        planner = bevplan.Planner(q.grid, q.config)
        goal, start = escape_words(planner, q.goal.pose), escape_words(planner, q.start)
        lines.append(
            f"- {q.name} ({o.note}): wiggles driven to contact (`benchmarks/slot_escape.py`: up "
            f"to {RUNS} runs of alternating gear at full, half or no lock, the footprint with the "
            f"query's margin checked every {100 * STEP:.0f} cm) move the rear axle {goal} from "
            f"the goal and {start} from the start. The probe runs any length and checks poses "
            "only, more freely than the search."
        )
    return ["Where bevplan finds no path:", "", *lines, ""] if lines else []


def section(title: str, queries: list[Query], repeats: int, with_ompl: bool) -> str:
    print(f"{title}: {len(queries)} queries", file=sys.stderr)
    one_shot = [run_bevplan(q, repeats, reuse=False) for q in queries]
    reused = [run_bevplan(q, repeats, reuse=True) for q in queries]
    ompl = [run_ompl(q, repeats) for q in queries] if with_ompl else []
    lines = [
        f"### {title}",
        "",
        "| planner | success | verified | median (ms) | 95th percentile (ms) | "
        "median length (m) | median cusps |",
        "|---|---|---|---|---|---|---|",
        summary_rows("bevplan, one-shot (Planner + plan_pose)", one_shot),
        summary_rows("bevplan, reused planner (plan_pose)", reused),
    ]
    if ompl:
        lines.append(summary_rows("OMPL RRTConnect, Reeds-Shepp", ompl))
    lines += [
        "",
        "| query | bevplan (ms, spread) | verified | length (m) | cusps | OMPL (ms, spread) | "
        "verified | length (m) | cusps | OMPL / bevplan |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for i, q in enumerate(queries):
        b = one_shot[i]
        o = ompl[i] if ompl else Outcome()
        ratio = o.time / b.time if ompl and b.ok and o.ok else math.nan
        lines.append(
            f"| {q.name} | {cell(b)} | "
            + (f"{cell(o)} | {ratio:.2f} |" if ompl else "- | - | - | - | - |")
        )
    lines += ["", *failures(queries, one_shot), *driving_rows(queries, one_shot, ompl)]
    return "\n".join(lines) + "\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default="docs/benchmarks/tight-manoeuvres.md")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--pockets", type=int, default=10, help="seeded loading areas")
    parser.add_argument("--resolution", type=float, default=0.1, help="TPCAP raster (m)")
    parser.add_argument("--yards", type=int, default=15, help="seeded walled yards")
    parser.add_argument(
        "--scenes",
        choices=("tight", "yards"),
        default="tight",
        help="TPCAP and loading areas, or the walled yards",
    )
    args = parser.parse_args()
    try:
        import ompl  # noqa: F401

        with_ompl = True
    except ImportError:
        with_ompl = False
    text = [
        f"# {'Tight manoeuvres' if args.scenes == 'tight' else 'Open walled yards'}: bevplan "
        f"against OMPL ({datetime.date.today().isoformat()})",
        "",
        "Written by `benchmarks/tight_manoeuvres.py` (`make bench`) on this machine. Every "
        f"query has a budget of {BUDGET:.0f} s and counts, failures included, in the "
        "percentiles; each time is the median of "
        f'{args.repeats} runs (spread: fastest-slowest). "Verified": bevplan\'s verifier finds '
        "the grown footprint off every obstacle cell centre along the whole motion, between "
        "samples too. OMPL plans RRTConnect over Reeds-Shepp curves with the same footprint "
        "rule as its (pointwise) validity checker and the vehicle's full-lock radius; it "
        "cannot express a straight approach, so on the loading areas it plans to the goal "
        "pose alone.",
        "",
        "Driving: each trajectory timed under the vehicle's limits (bevplan's own speed "
        "profile, `bevplan.processing.speed_profile.time_parameterize`): speed caps, "
        "acceleration, braking, lateral "
        "acceleration, the steering rate (moving or standing) and a stand of gear_change_time "
        "at every cusp; J = driven time + stop_penalty x stops (gear changes included). "
        '"Stopping at every curvature jump" drives the search\'s own arcs and straights with a '
        f"stand to steer wherever the wheel angle jumps by more than {math.degrees(JUMP):.0f} "
        "degree, as a controller that cannot crawl through a jump would; bevplan's trajectory is "
        "the smoothed one, driven slowing down for the steering rate instead of stopping.",
        "",
    ]
    if args.scenes == "tight":
        text.append(
            section(
                f"TPCAP cases 1-10 ({args.resolution} m raster, the competition's car)",
                tpcap_queries(args.resolution),
                args.repeats,
                with_ompl,
            )
        )
        text.append(
            section(
                f"Loading areas (seeds 0-{args.pockets - 1}, the default truck; pocket "
                "and dump edge, straight reverse approach)",
                pocket_queries(args.pockets),
                args.repeats,
                with_ompl,
            )
        )
    else:
        text.append(
            section(
                f"Open walled yards (PythonRobotics' scene and seeds 0-{args.yards - 1}, its "
                "4.3 m car of radius 5.2 m, reverse allowed)",
                yard_queries(args.yards),
                args.repeats,
                with_ompl,
            )
        )
    write_report(args.out, text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
