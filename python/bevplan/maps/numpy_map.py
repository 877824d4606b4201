"""NumPy ``.npy`` occupancy arrays (nonzero = obstacle)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .grid_map import GridMap, MapFormatError


def read_npy(
    path: str | Path, resolution: float | None, origin: tuple[float, float, float] = (0.0, 0.0, 0.0)
) -> GridMap:
    """A 2-D boolean or numeric array; pickled objects are refused."""
    path = Path(path)
    if resolution is None:
        raise MapFormatError(path, "a .npy map needs a resolution (m per cell); pass resolution=")
    if not (isinstance(resolution, (int, float)) and math.isfinite(resolution) and resolution > 0):
        raise MapFormatError(path, f"resolution must be a positive number, got {resolution!r}")
    try:
        array = np.load(path, allow_pickle=False)
    except FileNotFoundError:
        raise MapFormatError(path, "file not found") from None
    except Exception as exc:  # numpy's header parser raises many kinds on corrupt bytes
        raise MapFormatError(
            path, f"not a readable .npy array: {type(exc).__name__}: {exc}"
        ) from exc
    if not isinstance(array, np.ndarray):
        raise MapFormatError(path, "expected a single array, got an archive")
    if array.ndim != 2 or array.size == 0:
        raise MapFormatError(path, f"expected a non-empty 2-D array, got shape {array.shape}")
    if array.dtype != np.bool_ and not np.issubdtype(array.dtype, np.number):
        raise MapFormatError(path, f"expected a boolean or numeric array, got dtype {array.dtype}")
    if np.issubdtype(array.dtype, np.floating) and not np.isfinite(array).all():
        raise MapFormatError(path, "array holds NaN or infinite values")
    return GridMap(
        occupancy=np.ascontiguousarray(array != 0),
        resolution=float(resolution),
        origin=origin,
        unknown=None,
        source=path,
    )
