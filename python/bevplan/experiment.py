"""``bevplan bench``: the paper's experiment on the typical scenarios and N seeded ones."""

from __future__ import annotations

import csv
import dataclasses
import math
import statistics
from pathlib import Path

from tqdm import tqdm

from . import report, scenarios
from .config import PROFILES
from .plotting import Panel, comparison_figure, field_figure

FIELDS = ("length", "min_clearance", "max_heading_change_deg", "heading_changes", "time_ms",
          "expansions")
HEADINGS = ("length (m)", "min clearance (m)", "max heading change (deg)", "heading changes",
            "time (ms)", "expansions")


@dataclasses.dataclass(frozen=True)
class ExperimentResult:
    markdown: str
    files: list[Path]
    all_ok: bool


def _mean_sd(values: list[float]) -> str:
    values = [v for v in values if math.isfinite(v)]
    if not values:
        return "n/a"
    sd = statistics.stdev(values) if len(values) > 1 else 0.0
    return f"{statistics.fmean(values):.2f} ± {sd:.2f}"


def run_experiment(n: int = 20, size: int = 400, seed: int = 0, out: Path = Path("out/bench"),
                   progress: bool = True) -> ExperimentResult:
    """Plan every scenario with every profile; write Table 2 (Markdown, CSV) and Figs. 2-3."""
    cases = [scenarios.typical(name, size=size) for name in sorted(scenarios.TYPICAL)]
    cases += [scenarios.generate(seed + i, size=size) for i in range(n)]
    out.mkdir(parents=True, exist_ok=True)

    results: list[tuple[scenarios.Scenario, dict[str, report.Row], dict]] = []
    for scenario in tqdm(cases, desc="scenarios", unit="scenario", disable=not progress):
        plans = report.run_profiles(scenario, PROFILES)
        rows = {name: report.row(name, plan) for name, plan in plans.items()}
        results.append((scenario, rows, plans))

    csv_path = out / "table2.csv"
    with csv_path.open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["scenario", "profile", "status", *FIELDS])
        for scenario, rows, _ in results:
            for name, row in rows.items():
                writer.writerow([scenario.name, name, row.status,
                                 *(getattr(row, f) for f in FIELDS)])

    lines = ["| scenario | profile | " + " | ".join(HEADINGS) + " |",
             "|---|---|" + "---|" * len(HEADINGS)]
    for scenario, rows, _ in results:
        for name, row in rows.items():
            cells = [f"{getattr(row, f):.2f}" if isinstance(getattr(row, f), float)
                     else str(getattr(row, f)) for f in FIELDS]
            lines.append(f"| {scenario.name} | {name} | " + " | ".join(cells) + " |")
    for name in PROFILES:
        cells = [_mean_sd([float(rows[name].__getattribute__(f)) for _, rows, _ in results])
                 for f in FIELDS]
        lines.append(f"| **mean ± sd** | {name} | " + " | ".join(cells) + " |")
    solved = {name: sum(rows[name].ok for _, rows, _ in results) for name in PROFILES}
    lines.append("")
    lines.append(f"{len(results)} scenarios ({size} x {size} cells at "
                 f"{results[0][0].resolution} m): solved " +
                 ", ".join(f"{name} {count}/{len(results)}" for name, count in solved.items()) +
                 ". The baseline is measured on its raw path, the other profiles on their "
                 "smoothed trajectories.")
    markdown = "\n".join(lines)
    md_path = out / "table2.md"
    md_path.write_text(markdown + "\n")

    typical = [(s, plans) for s, _, plans in results[:len(scenarios.TYPICAL)]]
    panels = [Panel.of(f"Scenario ({s.name})", s, plans) for s, plans in typical]
    resolution = typical[0][0].resolution
    fig2 = field_figure(panels[0], resolution, out / "fig2_potential_field.png")
    fig3 = comparison_figure(panels, resolution, out / "fig3_paths.png")
    return ExperimentResult(markdown=markdown, files=[md_path, csv_path, fig2, fig3],
                            all_ok=all(solved[name] == len(results) for name in PROFILES))
