"""The smoothed, sampled trajectory a plan hands to the vehicle controller."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numpy.typing import NDArray

from ._core import InvalidConfigError

FloatArray = NDArray[np.float64]


@dataclasses.dataclass(frozen=True)
class Trajectory:
    """Samples along the path, all 1-D arrays of one length, in the planning frame (metres).

    ``yaw`` is the vehicle heading (rad; the tangent, turned by pi while reversing),
    ``curvature`` the signed steering curvature (1/m), ``s`` the distance travelled (m) from the
    first sample and ``direction`` +1 forward / -1 reverse. A timed trajectory (every plan's)
    also has ``t`` (s from the start), ``v`` (m/s along the direction of travel) and
    ``steering`` (the front-wheel angle, rad); a stop is a repeated pose with ``t`` increasing.
    """

    x: FloatArray
    y: FloatArray
    yaw: FloatArray
    curvature: FloatArray
    s: FloatArray
    direction: NDArray[np.int8] = dataclasses.field(default=None)  # type: ignore[arg-type]  # set below
    t: FloatArray | None = None
    v: FloatArray | None = None
    steering: FloatArray | None = None

    def __post_init__(self) -> None:
        if self.direction is None:
            object.__setattr__(self, "direction", np.ones(len(self.x), dtype=np.int8))

    @property
    def execution_time(self) -> float:
        """Seconds from the first sample to the last (nan when not timed)."""
        return float(self.t[-1]) if self.t is not None and len(self.t) else math.nan

    @property
    def stops(self) -> int:
        """Stops inside the trajectory: consecutive samples at one pose, standing (not the ends)."""
        if self.t is None or len(self) < 2:
            return 0
        still = (np.diff(self.x) == 0) & (np.diff(self.y) == 0) & (np.diff(self.t) > 0)
        return int(np.count_nonzero(still))

    def __len__(self) -> int:
        return int(self.x.shape[0])

    @property
    def points(self) -> FloatArray:
        """N x 2 array of (x, y)."""
        return np.column_stack([self.x, self.y])

    @property
    def length(self) -> float:
        return float(self.s[-1]) if len(self) else 0.0

    @property
    def poses(self) -> FloatArray:
        """N x 3 array of (x, y, yaw)."""
        return np.column_stack([self.x, self.y, self.yaw])

    @property
    def cusps(self) -> int:
        """Number of changes between forward and reverse."""
        return int(np.count_nonzero(np.diff(self.direction) != 0))

    def as_array(self) -> FloatArray:
        """N x 6 array with columns x, y, yaw, curvature, s, direction."""
        return np.column_stack([self.x, self.y, self.yaw, self.curvature, self.s, self.direction])

    @classmethod
    def from_samples(
        cls,
        x: FloatArray,
        y: FloatArray,
        dx: FloatArray,
        dy: FloatArray,
        ddx: FloatArray,
        ddy: FloatArray,
    ) -> Trajectory:
        """Build from positions and first/second derivatives along any parameter."""
        speed_sq = dx * dx + dy * dy
        with np.errstate(invalid="ignore", divide="ignore"):
            curvature = np.where(speed_sq > 0, (dx * ddy - dy * ddx) / speed_sq**1.5, 0.0)
        return cls(x=x, y=y, yaw=np.arctan2(dy, dx), curvature=curvature, s=arc_length(x, y))


#: Samples a trajectory may have: a bound on the memory a configuration can ask for.
MAX_SAMPLES = 10_000_000


def sample_count(length: float, spacing: float, minimum: int = 2) -> int:
    """Samples laid every ``spacing`` metres along ``length`` metres, both ends included; a
    typed error when that is more than MAX_SAMPLES."""
    count = max(minimum, math.ceil(length / spacing) + 1)
    if count > MAX_SAMPLES:
        raise InvalidConfigError(
            f"sample_spacing {spacing:g} m would give {count} samples along this {length:.0f} m "
            f"path (at most {MAX_SAMPLES}); use a larger sample_spacing"
        )
    return count


def arc_length(x: FloatArray, y: FloatArray) -> FloatArray:
    """Cumulative chord length, starting at 0."""
    return np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))])
