"""Map files in, :class:`GridMap` out."""

from .grid_map import GridMap, MapFormatError
from .movingai import ScenarioEntry, read_map as read_movingai, read_scenarios

__all__ = ["GridMap", "MapFormatError", "ScenarioEntry", "read_movingai", "read_scenarios"]
