"""Command line: ``bevplan demo`` plans the built-in scenario with each profile."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Sequence

from . import report, scenarios
from ._core import InvalidInputError


def _demo(args: argparse.Namespace) -> int:
    scenario = scenarios.typical(args.scenario)
    plans = report.run_profiles(scenario)
    rows = [report.row(name, plan) for name, plan in plans.items()]
    print(f"Scenario {scenario.name}: {scenario.grid.shape[1]} x {scenario.grid.shape[0]} cells at "
          f"{scenario.resolution} m, start {scenario.start}, goal {scenario.goal}\n")
    print(report.markdown_table(rows))
    from .planner import Planner
    from .plotting import comparison_figure

    potential = Planner(scenario.grid).potential
    figure = comparison_figure(
        [(f"Scenario ({scenario.name})", scenario.grid, potential, plans, scenario.start,
          scenario.goal)],
        scenario.resolution, Path(args.out) / f"demo_{scenario.name}.png")
    print(f"\nFigure: {figure}")
    return 0 if all(r.ok for r in rows) else 1


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="bevplan", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    demo = sub.add_parser("demo", help="compare astar and paper on a built-in scenario")
    demo.add_argument("--scenario", choices=sorted(scenarios.TYPICAL), default="a")
    demo.add_argument("--out", default="out", help="folder for the figure (default: out)")
    demo.set_defaults(run=_demo)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.run(args))
    except InvalidInputError as exc:
        print(f"bevplan: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
