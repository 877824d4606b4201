"""A closed-loop simulator for the rolling planner: a truck model, a path tracker, a sensor,
scenarios and the metrics of a run. ``bevplan sim`` runs one and draws it."""

from .closed_loop import RunResult, run
from .metrics import RunMetrics
from .scenario import SimScenario, haul, pocket
from .sensor import Sensor
from .tracker import PurePursuit, RearWheelFeedback
from .truck import TruckModel

__all__ = [
    "PurePursuit",
    "RearWheelFeedback",
    "RunMetrics",
    "RunResult",
    "Sensor",
    "SimScenario",
    "TruckModel",
    "haul",
    "pocket",
    "run",
]
