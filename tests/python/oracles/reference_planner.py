"""Independent pure-Python implementations of both searches, written from the issue's rules
(heapq Dijkstra, scipy's EDT), used to check the C++ results."""

from __future__ import annotations

import heapq
import math

import numpy as np
from scipy.ndimage import distance_transform_edt

DR = (0, 1, 1, 1, 0, -1, -1, -1)
DC = (1, 1, 0, -1, -1, -1, 0, 1)


def potential(grid: np.ndarray, resolution: float, alpha: float, eps: float) -> np.ndarray:
    free = ~grid.astype(bool)
    if free.all():
        return np.zeros(grid.shape)
    d = distance_transform_edt(free)
    return alpha / (d * resolution + eps)


def _moves(grid: np.ndarray, r: int, c: int):
    rows, cols = grid.shape

    def blocked(y: int, x: int) -> bool:
        return y < 0 or x < 0 or y >= rows or x >= cols or bool(grid[y, x])

    for k in range(8):
        y, x = r + DR[k], c + DC[k]
        if blocked(y, x):
            continue
        if DR[k] and DC[k] and (blocked(r + DR[k], c) or blocked(r, c + DC[k])):
            continue
        yield k, y, x, math.sqrt(2.0) if DR[k] and DC[k] else 1.0


def paper_cost(
    grid, start, goal, resolution=0.1, alpha=1.0, eps=1.0, steer_weight=0.5, max_steer_diff_deg=45.0
) -> float:
    """Minimum total cost over (row, col, heading) states, or inf."""
    pot = potential(grid, resolution, alpha, eps)
    best = {(start[0], start[1], -1): 0.0}
    heap = [(0.0, start[0], start[1], -1)]
    while heap:
        g, r, c, h = heapq.heappop(heap)
        if g > best[(r, c, h)]:
            continue
        if (r, c) == tuple(goal):
            return g
        for k, y, x, length in _moves(grid, r, c):
            delta = 0 if h < 0 else min(abs(h - k), 8 - abs(h - k))
            if delta * 45.0 > max_steer_diff_deg + 1e-9:
                continue
            ng = g + length * resolution + steer_weight * delta + pot[y, x]
            if ng < best.get((y, x, k), math.inf):
                best[(y, x, k)] = ng
                heapq.heappush(heap, (ng, y, x, k))
    return math.inf


def astar_length(grid, start, goal, resolution=1.0) -> float:
    """Shortest 8-connected length without corner cutting, or inf."""
    best = {tuple(start): 0.0}
    heap = [(0.0, start[0], start[1])]
    while heap:
        g, r, c = heapq.heappop(heap)
        if g > best[(r, c)]:
            continue
        if (r, c) == tuple(goal):
            return g
        for _, y, x, length in _moves(grid, r, c):
            ng = g + length * resolution
            if ng < best.get((y, x), math.inf):
                best[(y, x)] = ng
                heapq.heappush(heap, (ng, y, x))
    return math.inf
