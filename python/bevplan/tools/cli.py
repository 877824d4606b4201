"""Command line: ``bevplan demo``, ``bevplan plan MAP ...``, ``bevplan bench`` and
``bevplan sim``.

Figures and the experiment bring matplotlib and tqdm: they are imported inside the commands that
use them, so that ``bevplan plan`` without ``--plot`` starts without either."""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import NoReturn

from .. import maps, scenarios
from .._core import InvalidInputError
from ..config import PROFILES, PlannerConfig
from ..goal import Goal
from ..planner import Planner
from . import report
from .export import summary, write_trajectory

EXIT_OK, EXIT_NO_PLAN, EXIT_BAD_INPUT = 0, 1, 2
TRAJECTORY_SUFFIXES = (".csv", ".json")
FIGURE_SUFFIXES = (".png", ".pdf", ".svg")


class OutputError(InvalidInputError):
    """An output path that cannot be written: the message names it."""


class Parser(argparse.ArgumentParser):
    """argparse, with a usage error said in one line (and exit status 2)."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message} (see {self.prog} -h)\n")


def _writable(path: str | None, suffixes: tuple[str, ...], what: str) -> None:
    """Refuse an output path that is a folder, has an unknown suffix or sits in a folder that
    cannot be made, before any work is done."""
    if path is None:
        return
    target = Path(path)
    if target.is_dir():
        raise OutputError(f"{what} {path} is a folder")
    if target.suffix.lower() not in suffixes:
        raise OutputError(f"{what} {path}: the suffix must be one of {', '.join(suffixes)}")
    _writable_folder(str(target.parent), what)


def _writable_folder(folder: str, what: str) -> None:
    target = Path(folder)
    try:
        target.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"{what}: cannot make the folder {folder}: {exc.strerror}") from None
    if not target.is_dir() or not os.access(target, os.W_OK):
        raise OutputError(f"{what}: the folder {folder} is not writable")


def _nonnegative(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be 0 or more, got {value}")
    return value


def _pocket_demo(out: Path) -> int:
    _writable_folder(str(out), "--out")
    from .plotting import manoeuvre_figure

    area = scenarios.pocket(0)
    planner = Planner(area.grid, area.config())
    plans = {
        "loading pocket": planner.plan_pose(area.start, area.goal),
        "dump edge": planner.plan_pose(area.start, area.dump_goal),
    }
    print(
        f"Loading area {area.name}: {area.grid.shape[1]} x {area.grid.shape[0]} cells at "
        f"{area.resolution} m; reverse into the pocket ({area.goal.approach_length:.1f} m "
        f"straight) and to the dump edge ({area.dump_goal.approach_length:.1f} m straight)\n"
    )
    print(
        "| spot | status | trajectory | length (m) | cusps | stops | driven in (s) "
        "| end error (m) | planned in (ms) |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for (name, plan), goal in zip(plans.items(), (area.goal, area.dump_goal)):
        traj = plan.trajectory
        error = (
            math.hypot(traj.x[-1] - goal.pose[0], traj.y[-1] - goal.pose[1])
            if traj is not None
            else math.nan
        )
        print(
            f"| {name} | {plan.status.name} | {plan.trajectory_source} | "
            f"{traj.length if traj else math.nan:.2f} | {traj.cusps if traj else '-'} | "
            f"{traj.stops if traj else '-'} | {plan.execution_time:.1f} | "
            f"{error:.4f} | {1e3 * plan.timings['total']:.1f} |"
        )
    figure = manoeuvre_figure(
        area.grid,
        area.resolution,
        plans,
        area.vehicle,
        out / "demo_pocket.png",
        f"Spotting in loading area {area.name}",
    )
    print(f"\nFigure: {figure}")
    return EXIT_OK if all(p.ok for p in plans.values()) else EXIT_NO_PLAN


def _demo(args: argparse.Namespace) -> int:
    from .plotting import Panel, comparison_figure

    if args.scenario == "pocket":
        return _pocket_demo(Path(args.out))
    _writable_folder(args.out, "--out")
    scenario = report.scenario_by_name(args.scenario)
    plans = report.run_profiles(scenario)
    rows = [report.row(name, plan) for name, plan in plans.items()]
    print(
        f"Scenario {scenario.name}: {scenario.grid.shape[1]} x {scenario.grid.shape[0]} cells at "
        f"{scenario.resolution} m, start {scenario.start}, goal {scenario.goal}\n"
    )
    print(report.markdown_table(rows))
    figure = comparison_figure(
        [Panel.of(f"Scenario ({scenario.name})", scenario, plans)],
        scenario.resolution,
        Path(args.out) / f"demo_{scenario.name}.png",
    )
    print(f"\nFigure: {figure}")
    # The truck does not fit the paper's 40 m scenarios; that is a finding, not a failure.
    return EXIT_OK if all(r.ok for r in rows if r.profile != "kinematic") else EXIT_NO_PLAN


def _goal(args: argparse.Namespace, pose: Sequence[float]) -> Goal | Sequence[float]:
    """The goal pose, as a Goal when the command line sets its tolerances or approach."""
    if (
        args.approach_length is None
        and args.position_tolerance is None
        and args.heading_tolerance is None
        and not args.approach_reverse
    ):
        return pose
    if len(pose) != 3:
        raise InvalidInputError("a goal with tolerances or an approach needs X Y YAW")
    return Goal(
        pose=(pose[0], pose[1], pose[2]),
        position_tolerance=args.position_tolerance,
        heading_tolerance_deg=args.heading_tolerance,
        approach_length=args.approach_length or 0.0,
        approach_direction=-1 if args.approach_reverse else 1,
    )


def _plan(args: argparse.Namespace) -> int:
    _writable(args.out, TRAJECTORY_SUFFIXES, "--out")
    _writable(args.plot, FIGURE_SUFFIXES, "--plot")
    config = PlannerConfig.from_toml(args.config) if args.config else PlannerConfig()
    start, goal = args.start, args.goal
    if Path(args.map).suffix.lower() == ".csv":
        # A TPCAP parking case brings its poses and its vehicle; it is planned with reverse.
        resolution = 0.1 if args.resolution is None else args.resolution
        case = maps.load_tpcap(args.map, resolution=resolution)
        grid_map, start, goal = case.grid_map, start or case.start, goal or case.goal
        config = config.replace(
            profile="kinematic",
            vehicle=case.vehicle,
            kinematic=dataclasses.replace(config.kinematic, allow_reverse=True),
        )
    else:
        if start is None or goal is None:
            raise InvalidInputError(
                "--start and --goal are needed (only a TPCAP case brings its own)"
            )
        grid_map = maps.load(
            args.map, resolution=args.resolution, unknown_is_free=args.unknown_free
        )
    if args.profile:
        config = config.replace(profile=args.profile)
    plan = grid_map.plan(start, _goal(args, goal), config)
    if args.json:
        print(json.dumps(summary(plan)))
    if not plan.ok:
        print(f"bevplan: {plan.status.name}: {plan.message}", file=sys.stderr)
        return EXIT_NO_PLAN
    if args.out:
        write_trajectory(plan, args.out)
    if args.plot:
        from .plotting import map_figure

        map_figure(grid_map, plan, args.plot, config.vehicle)
    if not args.json:
        m = plan.metrics
        assert m is not None
        print(
            f"{plan.status.name}: {len(plan.trajectory or [])} samples, length {m.length:.2f} m, "
            f"min clearance {m.min_clearance:.2f} m, cost {plan.cost:.3f}, "
            f"driven in {m.execution_time:.1f} s with {m.stops} stops, "
            f"planned in {1e3 * plan.timings['total']:.1f} ms"
        )
    return EXIT_OK


def _sim(args: argparse.Namespace) -> int:
    from ..rolling import RollingOptions
    from ..sim import PurePursuit, RearWheelFeedback, Sensor, haul, pocket, run
    from .sim_figures import run_animation, run_figure

    out = Path(args.out)
    _writable_folder(str(out), "--out")
    scenario = haul(args.seed) if args.scenario == "haul" else pocket(args.seed)
    # With noise, a cell counts once seen on 3 updates running (RollingOptions.confirm_updates).
    options = RollingOptions(confirm_updates=3) if args.noise else RollingOptions()
    sensor = Sensor(scenario.config.resolution, flicker=args.noise, seed=args.seed)
    # A bag keeps what the sensor gave once a second: enough to replay, small enough to share.
    tracker = (PurePursuit if args.tracker == "pure-pursuit" else RearWheelFeedback)(
        scenario.vehicle
    )
    result = run(
        scenario, options, sensor, keep_grids_every=1.0 if args.bag else 0.0, tracker=tracker
    )
    print(result.metrics.summary())
    figure = run_figure(result, out / f"{scenario.name}.png")
    animation = run_animation(result, out / f"{scenario.name}.gif")
    print(f"Figure: {figure}\nAnimation: {animation}")
    if args.bag:
        from .recording import write_run

        print(f"Bag: {write_run(result, args.bag)}")
    return EXIT_OK if result.metrics.arrived and result.metrics.collisions == 0 else EXIT_NO_PLAN


def _replay(args: argparse.Namespace) -> int:
    from .recording import replay

    config = PlannerConfig.from_toml(args.config) if args.config else PlannerConfig()
    if not config.profile.kinematic:
        config = config.replace(profile="kinematic")
    goal = Goal(tuple(args.goal)) if args.goal else None
    cycles = replay(
        args.bag, config, goal, args.map_topic, args.pose_topic, args.out, args.realtime
    )
    print(f"{'t (s)':>8}  {'event':<10} {'ms':>6}  reason")
    for cycle in cycles:
        step = cycle.step
        print(
            f"{cycle.stamp / 1e9:8.2f}  {step.event.name:<10} "
            f"{1e3 * step.planning_time:6.1f}  {step.reason}"
        )
    if args.out:
        print(f"Plans: {args.out}")
    return EXIT_OK


def _sweep(args: argparse.Namespace) -> int:
    from .sweep import parse_seeds, summary, sweep, write_table

    out = Path(args.out)
    _writable_folder(str(out), "--out")
    rows = sweep(
        args.scenario,
        parse_seeds(args.seeds),
        args.noise,
        args.workers or None,
        False if args.ray is None else args.ray,
        progress=not args.quiet,
    )
    write_table(rows, out / "runs.csv")
    text = summary(rows)
    (out / "summary.txt").write_text(text + "\n")
    print(text)
    print(f"Table: {out / 'runs.csv'}")
    return (
        EXIT_OK if all(r.get("arrived") and not r.get("collisions") for r in rows) else EXIT_NO_PLAN
    )


def _bench(args: argparse.Namespace) -> int:
    from .experiment import run_experiment

    _writable_folder(args.out, "--out")
    result = run_experiment(
        n=args.n,
        size=args.size,
        seed=args.seed,
        out=Path(args.out),
        progress=not args.quiet,
        drivable=args.drivable,
    )
    print(result.markdown)
    for path in result.files:
        print(f"wrote {path}")
    return EXIT_OK if result.all_ok else EXIT_NO_PLAN


def _pose(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog="bevplan", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)

    demo = sub.add_parser("demo", help="compare every profile on a built-in scenario")
    demo.add_argument(
        "--scenario",
        choices=[*sorted(scenarios.TYPICAL), "haul", "pocket"],
        default="a",
        help="a, b, c: the paper's scenarios (40 m); haul: a 100 m road sized to "
        "the truck; pocket: reversing into a loading pocket and to a dump edge",
    )
    demo.add_argument("--out", default="out", help="folder for the figure (default: out)")
    demo.set_defaults(run=_demo)

    plan = sub.add_parser("plan", help="plan on a map file between map-frame poses")
    plan.add_argument(
        "map",
        help="ROS .yaml, image (with --resolution), .npy, MovingAI .map or a "
        "TPCAP case .csv (which brings start, goal and vehicle)",
    )
    plan.add_argument("--start", nargs="+", type=_pose, metavar="X Y [YAW]")
    plan.add_argument("--goal", nargs="+", type=_pose, metavar="X Y [YAW]")
    plan.add_argument(
        "--approach-length",
        type=float,
        metavar="M",
        help="the last M metres straight onto the goal (kinematic)",
    )
    plan.add_argument(
        "--approach-reverse",
        action="store_true",
        help="drive the approach in reverse (default: forward)",
    )
    plan.add_argument(
        "--position-tolerance",
        type=float,
        metavar="M",
        help="goal position tolerance (default: kinematic.goal_position_tolerance)",
    )
    plan.add_argument(
        "--heading-tolerance",
        type=float,
        metavar="DEG",
        help="goal heading tolerance (default: kinematic.goal_heading_tolerance_deg)",
    )
    plan.add_argument("--profile", choices=PROFILES)
    plan.add_argument("--config", help="TOML file with PlannerConfig values")
    plan.add_argument("--resolution", type=float, help="m per cell, for images and .npy")
    plan.add_argument(
        "--unknown-free",
        action="store_true",
        help="treat unknown cells of a ROS map as free (default: obstacles)",
    )
    plan.add_argument("--out", help="trajectory file, .csv or .json")
    plan.add_argument("--plot", help="PNG figure of the map and the trajectory")
    plan.add_argument("--json", action="store_true", help="print the result as JSON")
    plan.set_defaults(run=_plan)

    bench = sub.add_parser("bench", help="reproduce the paper's experiment (Table 2, Figs. 2-3)")
    bench.add_argument(
        "--n", type=_nonnegative, default=20, help="seeded scenarios besides a, b, c"
    )
    bench.add_argument("--size", type=int, default=400, help="map size in cells")
    bench.add_argument("--seed", type=int, default=0, help="first seed")
    bench.add_argument(
        "--drivable",
        type=_nonnegative,
        default=5,
        help="seeded drivable 100 m scenarios besides 'haul'",
    )
    bench.add_argument("--out", default="out/bench", help="folder for tables and figures")
    bench.add_argument("--quiet", action="store_true", help="no progress bar")
    bench.set_defaults(run=_bench)

    _add_sim(sub)
    return parser


def _add_sim(sub: argparse._SubParsersAction[Parser]) -> None:
    simulate = sub.add_parser("sim", help="drive a scenario in the closed-loop simulator")
    simulate.add_argument("--scenario", choices=("haul", "pocket"), default="haul")
    simulate.add_argument("--seed", type=_nonnegative, default=3)
    simulate.add_argument(
        "--noise", type=_nonnegative, default=0, help="flickering false detections a cycle"
    )
    simulate.add_argument("--out", default="out/sim", help="folder for the figure and the GIF")
    simulate.add_argument("--bag", help="also log the run to this ROS 2 bag (MCAP; .db3: sqlite3)")
    simulate.add_argument(
        "--tracker",
        choices=("rear-wheel", "pure-pursuit"),
        default="rear-wheel",
        help="the path tracker: rear-wheel feedback with curvature feed-forward, or pure pursuit",
    )
    simulate.set_defaults(run=_sim)

    replay = sub.add_parser("replay", help="replay a recorded bag through the rolling planner")
    replay.add_argument("bag", help="a rosbag2 folder (sqlite3 or MCAP)")
    replay.add_argument("--map-topic", default="/bevplan/grid")
    replay.add_argument("--pose-topic", default="/bevplan/odom")
    replay.add_argument(
        "--goal",
        type=float,
        nargs=3,
        metavar=("X", "Y", "YAW"),
        help="map-frame goal (default: the bag's /bevplan/goal)",
    )
    replay.add_argument("--config", help="planner configuration (TOML)")
    replay.add_argument("--out", help="write the plans, footprints and grids to this bag")
    replay.add_argument("--realtime", action="store_true", help="at the recording's pace")
    replay.set_defaults(run=_replay)

    sweep = sub.add_parser("sweep", help="closed-loop runs over many seeds")
    sweep.add_argument("--scenario", choices=("haul", "pocket"), default="haul")
    sweep.add_argument("--seeds", default="1-20", help="e.g. 1-200 or 1,4,9-12")
    sweep.add_argument("--noise", type=_nonnegative, default=0)
    sweep.add_argument("--workers", type=_nonnegative, default=0, help="0: every core")
    sweep.add_argument("--out", default="out/sweep", help="folder for runs.csv and summary.txt")
    sweep.add_argument(
        "--ray",
        nargs="?",
        const="",
        default=None,
        metavar="ADDRESS",
        help="run as Ray tasks (no ADDRESS: a local Ray)",
    )
    sweep.add_argument("--quiet", action="store_true", help="no progress bar")
    sweep.set_defaults(run=_sweep)


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    for name in ("start", "goal"):
        value = getattr(args, name, None)
        if value is not None and len(value) not in (2, 3):
            parser.error(f"--{name} takes X Y or X Y YAW")
    try:
        return int(args.run(args))
    except InvalidInputError as exc:
        print(f"bevplan: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as exc:  # an output that failed half-way (disk full, a folder gone)
        print(
            f"bevplan: error: cannot write {exc.filename or 'the output'}: {exc.strerror}",
            file=sys.stderr,
        )
        return EXIT_BAD_INPUT


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
