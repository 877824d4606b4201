"""Writing a plan out: trajectory CSV or JSON with the metrics, and a JSON summary for scripts."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..result import Plan
from ..trajectory import Trajectory

COLUMNS = ("x", "y", "yaw", "curvature", "s", "direction", "t", "v", "steering")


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
        data["trajectory"] = {c: column(plan.trajectory, c).tolist() for c in COLUMNS}
    return data


def write_trajectory(plan: Plan, path: str | Path) -> Path:
    """``.json``: the summary with the trajectory columns; ``.csv``: one row per sample
    (x, y, yaw, curvature, s, direction, t, v, steering) after ``# key: value`` lines with the
    metrics."""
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
        columns = [column(plan.trajectory, c) for c in COLUMNS]
        for row in zip(*columns):
            writer.writerow(
                [
                    str(int(v)) if name == "direction" else f"{v:.6f}"
                    for name, v in zip(COLUMNS, row)
                ]
            )
    return path


def column(trajectory: Trajectory, name: str) -> NDArray[np.float64]:
    """One column of the trajectory (nan where it is not timed)."""
    value = getattr(trajectory, name)
    return (
        np.full(len(trajectory), np.nan) if value is None else np.asarray(value, dtype=np.float64)
    )
