"""Writing a plan out: trajectory CSV or JSON with the metrics, and a JSON summary for scripts."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Any

from .planner import Plan

COLUMNS = ("x", "y", "yaw", "curvature", "s", "direction")


def _clean(value: Any) -> Any:
    """JSON has no inf or NaN: write them as null."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def summary(plan: Plan) -> dict[str, Any]:
    """Status, cost, timings and metrics as plain JSON-ready values."""
    return {
        "status": plan.status.name,
        "message": plan.message,
        "profile": plan.profile,
        "cost": _clean(plan.cost),
        "expansions": plan.expansions,
        "smoothing_factor": plan.smoothing_factor,
        "timings_s": {k: _clean(v) for k, v in plan.timings.items()},
        "metrics": (
            {k: _clean(v) for k, v in plan.metrics.to_dict().items()} if plan.metrics else None
        ),
    }


def to_json(plan: Plan, include_trajectory: bool = True) -> dict[str, Any]:
    data = summary(plan)
    if include_trajectory and plan.trajectory is not None:
        data["trajectory"] = {c: getattr(plan.trajectory, c).tolist() for c in COLUMNS}
    return data


def write_trajectory(plan: Plan, path: str | Path) -> Path:
    """``.json``: the summary with the trajectory columns; ``.csv``: one row per sample
    (x, y, yaw, curvature, s, direction) after ``# key: value`` lines with the metrics."""
    path = Path(path)
    if plan.trajectory is None:
        raise ValueError("the plan has no trajectory to write")
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix.lower() == ".json":
        path.write_text(json.dumps(to_json(plan), indent=1))
        return path
    with path.open("w", newline="") as handle:
        for key, value in summary(plan)["metrics"].items():
            handle.write(f"# {key}: {value}\n")
        writer = csv.writer(handle)
        writer.writerow(COLUMNS)
        for row in plan.trajectory.as_array():
            writer.writerow([f"{v:.6f}" for v in row[:5]] + [str(int(row[5]))])
    return path
