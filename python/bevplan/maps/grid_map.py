"""A loaded map: occupancy, optional unknown mask, resolution and the pose of its origin."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from .._core import InvalidInputError


class MapFormatError(InvalidInputError):
    """A map file that cannot be read as its format says; the message names file and problem."""

    def __init__(self, path: str | Path, problem: str) -> None:
        super().__init__(f"{path}: {problem}")
        self.path = Path(path)
        self.problem = problem


@dataclasses.dataclass(frozen=True)
class GridMap:
    """``occupancy`` is True on obstacles, row 0 the image's top row; ``unknown`` marks cells of
    unknown state (None where the format has no such notion); ``origin`` is the (x, y, yaw) pose
    of the lower-left cell's outer corner, as in ROS map_server."""

    occupancy: NDArray[np.bool_]
    resolution: float
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0)
    unknown: NDArray[np.bool_] | None = None
    source: Path | None = None

    @property
    def shape(self) -> tuple[int, int]:
        rows, cols = self.occupancy.shape
        return int(rows), int(cols)
