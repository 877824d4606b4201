"""Independent footprint checks for the tests, written from the definition: a pose collides when
an obstacle cell centre (cells outside the map included) lies inside the body rectangle grown by
the margin. ``collides`` finds the cell centres inside the rectangle row by row with numpy (many
poses at once); ``collides_brute`` and ``clearance`` test the obstacle centres near the pose one
by one (scipy's k-d tree). Motions are checked by sampling them so densely that no point of the
body moves more than ``step`` between samples."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

import bevplan

#: Largest movement (m) of any point of the body between two dense samples, by default.
DENSE_STEP = 0.01


class ReferenceFootprint:
    def __init__(
        self,
        grid: NDArray[np.bool_],
        resolution: float,
        vehicle: bevplan.VehicleConfig,
        margin: float,
    ) -> None:
        rows, cols = grid.shape
        occupied = np.argwhere(grid)
        # The ring of virtual obstacle cells round the map: a body that reaches farther out
        # covers one of them too (it is wider than a cell).
        ring_cols = np.arange(-1, cols + 1)
        ring_rows = np.arange(0, rows)
        ring = np.concatenate(
            [
                np.column_stack([np.full_like(ring_cols, -1), ring_cols]),
                np.column_stack([np.full_like(ring_cols, rows), ring_cols]),
                np.column_stack([ring_rows, np.full_like(ring_rows, -1)]),
                np.column_stack([ring_rows, np.full_like(ring_rows, cols)]),
            ]
        )
        cells = np.concatenate([occupied, ring]).astype(np.float64)
        self.resolution = resolution
        # Occupancy with the ring of virtual obstacles, and per-row counts of obstacles to the left.
        padded = np.ones((rows + 2, cols + 2), dtype=bool)
        padded[1:-1, 1:-1] = grid
        self.prefix = np.concatenate(
            [np.zeros((rows + 2, 1), dtype=np.int64), np.cumsum(padded, axis=1)], axis=1
        )
        self.points = np.column_stack([cells[:, 1], cells[:, 0]]) * resolution  # x, y
        self.tree = cKDTree(self.points)
        self.rear = vehicle.rear_overhang + margin
        self.front = vehicle.length - vehicle.rear_overhang + margin
        self.half_width = vehicle.width / 2 + margin
        self.reach = float(np.hypot(max(self.front, self.rear), self.half_width))

    def _local(self, pose: NDArray[np.float64], points: NDArray[np.float64]) -> NDArray[np.float64]:
        c, s = np.cos(pose[2]), np.sin(pose[2])
        d = points - pose[:2]
        return np.column_stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]])

    def collides(self, poses: NDArray[np.float64]) -> NDArray[np.bool_]:
        """For each pose, row by row: the columns whose centres lie inside the rectangle, and
        whether any of them is an obstacle."""
        poses = np.asarray(poses, dtype=np.float64).reshape(-1, 3)
        if len(poses) == 0:
            return np.zeros(0, dtype=bool)
        r = self.resolution
        half_length = 0.5 * (self.front + self.rear) / r
        half_width = self.half_width / r
        offset = 0.5 * (self.front - self.rear)
        c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
        cx = (poses[:, 0] + offset * c) / r
        cy = (poses[:, 1] + offset * s) / r
        reach = half_length * np.abs(s) + half_width * np.abs(c)
        k = int(np.ceil(reach.max())) + 1
        row = np.floor(cy)[:, None] + np.arange(-k, k + 2)[None, :]
        dy = row - cy[:, None]
        cc = np.where(np.abs(c) < 1e-12, 1e-12, c)[:, None]
        ss = np.where(np.abs(s) < 1e-12, 1e-12, s)[:, None]
        # |t c + dy s| <= half_length and |dy c - t s| <= half_width, t = x - cx.
        a1, b1 = (-half_length - dy * ss) / cc, (half_length - dy * ss) / cc
        a2, b2 = (dy * cc - half_width) / ss, (dy * cc + half_width) / ss
        lo = np.maximum(np.minimum(a1, b1), np.minimum(a2, b2))
        hi = np.minimum(np.maximum(a1, b1), np.maximum(a2, b2))
        col_lo = np.ceil(cx[:, None] + lo - 1e-9)
        col_hi = np.floor(cx[:, None] + hi + 1e-9)
        crossed = (np.abs(dy) <= reach[:, None] + 1e-9) & (col_lo <= col_hi)
        rows, cols = self.prefix.shape[0] - 2, self.prefix.shape[1] - 3
        beyond = crossed & ((row < -1) | (row > rows) | (col_lo < -1) | (col_hi > cols))
        inside = crossed & ~beyond
        ri = np.where(inside, row + 1, 0).astype(np.int64)
        lo_i = np.where(inside, col_lo + 1, 0).astype(np.int64)
        hi_i = np.where(inside, col_hi + 1, 0).astype(np.int64)
        counts = self.prefix[ri, hi_i + 1] - self.prefix[ri, lo_i]
        return (beyond | (inside & (counts > 0))).any(axis=1)

    def collides_brute(self, poses: NDArray[np.float64]) -> NDArray[np.bool_]:
        """The same answer, by testing every obstacle centre near the pose."""
        poses = np.asarray(poses, dtype=np.float64).reshape(-1, 3)
        half_length = 0.5 * (self.front + self.rear)
        offset = half_length - self.rear  # reference point to rectangle centre
        c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
        centres = poses[:, :2] + offset * np.column_stack([c, s])
        near = self.tree.query_ball_point(
            centres, np.hypot(half_length, self.half_width) + 1e-9, return_sorted=False
        )
        counts = np.fromiter((len(n) for n in near), dtype=np.int64, count=len(near))
        if counts.sum() == 0:
            return np.zeros(len(poses), dtype=bool)
        owner = np.repeat(np.arange(len(poses)), counts)
        points = self.points[np.concatenate([np.asarray(n, dtype=np.int64) for n in near])]
        d = points - centres[owner]
        along = c[owner] * d[:, 0] + s[owner] * d[:, 1]
        across = -s[owner] * d[:, 0] + c[owner] * d[:, 1]
        inside = (np.abs(along) <= half_length + 1e-9) & (np.abs(across) <= self.half_width + 1e-9)
        return np.bincount(owner[inside], minlength=len(poses)) > 0

    def clearance(self, poses: NDArray[np.float64], radius: float = 3.0) -> NDArray[np.float64]:
        """Distance from the grown rectangle to the nearest obstacle centre, searched within
        ``radius`` metres of the rectangle (inf beyond)."""
        poses = np.asarray(poses, dtype=np.float64).reshape(-1, 3)
        near = self.tree.query_ball_point(poses[:, :2], self.reach + radius)
        out = np.full(len(poses), np.inf)
        for i, (pose, idx) in enumerate(zip(poses, near)):
            if not idx:
                continue
            local = self._local(pose, self.points[idx])
            ex = np.maximum.reduce(
                [-self.rear - local[:, 0], local[:, 0] - self.front, np.zeros(len(idx))]
            )
            ey = np.maximum(np.abs(local[:, 1]) - self.half_width, 0.0)
            d = np.hypot(ex, ey)
            out[i] = d.min() if d.min() <= radius else np.inf
        return out

    def dense(self, poses: NDArray[np.float64], step: float = DENSE_STEP) -> NDArray[np.float64]:
        """The poses with the straight-line interpolation between them (x, y and the shorter
        turn of yaw) sampled every DENSE_STEP of body movement."""
        poses = np.asarray(poses, dtype=np.float64).reshape(-1, 3)
        if len(poses) < 2:
            return poses
        delta = np.diff(poses, axis=0)
        delta[:, 2] = np.angle(np.exp(1j * delta[:, 2]))
        movement = np.hypot(delta[:, 0], delta[:, 1]) + np.abs(delta[:, 2]) * self.reach
        pieces = np.maximum(1, np.ceil(movement / step)).astype(np.int64)
        owner = np.repeat(np.arange(len(delta)), pieces)
        first = np.cumsum(pieces) - pieces
        t = (np.arange(owner.size) - first[owner]) / pieces[owner]
        out = poses[owner] + t[:, None] * delta[owner]
        return np.vstack([out, poses[-1:]])

    def trajectory_collides(self, poses: NDArray[np.float64], step: float = DENSE_STEP) -> bool:
        """Does the continuous motion through ``poses`` collide at any dense sample?"""
        dense = self.dense(poses, step)
        return any(
            bool(self.collides(dense[i : i + 5000]).any()) for i in range(0, len(dense), 5000)
        )
