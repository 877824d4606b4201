"""The rolling planner against the loops users write round a one-query planner, on the same
seeded closed-loop runs (bevplan.sim), with and without flickering detections:

- ``rolling``: ``bevplan.RollingPlanner`` (with noise: ``confirm_updates=3``);
- ``scratch``: a new Planner and plan from the truck's state every cycle (each plan from rest);
- ``nav2``: Nav2's pattern: keep the plan while it is valid on the new grid (the footprint along
  the trajectory ahead), replan from the truck's state at most once a second otherwise;
- ``once``: one plan at the start, followed to the end.

Run: ``make bench`` or ``.venv/bin/python benchmarks/closed_loop.py --seeds 10``. Writes a
dated table: arrive rate, true collisions, time to goal, flips, p99 and max cycle time.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

import bevplan
from bevplan import RollingEvent, RollingOptions, RollingStep, VehicleState, sim
from bevplan.trajectory import Trajectory

sys.path.insert(0, str(Path(__file__).parent))
from measuring import write_report


class _FromScratch:
    """A Planner and a plan from the truck's state, every ``period`` seconds or when the
    trajectory ahead is blocked (``check``); between, the last plan is kept."""

    def __init__(self, scenario: sim.SimScenario, period: float, check: bool) -> None:
        self.scenario, self.period, self.check = scenario, period, check
        self.trajectory: Trajectory | None = None
        self.planned_at = -math.inf

    def _plan(self, grid: np.ndarray, state: VehicleState, now: float) -> RollingStep:
        config = self.scenario.config.replace(max_planning_time=0.1)
        t0 = time.perf_counter()
        try:
            plan = bevplan.Planner(grid, config).plan_pose(
                (state.x, state.y, state.yaw), self.scenario.goal
            )
        except bevplan.InvalidInputError as exc:
            return RollingStep(
                RollingEvent.STOPPING, str(exc), self._stop(state, now), time.perf_counter() - t0
            )
        self.planned_at = now
        if not plan.ok or plan.trajectory is None:
            return RollingStep(
                RollingEvent.STOPPING,
                plan.message,
                self._stop(state, now),
                time.perf_counter() - t0,
            )
        assert plan.trajectory.t is not None
        self.trajectory = dataclasses.replace(plan.trajectory, t=plan.trajectory.t + now)
        return RollingStep(
            RollingEvent.REPLANNED, "replanned", self.trajectory, time.perf_counter() - t0
        )

    def _stop(self, state: VehicleState, now: float) -> Trajectory:
        # Nothing to drive: standing where it is (the tracker brakes for it).
        self.trajectory = Trajectory(
            x=np.array([state.x]),
            y=np.array([state.y]),
            yaw=np.array([state.yaw]),
            curvature=np.zeros(1),
            s=np.zeros(1),
            direction=np.array([state.direction], np.int8),
            t=np.array([now]),
            v=np.zeros(1),
            steering=np.array([state.steering]),
        )
        return self.trajectory

    def update(self, grid: np.ndarray, state: VehicleState, now: float) -> RollingStep:
        goal = self.scenario.goal.pose
        if math.hypot(state.x - goal[0], state.y - goal[1]) < 0.5 and state.v < 0.05:
            return RollingStep(RollingEvent.ARRIVED, "at the goal", self.trajectory, 0.0)
        t0 = time.perf_counter()
        due = self.trajectory is None or now - self.planned_at >= self.period
        if not due and self.check and self.trajectory is not None:
            ahead = self.trajectory.poses[self.trajectory.t >= now - 0.1]
            checker = bevplan.Planner(grid, self.scenario.config)
            due = len(ahead) > 1 and bool(checker.trajectory_collides(ahead).any())
        if due:
            return self._plan(grid, state, now)
        return RollingStep(RollingEvent.KEPT, "kept", self.trajectory, time.perf_counter() - t0)


def _loops(scenario: sim.SimScenario, noisy: bool) -> dict[str, Callable[[], object | None]]:
    options = RollingOptions(confirm_updates=3) if noisy else RollingOptions()
    return {
        "rolling": lambda: bevplan.RollingPlanner(scenario.config, scenario.goal, options),
        "scratch": lambda: _FromScratch(scenario, 0.0, False),
        "nav2": lambda: _FromScratch(scenario, 1.0, True),
        "once": lambda: _FromScratch(scenario, math.inf, False),
    }


def measure(seeds: range, noise: int) -> dict[str, list[sim.RunMetrics]]:
    out: dict[str, list[sim.RunMetrics]] = {}
    for seed in seeds:
        scenario = sim.haul(seed)
        for name, make in _loops(scenario, noise > 0).items():
            sensor = sim.Sensor(scenario.config.resolution, flicker=noise, seed=seed)
            loop = make()
            result = sim.run(scenario, sensor=sensor, loop=loop)  # type: ignore[arg-type]
            out.setdefault(name, []).append(result.metrics)
            print(f"seed {seed} noise {noise} {name}: {result.metrics.summary()}", flush=True)
    return out


def rows(results: dict[str, list[sim.RunMetrics]], noise: int) -> list[str]:
    lines = []
    for name, runs in results.items():
        arrived = [m for m in runs if m.arrived]
        times = [m.time_to_goal for m in arrived]
        median = statistics.median(times) if times else math.nan
        collided = sum(m.collisions > 0 for m in runs)
        p99 = 1e3 * max(m.cycle_p99 for m in runs)
        peak = 1e3 * max(m.cycle_max for m in runs)
        lines.append(
            f"| {name} | {noise} | {len(arrived)}/{len(runs)} | {collided} | {median:.1f} | "
            f"{sum(m.flips for m in runs)} | {p99:.1f} | {peak:.1f} |"
        )
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument(
        "--noise", type=int, default=10, help="false detections a cycle, noisy runs"
    )
    parser.add_argument("--out", default="docs/benchmarks/closed-loop.md")
    args = parser.parse_args()
    lines = [
        f"# Closed loop ({time.strftime('%Y-%m-%d')})",
        "",
        f"Written by `benchmarks/closed_loop.py --seeds {args.seeds}` (`make bench`): bevplan "
        f"{bevplan.__version__}, `bevplan.sim` haul roads 0-{args.seeds - 1} (100 m, 1-3 rocks the "
        "prior map lacks, revealed within 45 m), margin 0.3 m, 10 Hz, the simulator's truck and "
        "rear-wheel-feedback tracker; noisy runs add that many flickering false detections a "
        "cycle. "
        "Collisions: runs in which the true body (no margin) touched the truth. Cycle times: the "
        "worst run's p99 and max of the loop's update, as the loop's user calls it.",
        "",
        "| loop | noise | arrived | runs with collisions | time to goal median (s) | flips | "
        "cycle p99 (ms) | cycle max (ms) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for noise in (0, args.noise):
        lines += rows(measure(range(args.seeds), noise), noise)
    write_report(args.out, lines)


if __name__ == "__main__":
    main()
