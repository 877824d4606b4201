"""The Python face of the planner: numpy in, a :class:`Plan` with trajectory and metrics out."""

from __future__ import annotations

import dataclasses
import time
from typing import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from ._core import InvalidInputError, InvalidMapError, OutOfBoundsError, Status
from .config import PlannerConfig
from .metrics import PathMetrics, evaluate
from .smoothing import smooth_in_free_space
from .trajectory import Trajectory

_INT32_MAX = 2**31 - 1


@dataclasses.dataclass(frozen=True)
class Plan:
    """Result of one query.

    ``cells`` (N x 2 int, row/col) and ``points`` (N x 2 m, x = col * r, y = row * r) are the
    discrete search path; ``trajectory`` the smoothed samples; ``timings`` in seconds with keys
    ``field``, ``search``, ``smoothing`` and ``total``. On a non-success ``message`` says why and
    the path fields are empty (trajectory and metrics None).
    """

    status: Status
    message: str
    profile: str
    cells: NDArray[np.int32]
    points: NDArray[np.float64]
    cost: float
    expansions: int
    timings: dict[str, float]
    trajectory: Trajectory | None
    smoothing_factor: float | None
    metrics: PathMetrics | None

    @property
    def ok(self) -> bool:
        return self.status is Status.SUCCESS


def as_grid(grid: ArrayLike) -> NDArray[np.uint8]:
    """The occupancy grid as the core wants it: 2-D, bool or uint8, rows contiguous. A grid
    already in that layout is used as it is; a strided one is copied once."""
    array = np.asarray(grid)
    if array.ndim != 2:
        raise InvalidMapError(f"grid must be a 2-D array, got {array.ndim} dimensions")
    if array.dtype not in (np.bool_, np.uint8):
        raise InvalidMapError(f"grid must have dtype bool or uint8, got {array.dtype}")
    if array.size == 0:
        raise InvalidMapError(f"grid is empty: shape {array.shape}")
    if array.strides[1] != 1 or array.strides[0] < array.shape[1]:
        array = np.ascontiguousarray(array)
    return array


def as_cell(value: Sequence[int] | NDArray[np.integer], name: str) -> tuple[int, int]:
    """A (row, col) pair of integers."""
    try:
        row, col = value
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be a (row, col) pair, got {value!r}") from None
    cell = []
    for v in (row, col):
        if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)):
            raise InvalidInputError(f"{name} must be two integers (row, col), got {value!r}")
        if abs(int(v)) > _INT32_MAX:
            raise OutOfBoundsError(f"{name} ({int(row)}, {int(col)}) is outside the map")
        cell.append(int(v))
    return cell[0], cell[1]


class Planner:
    """A map with its safety field, answering many queries (the field is built once).

    Parameters
    ----------
    grid : 2-D bool or uint8 array, nonzero = obstacle; viewed without copying when rows are
        contiguous, and kept alive by the planner.
    config : PlannerConfig, or None for the defaults.
    """

    def __init__(self, grid: ArrayLike, config: PlannerConfig | None = None) -> None:
        self.config = config if config is not None else PlannerConfig()
        if not isinstance(self.config, PlannerConfig):
            raise InvalidInputError(f"config must be a PlannerConfig, got {type(config).__name__}")
        self.grid = as_grid(grid)
        self._occupancy = self.grid.view(np.uint8)
        self._core = _core.Planner(self.grid, self.config.resolution, self.config.to_core())

    @property
    def distance(self) -> NDArray[np.float32]:
        """Distance (cells) from every cell to the nearest obstacle; +inf on a map without any."""
        return self._core.distance

    @property
    def potential(self) -> NDArray[np.float32]:
        """The safety potential alpha / (d * r + eps) per cell."""
        return self._core.potential

    @property
    def field_time(self) -> float:
        return self._core.field_time

    def plan(self, start: Sequence[int], goal: Sequence[int]) -> Plan:
        """Plan from ``start`` to ``goal``, each (row, col)."""
        t0 = time.perf_counter()
        raw = self._core.plan(as_cell(start, "start"), as_cell(goal, "goal"))
        timings = {"field": raw.field_time, "search": raw.search_time, "smoothing": 0.0}
        trajectory: Trajectory | None = None
        factor: float | None = None
        metrics: PathMetrics | None = None
        if raw.status is Status.SUCCESS:
            t1 = time.perf_counter()
            trajectory, factor = smooth_in_free_space(
                raw.points, self._occupancy, self.config.resolution, self.config.smoothing,
                self.config.sample_spacing)
            timings["smoothing"] = time.perf_counter() - t1
            metrics = evaluate(raw.cells, raw.points, trajectory, self.distance,
                               self.config.resolution)
        timings["total"] = time.perf_counter() - t0 + raw.field_time
        return Plan(status=raw.status, message=raw.message, profile=self.config.profile,
                    cells=np.asarray(raw.cells, dtype=np.int32).reshape(-1, 2),
                    points=np.asarray(raw.points, dtype=np.float64).reshape(-1, 2),
                    cost=float(raw.cost), expansions=int(raw.expansions), timings=timings,
                    trajectory=trajectory, smoothing_factor=factor, metrics=metrics)


def plan(grid: ArrayLike, start: Sequence[int], goal: Sequence[int],
         config: PlannerConfig | None = None) -> Plan:
    """Plan once on ``grid`` from ``start`` to ``goal`` (row, col). See :class:`Planner`."""
    return Planner(grid, config).plan(start, goal)
