"""Map files in, :class:`GridMap` out: ROS map_server, plain images, NumPy and MovingAI."""

from .grid_map import GridMap, MapFormatError
from .image import read_plain_image
from .loader import load
from .movingai import ScenarioEntry, read_map as read_movingai, read_scenarios
from .numpy_map import read_npy
from .ros import read_ros_map

__all__ = ["GridMap", "MapFormatError", "ScenarioEntry", "load", "read_movingai", "read_npy",
           "read_plain_image", "read_ros_map", "read_scenarios"]
