"""``bevplan.maps.load``: picks the reader from the file."""

from __future__ import annotations

from pathlib import Path

from .grid_map import GridMap, MapFormatError
from .image import read_plain_image
from .movingai import read_map as read_movingai
from .numpy_map import read_npy
from .ros import read_ros_map

IMAGE_SUFFIXES = (".png", ".pgm", ".ppm", ".bmp", ".jpg", ".jpeg", ".tif", ".tiff")


def load(
    path: str | Path,
    *,
    resolution: float | None = None,
    unknown_is_free: bool = False,
    threshold: int = 128,
) -> GridMap:
    """Load a map, choosing the format from the file:

    - ``.yaml`` / ``.yml``: ROS map_server (``unknown_is_free`` treats unknown cells as free);
    - ``.map``: MovingAI octile (``resolution`` defaults to 1 m: the format has no unit);
    - ``.npy``: NumPy array, nonzero = obstacle (``resolution`` required);
    - ``.png``, ``.pgm``, ...: plain image, darker than ``threshold`` = obstacle
      (``resolution`` required).
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix in (".yaml", ".yml"):
        if resolution is not None:
            raise MapFormatError(path, "the map yaml gives the resolution; do not pass one")
        return read_ros_map(path, unknown_is_free=unknown_is_free)
    if suffix == ".map":
        return read_movingai(path, resolution=1.0 if resolution is None else resolution)
    if suffix == ".npy":
        return read_npy(path, resolution)
    if suffix in IMAGE_SUFFIXES:
        return read_plain_image(path, resolution, threshold=threshold)
    if path.name.endswith(".map.scen"):
        raise MapFormatError(path, "a scenario list, not a map: use bevplan.maps.read_scenarios")
    raise MapFormatError(
        path,
        f"unknown map format {suffix or '(no extension)'!r}; expected "
        ".yaml, .map, .npy or an image",
    )
