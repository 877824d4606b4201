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
from .config import BodyRectangle, KinematicConfig, PlannerConfig, Profile, VehicleConfig
from .goal import Goal
from .metrics import PathMetrics
from .plan import Plan
from .planner import Planner, plan
from .trajectory import Trajectory

__all__ = [
    "BodyRectangle",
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
    "Profile",
    "Status",
    "Trajectory",
    "VehicleConfig",
    "__version__",
    "maps",
    "metrics",
    "plan",
    "scenarios",
]
