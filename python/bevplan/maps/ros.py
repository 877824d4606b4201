"""ROS map_server maps: a YAML file naming an image, classified by map_server's trinary rule."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from numpy.typing import NDArray

from .grid_map import GridMap, MapFormatError
from .image import read_image

REQUIRED = ("image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh")
MODES = ("trinary", "scale", "raw")


def _number(path: Path, meta: dict[str, Any], key: str) -> float:
    value = meta[key]
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise MapFormatError(path, f"{key} must be a finite number, got {value!r}")
    return float(value)


def read_yaml(path: Path) -> dict[str, Any]:
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise MapFormatError(path, f"cannot read map yaml: {exc}") from exc
    try:
        meta = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise MapFormatError(path, f"not valid YAML: {exc}".splitlines()[0]) from exc
    if not isinstance(meta, dict):
        raise MapFormatError(path, "map yaml must be a mapping of keys to values")
    missing = [key for key in REQUIRED if key not in meta]
    if missing:
        raise MapFormatError(path, f"missing key(s): {', '.join(missing)}")
    return meta


def classify(grey: NDArray[np.integer], negate: bool, occupied_thresh: float,
             free_thresh: float, mode: str) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """map_server's rule: p = (255 - v) / 255 (v / 255 when negated); occupied when
    p > occupied_thresh, free when p < free_thresh, unknown otherwise. ``raw`` mode takes v as
    the occupancy value itself (0-100, 255 unknown). Returns (occupied, unknown)."""
    v = grey.astype(np.int64)
    if mode == "raw":
        unknown = v == 255
        occupied = ~unknown & (v > occupied_thresh * 100)
        return occupied, unknown
    if negate:
        v = 255 - v
    p = (255 - v) / 255.0
    occupied = p > occupied_thresh
    free = p < free_thresh
    # 'scale' gives in-between cells a probability; a binary planner treats them as unknown.
    return occupied, ~occupied & ~free


def read_ros_map(path: str | Path, unknown_is_free: bool = False) -> GridMap:
    """Load a map_server ``.yaml`` and its image (PGM P5/P2, PNG; grey or RGB)."""
    path = Path(path)
    meta = read_yaml(path)
    resolution = _number(path, meta, "resolution")
    if resolution <= 0:
        raise MapFormatError(path, f"resolution must be positive, got {resolution}")
    origin = meta["origin"]
    if (not isinstance(origin, (list, tuple)) or len(origin) != 3
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool)
                       and math.isfinite(v) for v in origin)):
        raise MapFormatError(path, f"origin must be [x, y, yaw] numbers, got {origin!r}")
    occupied_thresh = _number(path, meta, "occupied_thresh")
    free_thresh = _number(path, meta, "free_thresh")
    if not (0.0 <= free_thresh <= occupied_thresh <= 1.0):
        raise MapFormatError(
            path, f"thresholds must satisfy 0 <= free_thresh <= occupied_thresh <= 1, got "
                  f"free_thresh {free_thresh}, occupied_thresh {occupied_thresh}")
    negate = meta["negate"]
    if negate not in (0, 1) or isinstance(negate, float):
        raise MapFormatError(path, f"negate must be 0 or 1, got {negate!r}")
    mode = meta.get("mode", "trinary")
    if mode not in MODES:
        raise MapFormatError(path, f"mode must be one of {', '.join(MODES)}, got {mode!r}")
    image = meta["image"]
    if not isinstance(image, str) or not image:
        raise MapFormatError(path, f"image must be a file name, got {image!r}")
    image_path = Path(image) if Path(image).is_absolute() else path.parent / image
    grey = read_image(image_path, referenced_from=path)
    occupied, unknown = classify(grey, bool(negate), occupied_thresh, free_thresh, mode)
    occupancy = occupied if unknown_is_free else occupied | unknown
    return GridMap(occupancy=occupancy, resolution=resolution,
                   origin=(float(origin[0]), float(origin[1]), float(origin[2])),
                   unknown=unknown, source=path)
