"""ROS map_server maps: a YAML file naming an image, classified by map_server's trinary rule."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from numpy.typing import NDArray

from .._checks import shown
from .grid_map import GridMap, MapFormatError
from .image import read_image

REQUIRED = ("image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh")
MODES = ("trinary", "scale", "raw")
#: A map yaml holds a handful of keys; anything longer is not one.
MAX_YAML_BYTES = 1 << 16


def _as_number(value: object) -> float | None:
    """A finite number, also when written as text (PyYAML reads ``1e-1`` as a string, while
    map_server, which parses with yaml-cpp, reads it as a number)."""
    if isinstance(value, bool):
        return None
    if isinstance(value, str):
        try:
            value = float(value)
        except ValueError:
            return None
    if not isinstance(value, (int, float)):
        return None
    try:
        number = float(value)
    except OverflowError:
        return None
    return number if math.isfinite(number) else None


def _number(path: Path, meta: dict[str, Any], key: str) -> float:
    number = _as_number(meta[key])
    if number is None:
        raise MapFormatError(path, f"{key} must be a finite number, got {shown(meta[key])}")
    return number


def _plain_yaml(path: Path, text: str) -> None:
    """Refuse anchors and aliases: a map yaml needs none, and nested aliases expand
    exponentially (a few hundred bytes can stand for gigabytes)."""
    try:
        for event in yaml.parse(text, Loader=yaml.SafeLoader):
            if isinstance(event, yaml.AliasEvent) or getattr(event, "anchor", None):
                raise MapFormatError(path, "map yaml must not use anchors or aliases (& and *)")
    except yaml.YAMLError as exc:
        raise MapFormatError(path, f"not valid YAML: {exc}".splitlines()[0]) from None


def read_yaml(path: Path) -> dict[str, Any]:
    try:
        if path.stat().st_size > MAX_YAML_BYTES:
            raise MapFormatError(path, f"map yaml is larger than {MAX_YAML_BYTES} bytes")
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise MapFormatError(path, f"cannot read map yaml: {type(exc).__name__}") from None
    _plain_yaml(path, text)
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


def classify(
    grey: NDArray[np.integer], negate: bool, occupied_thresh: float, free_thresh: float, mode: str
) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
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
    values = [_as_number(v) for v in origin] if isinstance(origin, (list, tuple)) else []
    if len(values) != 3 or any(v is None for v in values):
        raise MapFormatError(path, f"origin must be [x, y, yaw] numbers, got {shown(origin)}")
    occupied_thresh = _number(path, meta, "occupied_thresh")
    free_thresh = _number(path, meta, "free_thresh")
    if not (0.0 <= free_thresh <= occupied_thresh <= 1.0):
        raise MapFormatError(
            path,
            f"thresholds must satisfy 0 <= free_thresh <= occupied_thresh <= 1, got "
            f"free_thresh {free_thresh}, occupied_thresh {occupied_thresh}",
        )
    negate = meta["negate"]
    if not isinstance(negate, int) or negate not in (0, 1):
        raise MapFormatError(path, f"negate must be 0 or 1, got {shown(negate)}")
    mode = meta.get("mode", "trinary")
    if not isinstance(mode, str) or mode not in MODES:
        raise MapFormatError(path, f"mode must be one of {', '.join(MODES)}, got {shown(mode)}")
    image = meta["image"]
    if not isinstance(image, str) or not image:
        raise MapFormatError(path, f"image must be a file name, got {shown(image)}")
    image_path = Path(image) if Path(image).is_absolute() else path.parent / image
    grey = read_image(image_path, referenced_from=path)
    occupied, unknown = classify(grey, bool(negate), occupied_thresh, free_thresh, mode)
    occupancy = occupied if unknown_is_free else occupied | unknown
    return GridMap(
        occupancy=occupancy,
        resolution=resolution,
        origin=(float(values[0]), float(values[1]), float(values[2])),  # type: ignore[arg-type]
        unknown=unknown,
        source=path,
    )
