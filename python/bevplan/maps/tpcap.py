"""TPCAP parking problems (the Trajectory Planning Competition for Automated Parking): one CSV
row of start pose, goal pose and obstacle polygons, rasterised into a :class:`GridMap`.

The raster is conservative: a cell is an obstacle when its square meets a polygon. A body that
touches a polygon then has an obstacle cell centre within r / sqrt(2) of the contact point, so a
footprint free of obstacle centres with a margin of at least that keeps the real body off the
polygons (``TpcapCase.safe_margin``)."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from .._core import MAX_CELLS
from ..config import VehicleConfig
from .grid_map import GridMap, MapFormatError

#: The competition's vehicle: wheelbase, front and rear overhang, width (m); the steering limit
#: is the 0.7 rad commonly used with these cases (the competition does not publish one).
TPCAP_VEHICLE = VehicleConfig(
    length=2.8 + 0.96 + 0.929,
    width=1.942,
    wheelbase=2.8,
    rear_overhang=0.929,
    max_steer_deg=math.degrees(0.7),
)
#: A file larger than this is not a TPCAP case (the published ones are under 8 KB).
MAX_FILE_BYTES = 1 << 20
#: How many times over the polygon edges may cross the raster's cells (see _check_edge_work).
EDGE_CROSSINGS_PER_CELL = 4


@dataclasses.dataclass(frozen=True)
class TpcapCase:
    """A parking problem: the map (in the problem's own frame), start and goal poses of the
    rear axle (x, y, yaw in that frame), the obstacle polygons and the competition's vehicle."""

    grid_map: GridMap
    start: tuple[float, float, float]
    goal: tuple[float, float, float]
    polygons: tuple[NDArray[np.float64], ...]
    vehicle: VehicleConfig

    @property
    def safe_margin(self) -> float:
        """Smallest footprint margin (m) that keeps the real body off the polygons."""
        return self.grid_map.resolution / math.sqrt(2.0)


def parse_tpcap(
    path: Path,
) -> tuple[tuple[float, ...], tuple[float, ...], list[NDArray[np.float64]]]:
    """Start, goal and polygons of a case file; MapFormatError names what is wrong."""
    try:
        if path.stat().st_size > MAX_FILE_BYTES:
            raise MapFormatError(path, "too large for a TPCAP case")
        text = path.read_text(encoding="ascii")
    except FileNotFoundError:
        raise MapFormatError(path, "file not found") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise MapFormatError(path, f"unreadable: {type(exc).__name__}") from None
    fields = [f for f in text.replace("\r", "").replace("\n", ",").split(",") if f.strip()]
    try:
        values = [float(f) for f in fields]
    except ValueError:
        raise MapFormatError(path, "holds a field that is not a number") from None
    if len(values) < 7 or not all(math.isfinite(v) for v in values):
        raise MapFormatError(
            path, "expected start x, y, yaw, goal x, y, yaw and a polygon count, all finite"
        )
    count = values[6]
    if count != int(count) or not 0 <= count <= len(values):
        raise MapFormatError(path, f"polygon count {count:g} is not a whole number that fits")
    counts = values[7 : 7 + int(count)]
    if len(counts) < count or any(c != int(c) or c < 3 for c in counts):
        raise MapFormatError(path, "every polygon needs a whole vertex count of at least 3")
    vertices = values[7 + int(count) :]
    if sum(counts) > len(vertices):
        raise MapFormatError(path, "the vertex counts add up to more vertices than the file holds")
    if len(vertices) != 2 * int(sum(counts)):
        raise MapFormatError(
            path, f"expected {2 * int(sum(counts))} vertex coordinates, found {len(vertices)}"
        )
    polygons, at = [], 0
    for c in counts:
        polygons.append(np.asarray(vertices[at : at + 2 * int(c)], dtype=np.float64).reshape(-1, 2))
        at += 2 * int(c)
    return tuple(values[0:3]), tuple(values[3:6]), polygons


#: How far (cells) a polygon is taken to reach past itself, so that rounding in the change to
#: cell units never leaves out a square the polygon only touches.
_REACH = 1e-9


def _square_range(lo: NDArray[np.float64], hi: NDArray[np.float64]) -> NDArray[np.int64]:
    """Indices j of the unit squares [j, j + 1] that meet the closed intervals [lo, hi] (in
    cells): from ceil(lo) - 1 to floor(hi), each end reaching _REACH further."""
    return np.stack([np.ceil(lo - _REACH) - 1, np.floor(hi + _REACH)]).astype(np.int64)


def _runs(first: NDArray[np.int64], last: NDArray[np.int64]) -> tuple[NDArray[np.int64], ...]:
    """For runs of integers first[k]..last[k]: which run each member is in, and the member."""
    counts = np.maximum(last - first + 1, 0)
    run = np.repeat(np.arange(len(first)), counts)
    start = np.repeat(np.cumsum(counts) - counts, counts)
    return run, first[run] + np.arange(int(counts.sum())) - start


def _edges(polygon: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    return polygon, np.roll(polygon, -1, axis=0)


def _edge_cells(polygon: NDArray[np.float64]) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """The squares (column, row index up from the bottom) that the polygon's edges meet, closed
    squares: for each column strip an edge crosses, the rows its part in that strip spans.
    Work and memory grow with the squares met."""
    a, b = _edges(polygon)
    x_range = _square_range(np.minimum(a[:, 0], b[:, 0]), np.maximum(a[:, 0], b[:, 0]))
    edge, column = _runs(x_range[0], x_range[1])
    ax, ay, dx, dy = a[edge, 0], a[edge, 1], (b - a)[edge, 0], (b - a)[edge, 1]
    vertical = dx == 0.0
    safe = np.where(vertical, 1.0, dx)
    t = np.clip((np.stack([column, column + 1]) - ax) / safe, 0.0, 1.0)
    t = np.where(vertical, np.array([[0.0], [1.0]]), t)
    y = ay + t * dy
    y_range = _square_range(y.min(axis=0), y.max(axis=0))
    run, row = _runs(y_range[0], y_range[1])
    return column[run], row


def _crossings(polygon: NDArray[np.float64]) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
    """Where the polygon's edges cross each line y = j + 0.5 (in cells): (j, x) pairs, each edge
    counted over [lower end, upper end) so that a vertex on the line counts once."""
    a, b = _edges(polygon)
    sloped = a[:, 1] != b[:, 1]
    a, b = a[sloped], b[sloped]
    low, high = np.minimum(a[:, 1], b[:, 1]), np.maximum(a[:, 1], b[:, 1])
    first = np.ceil(low - 0.5).astype(np.int64)
    last = np.ceil(high - 0.5).astype(np.int64) - 1
    edge, line = _runs(first, last)
    ax, ay, bx, by = a[edge, 0], a[edge, 1], b[edge, 0], b[edge, 1]
    return line, ax + (line + 0.5 - ay) * (bx - ax) / (by - ay)


def _rasterise(polygon: NDArray[np.float64], shape: tuple[int, int]) -> NDArray[np.bool_]:
    """The cells (row 0 at the top, ``polygon`` in cells with y up from the bottom edge) whose
    squares meet the polygon: centres inside it (even-odd rule, by scanlines through the
    centres) or squares an edge meets. Time and memory grow with the cells and the vertices,
    never with their product."""
    rows, cols = shape
    inside = np.zeros((rows, cols + 1), dtype=np.int8)
    line, x = _crossings(polygon)
    order = np.lexsort((x, line))
    line, x = line[order], x[order]
    # Between the 2k-th and (2k+1)-th crossing of a line the centres are inside; the intervals
    # of one line are disjoint, so their running sum is 0 or 1.
    first = np.clip(np.ceil(x[0::2] - 0.5).astype(np.int64), 0, cols)
    last = np.clip(np.floor(x[1::2] - 0.5).astype(np.int64) + 1, 0, cols)
    j = line[0::2]
    keep = (j >= 0) & (j < rows) & (last > first)
    row = rows - 1 - j[keep]
    np.add.at(inside, (row, first[keep]), 1)
    np.add.at(inside, (row, last[keep]), -1)
    touched = np.cumsum(inside, axis=1, dtype=np.int8)[:, :cols] > 0
    column, up = _edge_cells(polygon)
    on_map = (column >= 0) & (column < cols) & (up >= 0) & (up < rows)
    touched[rows - 1 - up[on_map], column[on_map]] = True
    return touched


def _check_edge_work(
    path: Path, polygons: list[NDArray[np.float64]], resolution: float, cells: int
) -> None:
    """Rasterising takes time and memory in proportion to the cells the edges cross. Edges of
    a real case cross each cell a few times at most; far more than that means polygons that
    overlap themselves over and over, refused before the work."""
    crossed = (
        sum(float(np.abs(np.diff(np.vstack([p, p[:1]]), axis=0)).sum()) for p in polygons)
        / resolution
    )
    if crossed > EDGE_CROSSINGS_PER_CELL * cells + 1e6:
        raise MapFormatError(
            path,
            f"the polygon edges cross {crossed:.3g} cells, more than "
            f"{EDGE_CROSSINGS_PER_CELL} times the {cells} cells of the raster",
        )


def load_tpcap(path: str | Path, resolution: float = 0.1, padding: float = 8.0) -> TpcapCase:
    """Read a TPCAP case file and rasterise it: the map spans every polygon, the start and the
    goal with ``padding`` metres round them, at ``resolution`` metres per cell; its frame is the
    problem's (``GridMap.plan`` takes the file's poses as they are)."""
    path = Path(path)
    if not (isinstance(resolution, (int, float)) and math.isfinite(resolution) and resolution > 0):
        raise MapFormatError(path, f"resolution must be a positive number, got {resolution!r}")
    if not (isinstance(padding, (int, float)) and math.isfinite(padding) and padding >= 0):
        raise MapFormatError(path, f"padding must be a number >= 0, got {padding!r}")
    start, goal, polygons = parse_tpcap(path)
    points = np.vstack([*polygons, [start[:2], goal[:2]]])
    lo = points.min(axis=0) - padding
    hi = points.max(axis=0) + padding
    with np.errstate(over="ignore"):
        extent = (hi - lo) / resolution
    if not (np.isfinite(extent).all() and extent[0] * extent[1] <= MAX_CELLS):
        raise MapFormatError(
            path,
            f"a raster of {extent[0]:.3g} x {extent[1]:.3g} cells exceeds the planner's limit "
            f"of {MAX_CELLS} cells; use a coarser resolution",
        )
    cols, rows = int(math.ceil(extent[0])), int(math.ceil(extent[1]))
    _check_edge_work(path, polygons, resolution, rows * cols)
    occupancy = np.zeros((rows, cols), dtype=bool)
    for polygon in polygons:
        occupancy |= _rasterise((polygon - lo) / resolution, (rows, cols))
    grid_map = GridMap(
        occupancy=occupancy,
        resolution=float(resolution),
        origin=(float(lo[0]), float(lo[1]), 0.0),
        unknown=None,
        source=path,
    )
    return TpcapCase(
        grid_map=grid_map,
        start=(float(start[0]), float(start[1]), float(start[2])),
        goal=(float(goal[0]), float(goal[1]), float(goal[2])),
        polygons=tuple(polygons),
        vehicle=TPCAP_VEHICLE,
    )
