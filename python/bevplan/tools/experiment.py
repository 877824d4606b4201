"""``bevplan bench``: the paper's experiment on its typical scenarios and N seeded ones, and the
same comparison on drivable scenarios sized to the truck."""

from __future__ import annotations

import csv
import dataclasses
import math
import statistics
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from tqdm import tqdm

from .. import scenarios
from ..config import PROFILES
from . import report
from .plotting import Panel, comparison_figure, field_figure

FIELDS = (
    "length",
    "min_clearance",
    "max_heading_change_deg",
    "heading_changes",
    "footprint_collisions",
    "min_footprint_clearance",
    "time_ms",
    "expansions",
)
HEADINGS = (
    "length (m)",
    "min clearance (m)",
    "max heading change (deg)",
    "heading changes",
    "truck collisions (samples)",
    "truck clearance (m)",
    "time (ms)",
    "expansions",
)


@dataclasses.dataclass(frozen=True)
class ExperimentResult:
    markdown: str
    files: list[Path]
    all_ok: bool


@dataclasses.dataclass(frozen=True)
class Case:
    scenario: scenarios.Scenario
    rows: dict[str, report.Row]
    plans: dict[str, Any]


def _number(value: object) -> float:
    return float(value) if isinstance(value, (int, float)) else math.nan


def _mean_sd(values: list[float]) -> str:
    values = [v for v in values if math.isfinite(v)]
    if not values:
        return "n/a"
    sd = statistics.stdev(values) if len(values) > 1 else 0.0
    return f"{statistics.fmean(values):.2f} ± {sd:.2f}"


def _cell(value: object) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "n/a"
    return f"{value:.2f}" if isinstance(value, float) else str(value)


def _run(cases: Sequence[scenarios.Scenario], progress: bool, label: str) -> list[Case]:
    out = []
    for scenario in tqdm(cases, desc=label, unit="scenario", disable=not progress):
        plans = report.run_profiles(scenario, PROFILES)
        out.append(Case(scenario, {n: report.row(n, p) for n, p in plans.items()}, plans))
    return out


def _section(title: str, cases: list[Case]) -> list[str]:
    lines = [
        f"### {title}",
        "",
        "| scenario | profile | status | " + " | ".join(HEADINGS) + " |",
        "|---|---|---|" + "---|" * len(HEADINGS),
    ]
    for case in cases:
        for name, row in case.rows.items():
            lines.append(
                f"| {case.scenario.name} | {name} | {row.status} | "
                + " | ".join(_cell(getattr(row, f)) for f in FIELDS)
                + " |"
            )
    for name in PROFILES:
        cells = [
            _mean_sd([_number(getattr(c.rows[name], f)) for c in cases if c.rows[name].ok])
            for f in FIELDS
        ]
        lines.append(f"| **mean ± sd** | {name} | | " + " | ".join(cells) + " |")
    solved = {name: sum(c.rows[name].ok for c in cases) for name in PROFILES}
    s = cases[0].scenario
    lines += [
        "",
        f"{len(cases)} scenarios of {s.grid.shape[1]} x {s.grid.shape[0]} cells at "
        f"{s.resolution} m; solved: "
        + ", ".join(f"{n} {k}/{len(cases)}" for n, k in solved.items())
        + ".",
        "",
    ]
    return lines


def _write_csv(path: Path, groups: dict[str, list[Case]]) -> None:
    with path.open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["group", "scenario", "profile", "status", *FIELDS])
        for group, cases in groups.items():
            for case in cases:
                for name, row in case.rows.items():
                    writer.writerow(
                        [
                            group,
                            case.scenario.name,
                            name,
                            row.status,
                            *(getattr(row, f) for f in FIELDS),
                        ]
                    )


def run_experiment(
    n: int = 20,
    size: int = 400,
    seed: int = 0,
    out: Path = Path("out/bench"),
    progress: bool = True,
    drivable: int = 5,
) -> ExperimentResult:
    """Plan every scenario with every profile; write Table 2 (Markdown, CSV) and Figs. 2-4."""
    out.mkdir(parents=True, exist_ok=True)
    paper_cases = _run(
        [scenarios.typical(name, size=size) for name in sorted(scenarios.TYPICAL)]
        + [scenarios.generate(seed + i, size=size) for i in range(n)],
        progress,
        "paper scenarios",
    )
    drive_cases = _run(
        [report.scenario_by_name("haul")] + [scenarios.drivable(seed + i) for i in range(drivable)],
        progress,
        "drivable scenarios",
    )

    lines = ["## Table 2, reproduced", ""]
    lines += _section(
        "The paper's setting: 40 m haul-road scenarios (a, b, c and seeded)", paper_cases
    )
    lines += _section("Drivable scenarios sized to the truck (100 m)", drive_cases)
    lines += [
        "The baseline is measured on its raw path, the other profiles on their smoothed "
        "trajectories. 'truck collisions' counts trajectory samples where the default "
        "truck's footprint (grown by 0.1 m) would cover rock or leave the map. The truck "
        "does not fit the paper's 40 m scenarios, so the kinematic profile refuses them "
        "(REFUSED: its body leaves the map at the start)."
    ]
    markdown = "\n".join(lines)
    md_path = out / "table2.md"
    md_path.write_text(markdown + "\n")
    csv_path = out / "table2.csv"
    _write_csv(csv_path, {"paper": paper_cases, "drivable": drive_cases})

    resolution = paper_cases[0].scenario.resolution
    panels = [
        Panel.of(f"Scenario ({c.scenario.name})", c.scenario, c.plans)
        for c in paper_cases[: len(scenarios.TYPICAL)]
    ]
    fig2 = field_figure(panels[0], resolution, out / "fig2_potential_field.png")
    fig3 = comparison_figure(panels, resolution, out / "fig3_paths.png")
    drive_panels = [
        Panel.of(f"Drivable ({c.scenario.name})", c.scenario, c.plans) for c in drive_cases[:2]
    ]
    fig4 = comparison_figure(
        drive_panels, drive_cases[0].scenario.resolution, out / "fig4_drivable.png"
    )
    all_ok = all(c.rows[p].ok for c in paper_cases for p in ("astar", "paper")) and all(
        row.ok for c in drive_cases for row in c.rows.values()
    )
    return ExperimentResult(
        markdown=markdown, files=[md_path, csv_path, fig2, fig3, fig4], all_ok=all_ok
    )
