"""Seeded scenarios: haul roads in the paper's setting (:mod:`.haul_roads`) and loading areas
where the truck spots beside a shovel or at a dump edge (:mod:`.loading_area`)."""

from .haul_roads import HAUL_SEED, TYPICAL, RoadStyle, Scenario, drivable, generate, typical
from .loading_area import LoadingArea, pocket

__all__ = [
    "HAUL_SEED",
    "TYPICAL",
    "LoadingArea",
    "RoadStyle",
    "Scenario",
    "drivable",
    "generate",
    "pocket",
    "typical",
]
