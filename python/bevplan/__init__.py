"""bevplan: safe, smooth paths for mining trucks on BEV occupancy grids.

>>> import numpy as np, bevplan
>>> grid = np.zeros((50, 80), dtype=bool); grid[:35, 40] = True
>>> result = bevplan.plan(grid, (5, 5), (5, 75))
>>> result.status
<Status.SUCCESS: 0>

The package is in layers, each importing only those below it: the C++ core (``_core``) and
input checks (``_checks``, ``angles``); the core types (``config``, ``goal``, ``trajectory``,
``metrics``, ``result``); ``processing`` (smoothing, speed profile, the pipeline after a
search); the ``planner`` facade and the ``rolling`` planner of the loop; ``maps``; ``io``
(ROS 2 bags); ``scenarios``; ``sim`` (the closed-loop simulator); and ``tools`` (command line,
report, figures, export). ``io``, ``maps``, ``scenarios``, ``sim`` and ``tools`` load on first
use, so that planning alone never loads Pillow, matplotlib, tqdm or rosbags.
"""

from __future__ import annotations

import importlib
from types import ModuleType
from typing import TYPE_CHECKING

from . import metrics
from ._core import (
    InvalidArrayError,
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
from .planner import Planner, plan
from .result import Plan
from .rolling import RollingEvent, RollingOptions, RollingPlanner, RollingStep, Route, VehicleState
from .trajectory import Trajectory

if TYPE_CHECKING:
    from . import io, maps, scenarios, sim, tools  # noqa: F401  (loaded by __getattr__)

#: Subpackages loaded when first read (``bevplan.maps``), not by ``import bevplan``.
_LAZY = ("io", "maps", "scenarios", "sim", "tools")


def __getattr__(name: str) -> ModuleType:
    if name in _LAZY:
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'bevplan' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*globals(), *_LAZY])


__all__ = [
    "BodyRectangle",
    "Goal",
    "InvalidArrayError",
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
    "RollingEvent",
    "RollingOptions",
    "RollingPlanner",
    "RollingStep",
    "Route",
    "Status",
    "Trajectory",
    "VehicleConfig",
    "VehicleState",
    "__version__",
    "maps",
    "metrics",
    "plan",
    "scenarios",
]
