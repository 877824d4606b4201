"""What the truck sees: the truth within ``radius`` of it and the prior map beyond, with
flickering false detections (dust, rain) and missed ones if asked for."""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import NDArray


@dataclasses.dataclass
class Sensor:
    """``radius`` (m) round the rear axle; ``flicker`` false cells a cycle (each a blob of up to
    3 x 3 cells) within it; ``missed`` the chance that an obstacle cell the prior lacks goes
    unseen in a cycle; ``seed`` for the noise."""

    resolution: float
    radius: float = 45.0
    flicker: int = 0
    missed: float = 0.0
    seed: int = 0
    _rng: np.random.Generator = dataclasses.field(init=False, repr=False)

    def __post_init__(self) -> None:
        self._rng = np.random.default_rng([self.seed, 7])

    def sense(
        self, truth: NDArray[np.bool_], prior: NDArray[np.bool_], x: float, y: float
    ) -> NDArray[np.bool_]:
        rows, cols = truth.shape
        r = self.resolution
        reach = int(self.radius / r) + 1
        row, col = int(round(y / r)), int(round(x / r))
        r0, r1 = max(0, row - reach), min(rows, row + reach + 1)
        c0, c1 = max(0, col - reach), min(cols, col + reach + 1)
        grid = prior.copy()
        rr, cc = np.ogrid[r0:r1, c0:c1]
        seen = (rr - row) ** 2 + (cc - col) ** 2 <= reach * reach
        window = truth[r0:r1, c0:c1]
        if self.missed > 0:
            new = window & ~prior[r0:r1, c0:c1]
            window = window & ~(new & (self._rng.random(window.shape) < self.missed))
        grid[r0:r1, c0:c1] = np.where(seen, window, prior[r0:r1, c0:c1])
        for _ in range(self.flicker):
            # Uniform over the sensed disc.
            angle = self._rng.uniform(0, 2 * np.pi)
            distance = self.radius * np.sqrt(self._rng.uniform())
            fr = int(row + distance * np.sin(angle) / r)
            fc = int(col + distance * np.cos(angle) / r)
            size = int(self._rng.integers(1, 4))
            grid[max(0, fr) : max(0, fr + size), max(0, fc) : max(0, fc + size)] = True
        return np.asarray(grid, dtype=np.bool_)
