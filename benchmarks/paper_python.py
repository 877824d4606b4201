"""The paper's search as its own setting would have written it: pure Python, heapq and dicts,
a Euclidean heuristic, the potential from an EDT. Used by peers.py as the 100x yardstick."""

from __future__ import annotations

import heapq
import math

import numpy as np
from scipy.ndimage import distance_transform_edt

DR = (0, 1, 1, 1, 0, -1, -1, -1)
DC = (1, 1, 0, -1, -1, -1, 0, 1)


def paper_astar(
    grid: np.ndarray,
    start: tuple[int, int],
    goal: tuple[int, int],
    resolution: float = 0.1,
    alpha: float = 1.0,
    eps: float = 1.0,
    steer_weight: float = 0.5,
    max_steer_deg: float = 45.0,
) -> float:
    """Total cost of the best path, or inf: states (row, col, dir), the start without heading."""
    free = ~grid.astype(bool)
    d = distance_transform_edt(free) if not free.all() else np.full(grid.shape, np.inf)
    cost_map = (alpha / (d * resolution + eps)).tolist()
    blocked = grid.astype(bool).tolist()
    rows, cols = grid.shape
    gr, gc = goal

    def h(r: int, c: int) -> float:
        return math.hypot(r - gr, c - gc) * resolution

    best = {(start[0], start[1], -1): 0.0}
    heap = [(h(*start), 0.0, start[0], start[1], -1)]
    while heap:
        _, g, r, c, d0 = heapq.heappop(heap)
        if g > best[(r, c, d0)]:
            continue
        if r == gr and c == gc:
            return g
        for k in range(8):
            delta = 0 if d0 < 0 else min(abs(d0 - k), 8 - abs(d0 - k))
            if delta * 45.0 > max_steer_deg:
                continue
            nr, nc = r + DR[k], c + DC[k]
            if not (0 <= nr < rows and 0 <= nc < cols) or blocked[nr][nc]:
                continue
            if DR[k] and DC[k] and (blocked[nr][c] or blocked[r][nc]):
                continue
            step = (1.4142135623730951 if DR[k] and DC[k] else 1.0) * resolution
            ng = g + step + steer_weight * delta + cost_map[nr][nc]
            key = (nr, nc, k)
            if ng < best.get(key, math.inf):
                best[key] = ng
                heapq.heappush(heap, (ng + h(nr, nc), ng, nr, nc, k))
    return math.inf
