"""Every check of a caller's input, and how a bad value appears in the error that names it.

The package's lowest layer beside the C++ core: each function turns a value a caller gave into
what the planner takes, or raises the typed error (``bevplan.InvalidInputError`` and its kinds)
that names the value and the rule it broke.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from ._core import (
    InvalidArrayError,
    InvalidConfigError,
    InvalidInputError,
    InvalidMapError,
    OutOfBoundsError,
)

_INT32_MAX = 2**31 - 1


def shown(value: object, limit: int = 60) -> str:
    """``repr(value)``, never longer than ``limit`` characters (a 400-digit integer, a list)."""
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def is_real(value: object) -> bool:
    """A finite real number of any kind (numpy's float32 too), but not a bool; an integer too
    large for a float is not finite."""
    if not isinstance(value, numbers.Real) or isinstance(value, bool):
        return False
    try:
        return math.isfinite(value)
    except OverflowError:
        return False


def check_seed(seed: object) -> None:
    """A typed error unless ``seed`` is what numpy's generators take: a non-negative integer."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InvalidInputError(f"seed must be a non-negative integer, got {shown(seed)}")


def config_float(name: str, value: Any) -> float:
    """``value`` as a float, or an InvalidConfigError naming ``name`` when it is too large."""
    try:
        return float(value)
    except OverflowError:
        raise InvalidConfigError(f"{name} is out of range, got {shown(value)}") from None


def as_real(value: object) -> float:
    """``value`` as a float; TypeError for a complex number, which float() would cast to its
    real part with no more than a warning."""
    if isinstance(value, (complex, np.complexfloating)):
        raise TypeError("complex")
    return float(value)  # type: ignore[arg-type]  # anything else float() refuses raises


def _check_heading(yaw: float, name: str) -> None:
    """A heading, not a count of turns: within the core's MAX_ABS_YAW (see vehicle.hpp)."""
    if abs(yaw) > _core.MAX_ABS_YAW:
        raise OutOfBoundsError(
            f"{name} yaw {yaw:.6g} rad is not a heading: it must be within "
            f"+-{_core.MAX_ABS_YAW:g} rad (wrap it first)"
        )


def as_yaw(value: object, name: str) -> float:
    """A finite heading in radians."""
    try:
        yaw = as_real(value)
    except (TypeError, ValueError, OverflowError):
        raise InvalidInputError(f"{name} yaw must be a number, got {shown(value)}") from None
    if not math.isfinite(yaw):
        raise InvalidInputError(f"{name} yaw must be finite, got {shown(value)}")
    _check_heading(yaw, name)
    return yaw


def as_pose(value: Sequence[float], name: str) -> tuple[float, float, float]:
    """An (x, y, yaw) triple of finite numbers, the yaw a heading."""
    try:
        x, y, yaw = (as_real(v) for v in value)
    except (TypeError, ValueError, OverflowError):
        raise InvalidInputError(f"{name} must be an (x, y, yaw) pose, got {shown(value)}") from None
    if not all(math.isfinite(v) for v in (x, y, yaw)):
        raise InvalidInputError(f"{name} pose must be finite, got {shown(value)}")
    _check_heading(yaw, name)
    return x, y, yaw


def as_grid(grid: ArrayLike) -> NDArray[np.uint8]:
    """The occupancy grid as the core wants it: 2-D, bool or uint8, each row contiguous (a grid
    whose columns are strided is made contiguous first)."""
    try:
        array = np.asarray(grid)
    except ValueError as error:  # ragged nested lists
        raise InvalidMapError(f"grid must be a 2-D array: {error}") from None
    if array.ndim != 2:
        raise InvalidMapError(f"grid must be a 2-D array, got {array.ndim} dimensions")
    if array.dtype not in (np.bool_, np.uint8):
        raise InvalidMapError(f"grid must have dtype bool or uint8, got {array.dtype}")
    if array.size == 0:
        raise InvalidMapError(f"grid is empty: shape {array.shape}")
    if array.size > _core.MAX_CELLS:
        raise InvalidMapError(
            f"grid of {array.shape[0]} x {array.shape[1]} cells exceeds the "
            f"limit of {_core.MAX_CELLS} cells"
        )
    if array.strides[1] != 1 or array.strides[0] < array.shape[1]:
        array = np.ascontiguousarray(array)
    return array


def as_cell(value: Sequence[object] | NDArray[np.integer], name: str) -> tuple[int, int]:
    """A (row, col) pair of integers."""
    try:
        row, col = value
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be a (row, col) pair, got {shown(value)}") from None
    cell = []
    for v in (row, col):
        if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)):
            raise InvalidInputError(
                f"{name} must be two integers (row, col), got {shown(value)}; positions in "
                "metres go to plan_pose as (x, y, yaw)"
            )
        if abs(int(v)) > _INT32_MAX:
            raise OutOfBoundsError(f"{name} ({shown(row)}, {shown(col)}) is outside the map")
        cell.append(int(v))
    return cell[0], cell[1]


def as_budget(value: object, configured: float) -> float:
    """A query's own max_planning_time (None: ``configured``): a finite number of seconds,
    whose sign the core checks before any stage reads it."""
    if value is None:
        return configured
    if not is_real(value):
        raise InvalidConfigError(
            f"max_planning_time must be a finite number of seconds, got {shown(value)}"
        )
    return float(value)  # type: ignore[arg-type]


def _rows(values: ArrayLike, width: int, what: str) -> NDArray[np.float64]:
    """``values`` as an N x width float array of ``what``; one row may be given flat."""
    try:
        if np.iscomplexobj(values):  # casting would drop the imaginary part, with a warning
            raise TypeError
        array = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        raise InvalidArrayError(f"{what} must be numbers: an N x {width} array") from None
    if array.ndim == 1 and array.size == width:
        array = array.reshape(1, width)
    if array.ndim != 2 or array.shape[1] != width:
        raise InvalidArrayError(f"{what} must be an N x {width} array, got shape {array.shape}")
    return np.ascontiguousarray(array)


def as_poses(poses: ArrayLike) -> NDArray[np.float64]:
    """Poses as an N x 3 float array of (x, y, yaw); one pose may be given flat."""
    return _rows(poses, 3, "poses (x, y, yaw)")


def as_points(points: ArrayLike) -> NDArray[np.float64]:
    """Points as an N x 2 float array of (x, y); one point may be given flat."""
    return _rows(points, 2, "points (x, y)")
