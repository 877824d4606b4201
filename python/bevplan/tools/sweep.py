"""Closed-loop runs over many seeds (``bevplan sweep``): on this machine's cores through a
process pool, or as Ray tasks on a cluster (``pip install bevplan[cluster]``); one CSV row a
run and a summary. A failed run keeps its seed, to be re-run alone with ``bevplan sim``."""

from __future__ import annotations

import concurrent.futures
import csv
import dataclasses
import math
import os
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

from .._core import InvalidInputError
from ..rolling import RollingOptions
from ..sim import Sensor, haul, pocket, run
from ..sim.metrics import RunMetrics

SCENARIOS = ("haul", "pocket")


@dataclasses.dataclass(frozen=True)
class Job:
    scenario: str
    seed: int
    noise: int


def run_job(job: Job) -> dict[str, Any]:
    """One run's metrics as a row; an exception in the run is a row that says so."""
    try:
        scenario = haul(job.seed) if job.scenario == "haul" else pocket(job.seed)
        options = RollingOptions(confirm_updates=3) if job.noise else RollingOptions()
        sensor = Sensor(scenario.config.resolution, flicker=job.noise, seed=job.seed)
        return {**run(scenario, options, sensor).metrics.row(), "noise": job.noise, "error": ""}
    except Exception as exc:  # a sweep reports every run, the broken ones too
        return {
            "scenario": f"{job.scenario}{job.seed}",
            "seed": job.seed,
            "noise": job.noise,
            "arrived": False,
            "error": f"{type(exc).__name__}: {exc}",
        }


def parse_seeds(text: str) -> list[int]:
    """'1-200', '5', or '1,4,9-12' as seeds."""
    seeds: list[int] = []
    try:
        for part in text.split(","):
            lo, _, hi = part.partition("-")
            first, last = int(lo), int(hi or lo)
            if first < 0 or last < first or last - first > 10**6:
                raise ValueError
            seeds.extend(range(first, last + 1))
    except ValueError:
        raise InvalidInputError(f"seeds must be like 1-200 or 1,4,9-12, got {text!r}") from None
    return seeds


def _pool(jobs: Sequence[Job], workers: int) -> Iterable[dict[str, Any]]:
    with concurrent.futures.ProcessPoolExecutor(max_workers=workers) as pool:
        futures = [pool.submit(run_job, job) for job in jobs]
        for future in concurrent.futures.as_completed(futures):
            yield future.result()


def _ray(jobs: Sequence[Job], address: str | None) -> Iterable[dict[str, Any]]:
    try:
        import ray
    except ImportError:
        raise InvalidInputError("--ray needs Ray: pip install 'bevplan[cluster]'") from None
    ray.init(
        address=address or None,
        ignore_reinit_error=True,
        include_dashboard=False,
        log_to_driver=False,
    )
    remote = ray.remote(run_job)
    pending = [remote.remote(job) for job in jobs]
    while pending:
        done, pending = ray.wait(pending, num_returns=1)
        yield ray.get(done[0])


def sweep(
    scenario: str,
    seeds: Sequence[int],
    noise: int = 0,
    workers: int | None = None,
    ray_address: str | bool | None = False,
    progress: bool = True,
) -> list[dict[str, Any]]:
    """Every seed's run, in seed order. ``ray_address``: False for the process pool, None or
    "" for a local Ray, else a cluster's address ("ray://head:10001", "auto")."""
    if scenario not in SCENARIOS:
        raise InvalidInputError(f"scenario must be one of {', '.join(SCENARIOS)}")
    jobs = [Job(scenario, s, noise) for s in seeds]
    source: Iterable[dict[str, Any]] = (
        _pool(jobs, workers or os.cpu_count() or 1)
        if ray_address is False
        else _ray(jobs, ray_address if isinstance(ray_address, str) and ray_address else None)
    )
    rows = list(tqdm(source, total=len(jobs), disable=not progress, desc=f"{scenario} runs"))
    return sorted(rows, key=lambda row: int(row["seed"]))


def write_table(rows: Sequence[dict[str, Any]], path: str | Path) -> Path:
    fields = [f.name for f in dataclasses.fields(RunMetrics)] + ["noise", "error"]
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        writer.writeheader()
        writer.writerows(rows)
    return Path(path)


def summary(rows: Sequence[dict[str, Any]]) -> str:
    """Arrive rate, collisions with their seeds, cycle-time percentiles, flips."""

    def values(key: str, keep: Callable[[dict[str, Any]], bool] = lambda _r: True) -> list[float]:
        return [
            float(r[key]) for r in rows if key in r and keep(r) and not math.isnan(float(r[key]))
        ]

    arrived = [r for r in rows if r.get("arrived")]
    collided = [int(r["seed"]) for r in rows if int(r.get("collisions", 0) or 0) > 0]
    failed = [int(r["seed"]) for r in rows if not r.get("arrived")]
    p99, peak = values("cycle_p99"), values("cycle_max")
    share = 100 * len(arrived) / max(1, len(rows))
    p99_median = 1e3 * float(np.median(p99)) if p99 else math.nan
    to_goal = float(np.median(values("time_to_goal"))) if arrived else math.nan
    lines = [
        f"runs {len(rows)}: arrived {len(arrived)} ({share:.1f} %)",
        f"collisions: {len(collided)} runs" + (f" (seeds {collided[:20]})" if collided else ""),
        f"did not arrive: {failed[:20]}" if failed else "did not arrive: none",
        f"cycle p99 median {p99_median:.1f} ms, worst p99 {1e3 * max(p99, default=math.nan):.1f}"
        f" ms, max {1e3 * max(peak, default=math.nan):.1f} ms",
        f"time to goal median {to_goal:.1f} s, flips {int(sum(values('flips')))}, replans "
        f"{int(sum(values('replans')))}",
    ]
    errors = [r for r in rows if r.get("error")]
    if errors:
        lines.append(f"errors: {len(errors)} (seed {errors[0]['seed']}: {errors[0]['error']})")
    return "\n".join(lines)
