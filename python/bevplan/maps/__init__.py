"""Map files in, :class:`GridMap` out: ROS map_server, plain images, NumPy and MovingAI."""

from .grid_map import GridMap, MapFormatError
from .image import read_plain_image
from .loader import load
from .movingai import ScenarioEntry, read_scenarios
from .movingai import read_map as read_movingai
from .numpy_map import read_npy
from .ros import read_ros_map
from .tpcap import TPCAP_VEHICLE, TpcapCase, load_tpcap

__all__ = [
    "TPCAP_VEHICLE",
    "GridMap",
    "MapFormatError",
    "ScenarioEntry",
    "TpcapCase",
    "load",
    "load_tpcap",
    "read_movingai",
    "read_npy",
    "read_plain_image",
    "read_ros_map",
    "read_scenarios",
]
