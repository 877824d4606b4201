"""Seeded scenarios: haul roads in the paper's setting (:mod:`.haul_roads`), loading areas
where the truck spots beside a shovel or at a dump edge (:mod:`.loading_area`), and open walled
yards for a car (:mod:`.walled_yards`)."""

from .haul_roads import HAUL_SEED, TYPICAL, RoadStyle, Scenario, drivable, generate, typical
from .loading_area import LoadingArea, pocket
from .walled_yards import WalledYard, python_robotics, walled_yard

__all__ = [
    "HAUL_SEED",
    "TYPICAL",
    "LoadingArea",
    "RoadStyle",
    "Scenario",
    "WalledYard",
    "drivable",
    "generate",
    "pocket",
    "python_robotics",
    "typical",
    "walled_yard",
]
