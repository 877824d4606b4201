"""The result of one query: what the search found, and what is derived from it (the trajectory
handed to the vehicle and the metrics), made when first read."""

from __future__ import annotations

import dataclasses
import math
import threading
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from ._core import Status
from .config import Profile
from .metrics import PathMetrics
from .trajectory import Trajectory


@dataclasses.dataclass(frozen=True)
class Finished:
    """What the stages after the search made of a result: the trajectory, and how."""

    status: Status
    message: str
    trajectory: Trajectory | None = None
    factor: float | None = None
    source: str = "none"
    attempts: tuple[str, ...] = ()


def _done() -> Finished:
    raise AssertionError("a plan's trajectory is made once")


def _measured(_trajectory: Trajectory) -> PathMetrics | None:
    raise AssertionError("a plan's metrics are measured once")


class Derived:
    """The trajectory and metrics of a successful plan, each made once, on first use, from any
    thread. Work that is never read is never done: a caller after the cells alone pays for the
    search only."""

    def __init__(
        self,
        finish: Callable[[], Finished],
        measure: Callable[[Trajectory], PathMetrics | None],
    ) -> None:
        self._finish, self._measure = finish, measure
        self._lock = threading.Lock()
        self._finished: Finished | None = None
        self._metrics: PathMetrics | None = None

    @classmethod
    def ready(
        cls, finished: Finished, measure: Callable[[Trajectory], PathMetrics | None]
    ) -> Derived:
        derived = cls(lambda: finished, measure)
        derived._finished = finished
        return derived

    def finished(self) -> Finished:
        with self._lock:
            if self._finished is None:
                self._finished = self._finish()
                self._finish = _done  # what it held (the planner and its map) can go
            return self._finished

    def metrics(self) -> PathMetrics | None:
        trajectory = self.finished().trajectory
        if trajectory is None:
            return None
        with self._lock:
            if self._metrics is None:
                self._metrics = self._measure(trajectory)
                self._measure = _measured
            return self._metrics

    def mapped(self, to_frame: Callable[[Trajectory], Trajectory]) -> Derived:
        """The same results with the trajectory carried to another frame; the metrics, which do
        not depend on the frame, are this one's."""

        def finish() -> Finished:
            f = self.finished()
            moved = None if f.trajectory is None else to_frame(f.trajectory)
            return dataclasses.replace(f, trajectory=moved)

        return Derived(finish, lambda _trajectory: self.metrics())


#: What a plan that did not succeed reads: no trajectory, made by nothing.
_NOT_MADE = Finished(Status.NO_PATH, "")


def _nothing() -> Derived:
    return Derived.ready(_NOT_MADE, lambda _trajectory: None)


@dataclasses.dataclass(frozen=True)
class Plan:
    """Result of one query.

    ``cells`` (N x 2 int, row/col) and ``points`` (N x 2 m) are the discrete search path (for
    ``kinematic``: the cells and points of the raw path's samples); ``poses`` the raw kinematic
    path (M x 3, x/y/yaw, empty for the grid profiles); ``trajectory`` the samples handed to the
    vehicle, timed; ``timings`` in seconds with keys ``field``, ``search``, ``smoothing`` and
    ``total``; ``expansions`` the states expanded (for ``astar``, the jump points).
    ``trajectory_source`` says what the trajectory is: "smoothed", "partly smoothed"
    (``kinematic``: stretches that no smoothing verified are kept as the search drove them),
    "raw" (the path itself: for ``kinematic`` after the smoothed trajectory failed
    verification; ``smoothing_attempts`` says why) or "none". ``smoothing_factor`` is the factor
    used (``kinematic``: the smallest any stretch was fitted with; None for the path itself).
    ``raw_path`` is the kinematic path as the search found it (its arcs and straights, with
    directions and curvatures; untimed), None for the grid profiles and without a path.
    On a non-success ``message`` says why and trajectory and metrics are None.

    The grid profiles smooth their path when ``trajectory`` (or anything made from it) is
    first read, within a budget as long as the query's, and record the time in
    ``timings["smoothing"]``; the kinematic profile smooths and verifies within the query's
    budget, since whether a trajectory verifies decides the status. ``metrics`` are measured
    when first read.
    """

    status: Status
    message: str
    profile: Profile
    cells: NDArray[np.int32]
    points: NDArray[np.float64]
    cost: float
    expansions: int
    timings: dict[str, float]
    poses: NDArray[np.float64] = dataclasses.field(default_factory=lambda: np.zeros((0, 3)))
    raw_path: Trajectory | None = None
    derived: Derived = dataclasses.field(default_factory=_nothing, repr=False, compare=False)

    @property
    def ok(self) -> bool:
        return self.status is Status.SUCCESS

    def _finished(self) -> Finished:
        return self.derived.finished() if self.ok else _NOT_MADE

    @property
    def trajectory(self) -> Trajectory | None:
        return self._finished().trajectory

    @property
    def metrics(self) -> PathMetrics | None:
        return self.derived.metrics() if self.ok else None

    @property
    def smoothing_factor(self) -> float | None:
        return self._finished().factor

    @property
    def trajectory_source(self) -> str:
        return self._finished().source

    @property
    def smoothing_attempts(self) -> tuple[str, ...]:
        return self._finished().attempts

    @property
    def execution_time(self) -> float:
        """Seconds the vehicle takes to drive the trajectory under its limits (nan without one)."""
        return self.trajectory.execution_time if self.trajectory is not None else math.nan
