"""Command line: ``bevplan demo``, ``bevplan plan MAP ...`` and ``bevplan bench``."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Sequence

from . import report, scenarios
from ._core import InvalidInputError
from .config import PROFILES, PlannerConfig

EXIT_OK, EXIT_NO_PLAN, EXIT_BAD_INPUT = 0, 1, 2


def _demo(args: argparse.Namespace) -> int:
    from .plotting import Panel, comparison_figure

    scenario = report.scenario_by_name(args.scenario)
    plans = report.run_profiles(scenario)
    rows = [report.row(name, plan) for name, plan in plans.items()]
    print(f"Scenario {scenario.name}: {scenario.grid.shape[1]} x {scenario.grid.shape[0]} cells at "
          f"{scenario.resolution} m, start {scenario.start}, goal {scenario.goal}\n")
    print(report.markdown_table(rows))
    figure = comparison_figure(
        [Panel.of(f"Scenario ({scenario.name})", scenario, plans)],
        scenario.resolution, Path(args.out) / f"demo_{scenario.name}.png")
    print(f"\nFigure: {figure}")
    # The truck does not fit the paper's 40 m scenarios; that is a finding, not a failure.
    return EXIT_OK if all(r.ok for r in rows if r.profile != "kinematic") else EXIT_NO_PLAN


def _plan(args: argparse.Namespace) -> int:
    from . import maps
    from .export import summary, write_trajectory

    config = PlannerConfig.from_toml(args.config) if args.config else PlannerConfig()
    if args.profile:
        config = config.replace(profile=args.profile)
    grid_map = maps.load(args.map, resolution=args.resolution, unknown_is_free=args.unknown_free)
    plan = grid_map.plan(args.start, args.goal, config)
    if args.json:
        print(json.dumps(summary(plan)))
    if not plan.ok:
        print(f"bevplan: {plan.status.name}: {plan.message}", file=sys.stderr)
        return EXIT_NO_PLAN
    if args.out:
        write_trajectory(plan, args.out)
    if args.plot:
        from .plotting import map_figure
        map_figure(grid_map, plan, args.plot)
    if not args.json:
        m = plan.metrics
        assert m is not None
        print(f"{plan.status.name}: {len(plan.trajectory or [])} samples, length {m.length:.2f} m, "
              f"min clearance {m.min_clearance:.2f} m, cost {plan.cost:.3f}, "
              f"{1e3 * plan.timings['total']:.1f} ms")
    return EXIT_OK


def _bench(args: argparse.Namespace) -> int:
    from .experiment import run_experiment

    result = run_experiment(n=args.n, size=args.size, seed=args.seed, out=Path(args.out),
                            progress=not args.quiet, drivable=args.drivable)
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
    parser = argparse.ArgumentParser(prog="bevplan", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)

    demo = sub.add_parser("demo", help="compare every profile on a built-in scenario")
    demo.add_argument("--scenario", choices=[*sorted(scenarios.TYPICAL), "haul"], default="a",
                      help="a, b, c: the paper's scenarios (40 m); haul: a 100 m road sized to "
                           "the truck")
    demo.add_argument("--out", default="out", help="folder for the figure (default: out)")
    demo.set_defaults(run=_demo)

    plan = sub.add_parser("plan", help="plan on a map file between map-frame poses")
    plan.add_argument("map", help="ROS .yaml, image (with --resolution), .npy or MovingAI .map")
    plan.add_argument("--start", nargs="+", type=_pose, required=True, metavar="X Y [YAW]")
    plan.add_argument("--goal", nargs="+", type=_pose, required=True, metavar="X Y [YAW]")
    plan.add_argument("--profile", choices=PROFILES)
    plan.add_argument("--config", help="TOML file with PlannerConfig values")
    plan.add_argument("--resolution", type=float, help="m per cell, for images and .npy")
    plan.add_argument("--unknown-free", action="store_true",
                      help="treat unknown cells of a ROS map as free (default: obstacles)")
    plan.add_argument("--out", help="trajectory file, .csv or .json")
    plan.add_argument("--plot", help="PNG figure of the map and the trajectory")
    plan.add_argument("--json", action="store_true", help="print the result as JSON")
    plan.set_defaults(run=_plan)

    bench = sub.add_parser("bench", help="reproduce the paper's experiment (Table 2, Figs. 2-3)")
    bench.add_argument("--n", type=int, default=20, help="seeded scenarios besides a, b, c")
    bench.add_argument("--size", type=int, default=400, help="map size in cells")
    bench.add_argument("--seed", type=int, default=0, help="first seed")
    bench.add_argument("--drivable", type=int, default=5,
                       help="seeded drivable 100 m scenarios besides 'haul'")
    bench.add_argument("--out", default="out/bench", help="folder for tables and figures")
    bench.add_argument("--quiet", action="store_true", help="no progress bar")
    bench.set_defaults(run=_bench)
    return parser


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


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
