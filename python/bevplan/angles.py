"""Angles in radians, wrapped: the one definition the package shares."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray


def wrap(angle: ArrayLike) -> NDArray[np.float64]:
    """The angle(s) in (-pi, pi]."""
    return np.asarray(np.angle(np.exp(1j * np.asarray(angle, dtype=np.float64))), dtype=np.float64)
