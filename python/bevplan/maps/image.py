"""Images as maps (PNG, PGM; grey or colour), read with Pillow."""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from PIL import Image

from .._core import MAX_CELLS
from .grid_map import GridMap, MapFormatError

#: Pixels are at most the planner's own cell limit: larger images are refused from their header,
#: before anything is decoded.
MAX_PIXELS = MAX_CELLS


def read_image(path: Path, referenced_from: Path | None = None) -> NDArray[np.uint8]:
    """The image as 8-bit grey levels; colour channels are averaged as map_server does (alpha is
    ignored). Errors name the image and, when given, the file that referenced it."""
    where = f" (referenced from {referenced_from})" if referenced_from else ""
    if not path.is_file():
        raise MapFormatError(path, f"image file not found{where}")
    try:
        with warnings.catch_warnings():
            # Pillow warns of a possible decompression bomb on opening; the size is checked here.
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)
            im = Image.open(path)
    except Image.DecompressionBombError:
        raise MapFormatError(path, f"image is too large (more than {MAX_PIXELS} pixels)") from None
    except Exception as exc:  # decoders raise many kinds on corrupt bytes; all mean "unreadable"
        raise MapFormatError(path, f"unreadable image{where}: {type(exc).__name__}") from None
    try:
        with im:
            if im.width * im.height > MAX_PIXELS:
                raise MapFormatError(
                    path,
                    f"image of {im.width} x {im.height} pixels exceeds the "
                    f"planner's limit of {MAX_PIXELS} cells",
                )
            if im.width == 0 or im.height == 0:
                raise MapFormatError(path, "image is empty")
            im.load()
            if im.mode.startswith("I") or im.mode == "F":
                raise MapFormatError(
                    path, f"image mode {im.mode} (more than 8 bits) is not supported"
                )
            if im.mode == "L":
                return np.asarray(im, dtype=np.uint8)
            if im.mode == "LA":
                return np.asarray(im, dtype=np.uint8)[..., 0]
            if im.mode == "1":
                return np.asarray(im.convert("L"), dtype=np.uint8)
            rgb = np.asarray(im.convert("RGB"), dtype=np.int64)  # palette and colour images
            return np.asarray(rgb.sum(axis=2) // 3, dtype=np.uint8)
    except MapFormatError:
        raise
    except Exception as exc:  # decoders raise many kinds on corrupt bytes; all mean "unreadable"
        raise MapFormatError(path, f"unreadable image{where}: {type(exc).__name__}: {exc}") from exc


def read_plain_image(
    path: str | Path,
    resolution: float | None,
    threshold: int = 128,
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> GridMap:
    """An image without metadata: pixels darker than ``threshold`` are obstacles. The
    resolution (m/pixel) must be given; nothing is guessed."""
    path = Path(path)
    if resolution is None:
        raise MapFormatError(
            path, "a plain image needs a resolution (m per pixel); pass resolution="
        )
    if not (isinstance(resolution, (int, float)) and math.isfinite(resolution) and resolution > 0):
        raise MapFormatError(path, f"resolution must be a positive number, got {resolution!r}")
    if not (isinstance(threshold, int) and 0 <= threshold <= 256):
        raise MapFormatError(
            path, f"threshold must be an integer grey level 0-256, got {threshold!r}"
        )
    grey = read_image(path)
    return GridMap(
        occupancy=grey < threshold,
        resolution=float(resolution),
        origin=origin,
        unknown=None,
        source=path,
    )
