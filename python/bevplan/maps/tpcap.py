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
from matplotlib.path import Path as PolygonPath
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
    if len(vertices) != 2 * int(sum(counts)):
        raise MapFormatError(
            path, f"expected {2 * int(sum(counts))} vertex coordinates, found {len(vertices)}"
        )
    polygons, at = [], 0
    for c in counts:
        polygons.append(np.asarray(vertices[at : at + 2 * int(c)], dtype=np.float64).reshape(-1, 2))
        at += 2 * int(c)
    return tuple(values[0:3]), tuple(values[3:6]), polygons


def _touched_cells(
    polygon: NDArray[np.float64], lo: NDArray[np.float64], rows: int, resolution: float
) -> tuple[slice, slice, NDArray[np.bool_]]:
    """The cells of the polygon's bounding box whose squares meet the polygon: centres inside it,
    or squares that an edge crosses (a segment meets a square when it stays inside both of the
    square's slabs for some common stretch)."""
    r = resolution
    c0 = max(0, int(math.floor((polygon[:, 0].min() - lo[0]) / r)) - 1)
    c1 = int(math.ceil((polygon[:, 0].max() - lo[0]) / r)) + 1
    r0 = max(0, rows - 1 - int(math.ceil((polygon[:, 1].max() - lo[1]) / r)) - 1)
    r1 = min(rows - 1, rows - 1 - int(math.floor((polygon[:, 1].min() - lo[1]) / r)) + 1)
    cols_idx, rows_idx = np.meshgrid(np.arange(c0, c1 + 1), np.arange(r0, r1 + 1))
    cx = lo[0] + (cols_idx + 0.5) * r
    cy = lo[1] + (rows - rows_idx - 0.5) * r
    touched = (
        PolygonPath(polygon)
        .contains_points(np.column_stack([cx.ravel(), cy.ravel()]))
        .reshape(cx.shape)
    )
    for a, b in zip(polygon, np.roll(polygon, -1, axis=0)):
        d = b - a
        t0, t1 = np.zeros(cx.shape), np.ones(cx.shape)
        meets = np.ones(cx.shape, dtype=bool)
        for axis, centre in ((0, cx), (1, cy)):
            near, far = centre - r / 2 - a[axis], centre + r / 2 - a[axis]
            if abs(d[axis]) < 1e-15:
                meets &= (near <= 0) & (far >= 0)
            else:
                ta, tb = near / d[axis], far / d[axis]
                t0, t1 = np.maximum(t0, np.minimum(ta, tb)), np.minimum(t1, np.maximum(ta, tb))
        touched |= meets & (t0 <= t1)
    return slice(r0, r1 + 1), slice(c0, c1 + 1), touched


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
    cols = int(math.ceil((hi[0] - lo[0]) / resolution))
    rows = int(math.ceil((hi[1] - lo[1]) / resolution))
    if rows * cols > MAX_CELLS:
        raise MapFormatError(
            path,
            f"a {cols} x {rows}-cell raster exceeds the planner's limit of "
            f"{MAX_CELLS} cells; use a coarser resolution",
        )
    occupancy = np.zeros((rows, cols), dtype=bool)
    for polygon in polygons:
        rs, cs, touched = _touched_cells(polygon, lo, rows, resolution)
        block = occupancy[rs, cs]
        block |= touched[: block.shape[0], : block.shape[1]]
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
