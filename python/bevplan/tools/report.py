"""The paper's comparison (Table 2): each profile planned on one scenario, measured alike."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence

from .. import scenarios
from .._core import InvalidInputError
from ..config import PROFILES, PlannerConfig
from ..planner import Planner
from ..result import Plan
from ..scenarios import Scenario

DEFAULT_PROFILES = PROFILES


@dataclasses.dataclass(frozen=True)
class Row:
    """One profile's line of the table. The baseline is measured on its raw path (as in the
    paper), every other profile on the smoothed trajectory it hands to the vehicle."""

    profile: str
    ok: bool
    length: float
    min_clearance: float
    max_heading_change_deg: float
    heading_changes: int | None
    max_curvature: float | None
    time_ms: float
    expansions: int | None
    status: str
    footprint_collisions: int | None = None
    min_footprint_clearance: float | None = None
    curvature_limit: float | None = None
    cusps: int | None = None
    note: str = ""


def run_profiles(
    scenario: Scenario,
    profiles: Sequence[str] = DEFAULT_PROFILES,
    base: PlannerConfig | None = None,
) -> dict[str, Plan | InvalidInputError]:
    """Plan the scenario's query with each profile. A query a profile refuses (for
    ``kinematic``: the truck's body does not fit at the start or goal) is kept as its error."""
    base = base or PlannerConfig(resolution=scenario.resolution)
    plans: dict[str, Plan | InvalidInputError] = {}
    for profile in profiles:
        planner = Planner(scenario.grid, base.replace(profile=profile))
        try:
            if profile == "kinematic":
                plans[profile] = planner.plan(scenario.start_pose, scenario.goal_pose)
            else:
                plans[profile] = planner.plan(scenario.start, scenario.goal)
        except InvalidInputError as exc:
            plans[profile] = exc
    return plans


def row(profile: str, plan: Plan | InvalidInputError) -> Row:
    nan = float("nan")
    if isinstance(plan, InvalidInputError):
        return Row(profile, False, nan, nan, nan, None, None, nan, None, "REFUSED", note=str(plan))
    time_ms = 1e3 * plan.timings["total"]
    if not plan.ok or plan.metrics is None:
        return Row(
            profile,
            False,
            nan,
            nan,
            nan,
            None,
            None,
            time_ms,
            plan.expansions,
            plan.status.name,
            note=plan.message,
        )
    m = plan.metrics
    raw = profile == "astar"
    return Row(
        profile=profile,
        ok=True,
        length=m.path_length if raw else m.length,
        min_clearance=m.path_min_clearance if raw else m.min_clearance,
        max_heading_change_deg=m.max_heading_change_deg,
        heading_changes=m.heading_changes,
        max_curvature=None if raw else m.max_curvature,
        time_ms=time_ms,
        expansions=plan.expansions,
        status=plan.status.name,
        footprint_collisions=m.footprint_collisions,
        min_footprint_clearance=m.min_footprint_clearance,
        curvature_limit=m.curvature_limit,
        cusps=m.cusps,
        note=f"trajectory: {plan.trajectory_source}",
    )


def markdown_table(rows: Sequence[Row]) -> str:
    """Table 2 as Markdown: indicators down, profiles across."""

    def fmt(value: float | int | None, digits: int) -> str:
        if value is None or (isinstance(value, float) and math.isnan(value)):
            return "n/a"
        return f"{value:.{digits}f}" if isinstance(value, float) else str(value)

    indicators: list[tuple[str, Callable[[Row], str]]] = [
        ("Path length (m)", lambda r: fmt(r.length, 2)),
        ("Minimum clearance (m)", lambda r: fmt(r.min_clearance, 2)),
        ("Max heading change per step (deg)", lambda r: fmt(r.max_heading_change_deg, 1)),
        ("Heading / steering changes (count)", lambda r: fmt(r.heading_changes, 0)),
        ("Max curvature (1/m)", lambda r: fmt(r.max_curvature, 3)),
        ("Truck: footprint collisions (samples)", lambda r: fmt(r.footprint_collisions, 0)),
        ("Truck: min body clearance (m)", lambda r: fmt(r.min_footprint_clearance, 2)),
        ("Truck: curvature limit 1/R (1/m)", lambda r: fmt(r.curvature_limit, 3)),
        ("Cusps", lambda r: fmt(r.cusps, 0)),
        ("Planning time (ms)", lambda r: fmt(r.time_ms, 1)),
        ("Expansions", lambda r: fmt(r.expansions, 0)),
        ("Status", lambda r: r.status),
    ]
    head = "| Indicator | " + " | ".join(r.profile for r in rows) + " |"
    rule = "|---|" + "---|" * len(rows)
    lines = [head, rule]
    for name, cell in indicators:
        lines.append(f"| {name} | " + " | ".join(cell(r) for r in rows) + " |")
    for r in rows:
        if not r.ok and r.note:
            lines.append(f"\n{r.profile}: {r.status}: {r.note}")
    return "\n".join(lines)


def scenario_by_name(name: str, size: int | None = None) -> Scenario:
    """``a``, ``b``, ``c`` (the paper's typical scenarios, 40 m) or ``haul`` (the built-in
    drivable scenario sized to the truck, 100 m)."""
    if name == "haul":
        return scenarios.drivable(scenarios.HAUL_SEED, size=size or 1000, name="haul")
    return scenarios.typical(name, size=size or 400)
