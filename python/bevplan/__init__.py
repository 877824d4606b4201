"""bevplan: safe, smooth paths for mining trucks on BEV occupancy grids.

>>> import numpy as np, bevplan
>>> grid = np.zeros((50, 80), dtype=bool); grid[:35, 40] = True
>>> result = bevplan.plan(grid, (5, 5), (5, 75))
>>> result.status
<Status.SUCCESS: 0>
"""

from . import maps, metrics, scenarios
from ._core import (
    InvalidConfigError,
    InvalidInputError,
    InvalidMapError,
    OccupiedError,
    OutOfBoundsError,
    Status,
    __version__,
)
from .config import KinematicConfig, PlannerConfig, VehicleConfig
from .goal import Goal
from .metrics import PathMetrics
from .planner import Plan, Planner, plan
from .trajectory import Trajectory

__all__ = [
    "Goal",
    "InvalidConfigError",
    "InvalidInputError",
    "InvalidMapError",
    "KinematicConfig",
    "OccupiedError",
    "OutOfBoundsError",
    "PathMetrics",
    "Plan",
    "Planner",
    "PlannerConfig",
    "Status",
    "Trajectory",
    "VehicleConfig",
    "__version__",
    "maps",
    "metrics",
    "plan",
    "scenarios",
]
