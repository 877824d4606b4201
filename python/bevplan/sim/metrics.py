"""The score of a closed-loop run, in the spirit of nuPlan's: did it arrive, how soon, did the
true body ever touch the truth, how close it came, and how the loop and the ride behaved."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np


@dataclasses.dataclass(frozen=True)
class RunMetrics:
    scenario: str
    seed: int
    arrived: bool
    time_to_goal: float  # s (nan when it did not arrive)
    collisions: int  # physics steps in which the true body touched the truth
    min_clearance: float  # m, true body (no margin) to the truth
    replans: int  # REPLANNED events after the first plan
    improvements: int  # of them, plans adopted for being sooner (a switch of alternative)
    flips: int  # improvements that undo the one before (A -> B -> A)
    stopping_cycles: int
    cycle_p50: float  # s, update() wall time
    cycle_p99: float
    cycle_max: float
    time_stopped: float  # s at rest before arriving
    tracking_error_max: float  # m lateral
    tracking_error_mean: float
    lateral_acceleration_max: float  # m/s²
    jerk_max: float  # m/s³

    def row(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    def summary(self) -> str:
        ok = "arrived" if self.arrived else "DID NOT ARRIVE"
        return (
            f"{self.scenario}: {ok} in {self.time_to_goal:.1f} s, {self.collisions} collisions, "
            f"min clearance {self.min_clearance:.2f} m, {self.replans} replans "
            f"({self.improvements} improvements, {self.flips} flips), cycle p50 "
            f"{1e3 * self.cycle_p50:.1f} / p99 {1e3 * self.cycle_p99:.1f} / max "
            f"{1e3 * self.cycle_max:.1f} ms, stopped {self.time_stopped:.1f} s, tracking "
            f"error max {self.tracking_error_max:.2f} m, lateral acceleration max "
            f"{self.lateral_acceleration_max:.2f} m/s², jerk max {self.jerk_max:.2f} m/s³"
        )


def percentile(values: list[float], q: float) -> float:
    return float(np.percentile(values, q)) if values else float("nan")
