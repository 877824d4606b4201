"""The grid profiles' trajectory check written out with numpy, as an independent check of the
core's point_motions_collide: each straight motion between samples against every obstacle
cell near it by the separating-axis test (bounding boxes, then the box's corners against the
motion's line), cells as closed squares grown by 1e-9 cells as the contract says."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

GROWTH = 1e-9


def motions_hit(
    grid: NDArray[np.bool_], resolution: float, points: NDArray[np.float64]
) -> NDArray[np.bool_]:
    """Per motion between consecutive points (x = col * r, y = row * r): does it meet an obstacle
    cell or leave the map?"""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2) / resolution + 0.5
    if len(p) == 1:
        p = np.vstack([p, p])
    a, b = p[:-1], p[1:]
    rows, cols = grid.shape

    def on_map(e: NDArray[np.float64]) -> NDArray[np.bool_]:
        return (e > GROWTH).all(axis=1) & (e[:, 0] < cols - GROWTH) & (e[:, 1] < rows - GROWTH)

    hit = ~(on_map(a) & on_map(b))
    low, high = np.minimum(a, b), np.maximum(a, b)
    first = np.floor(low - GROWTH).astype(np.int64) - 1
    span = int((np.floor(high + GROWTH).astype(np.int64) - first).max(initial=0)) + 1
    d = b - a
    for du in range(span):
        for dv in range(span):
            col, row = first[:, 0] + du, first[:, 1] + dv
            ok = ~hit & (col >= 0) & (row >= 0) & (col < cols) & (row < rows)
            ok[ok] = grid[row[ok], col[ok]]
            x0, x1 = col - GROWTH, col + 1 + GROWTH
            y0, y1 = row - GROWTH, row + 1 + GROWTH
            boxes = (low[:, 0] <= x1) & (high[:, 0] >= x0) & (low[:, 1] <= y1) & (high[:, 1] >= y0)
            sides = np.stack(
                [
                    d[:, 0] * (cy - a[:, 1]) - d[:, 1] * (cx - a[:, 0])
                    for cx in (x0, x1)
                    for cy in (y0, y1)
                ]
            )
            apart = (sides > 0).all(axis=0) | (sides < 0).all(axis=0)
            hit |= ok & boxes & ~apart
    return hit
