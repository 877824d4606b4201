"""Seeded haul-road scenarios in the paper's setting: a winding unstructured road through
obstacle, irregular obstacles intruding into it, start near one end and a goal near the other."""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import NDArray
from PIL import Image, ImageDraw
from scipy import ndimage

from .._checks import check_seed, is_real, shown
from .._core import InvalidInputError
from ..config import KinematicConfig, PlannerConfig, VehicleConfig
from ..planner import Planner

MIN_SIZE, MAX_SIZE = 200, 4000
MIN_WIDTH_M, MAX_WIDTH_M = 6.0, 12.0
#: The smallest map that holds the widest road with room to wind (200 cells at 0.1 m).
MIN_EXTENT_M = 20.0


@dataclasses.dataclass(frozen=True)
class Scenario:
    """A map and a query. ``grid`` is True on obstacles; ``start``/``goal`` are (row, col) and
    ``start_yaw``/``goal_yaw`` the road's heading there (grid frame, radians); ``centreline`` is
    the road's centre (x, y) in metres and ``road_width`` its width there."""

    name: str
    seed: int
    grid: NDArray[np.bool_]
    resolution: float
    start: tuple[int, int]
    goal: tuple[int, int]
    centreline: NDArray[np.float64]
    road_width: NDArray[np.float64]
    start_yaw: float = 0.0
    goal_yaw: float = 0.0

    @property
    def start_pose(self) -> tuple[int, int, float]:
        """(row, col, yaw), as the kinematic profile takes it."""
        return (*self.start, self.start_yaw)

    @property
    def goal_pose(self) -> tuple[int, int, float]:
        return (*self.goal, self.goal_yaw)


@dataclasses.dataclass(frozen=True)
class RoadStyle:
    """Shape knobs of a generated road."""

    winding: float = 1.0  # amplitude of the bends, relative to the room the map leaves
    intrusions_per_100m: float = 8.0
    max_intrusion: float = 0.45  # deepest intrusion, as a fraction of the local road width


#: The three typical scenarios of the paper's Fig. 3: (a) obstacles intruding from both edges of
#: a gently winding road, (b) a strongly winding road with few intrusions, (c) dense intrusions.
TYPICAL = {
    "a": (11, RoadStyle(winding=0.5, intrusions_per_100m=8.0)),
    "b": (22, RoadStyle(winding=1.0, intrusions_per_100m=5.0)),
    "c": (32, RoadStyle(winding=0.7, intrusions_per_100m=12.0, max_intrusion=0.4)),
}


def _check_arguments(seed: object, size: object, resolution: object) -> None:
    """Typed errors for a generator's seed, map size (cells) and resolution (m)."""
    check_seed(seed)
    if not (isinstance(size, int) and MIN_SIZE <= size <= MAX_SIZE):
        raise InvalidInputError(
            f"size must be an integer in [{MIN_SIZE}, {MAX_SIZE}], got {shown(size)}"
        )
    if not (is_real(resolution) and float(resolution) > 0):  # type: ignore[arg-type]
        raise InvalidInputError(f"resolution must be positive and finite, got {shown(resolution)}")


def typical(name: str, size: int = 400, resolution: float = 0.1) -> Scenario:
    """One of the named scenarios ``a``, ``b``, ``c``."""
    if name not in TYPICAL:
        raise InvalidInputError(
            f"unknown scenario {shown(name)}; choose one of {', '.join(TYPICAL)}"
        )
    seed, style = TYPICAL[name]
    return generate(seed, size=size, resolution=resolution, style=style, name=name)


def generate(
    seed: int,
    size: int = 400,
    resolution: float = 0.1,
    style: RoadStyle | None = None,
    name: str | None = None,
) -> Scenario:
    """A random haul-road scenario, the same for the same arguments.

    The map is ``size`` x ``size`` cells (200 to 4000) of ``resolution`` metres.
    """
    _check_arguments(seed, size, resolution)
    extent = size * resolution
    if extent < MIN_EXTENT_M:
        raise InvalidInputError(
            f"a {size}-cell map at {resolution} m is {extent:.1f} m wide; a haul road needs at "
            f"least {MIN_EXTENT_M:.0f} m"
        )
    style = style or RoadStyle()
    for attempt in range(20):
        rng = np.random.default_rng([seed, attempt])
        scenario = _try_generate(rng, seed, size, resolution, style, name or f"seed{seed}")
        if scenario is not None:
            return scenario
    raise RuntimeError(
        f"could not generate a connected scenario for seed {seed}"
    )  # pragma: no cover


def _centreline(
    rng: np.random.Generator, extent: float, style: RoadStyle
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Road centre (x, y) every 0.25 m from beyond the left edge to beyond the right one, and
    the road width at each point."""
    x = np.arange(-MAX_WIDTH_M, extent + MAX_WIDTH_M, 0.25)
    room = max(0.0, extent / 2 - MAX_WIDTH_M / 2 - 1.0)
    wavelength = rng.uniform(0.8, 1.3) * max(extent, 30.0)
    a1 = style.winding * rng.uniform(0.35, 0.6) * room
    a2 = style.winding * rng.uniform(0.05, 0.15) * room
    phase1, phase2, phase_w = rng.uniform(0, 2 * np.pi, 3)
    y = (
        extent / 2
        + a1 * np.sin(2 * np.pi * x / wavelength + phase1)
        + a2 * np.sin(2 * np.pi * x / (wavelength / 2.7) + phase2)
    )
    y = np.clip(y, MAX_WIDTH_M / 2 + 0.5, extent - MAX_WIDTH_M / 2 - 0.5)
    w_lo = rng.uniform(MIN_WIDTH_M, 8.0)
    w_hi = rng.uniform(9.0, MAX_WIDTH_M)
    width = w_lo + (w_hi - w_lo) * (
        0.5 + 0.5 * np.sin(2 * np.pi * x / (0.6 * wavelength) + phase_w)
    )
    return np.column_stack([x, y]), width


def _road_image(
    size: int, centre: NDArray[np.float64], width: NDArray[np.float64], to_px: float
) -> tuple[Image.Image, ImageDraw.ImageDraw]:
    """All rock (1) but the road (0): the centreline drawn with its local width, round joints."""
    image = Image.new("L", (size, size), 1)
    draw = ImageDraw.Draw(image)
    for p, q, w in zip(centre[:-1], centre[1:], width[:-1]):
        draw.line([tuple(p * to_px), tuple(q * to_px)], fill=0, width=max(1, round(w * to_px)))
    for p, w in zip(centre, width):
        r = w / 2 * to_px
        draw.ellipse(
            [p[0] * to_px - r, p[1] * to_px - r, p[0] * to_px + r, p[1] * to_px + r], fill=0
        )
    return image, draw


def _star_polygon(
    rng: np.random.Generator, centre: NDArray[np.float64], radius: float
) -> list[tuple[float, float]]:
    """An irregular rock outline: 7 to 12 vertices at jittered angles and radii."""
    n = int(rng.integers(7, 13))
    angles = np.sort(rng.uniform(0, 2 * np.pi, n))
    radii = radius * rng.uniform(0.65, 1.0, n)
    return [
        (float(centre[0] + r * np.cos(a)), float(centre[1] + r * np.sin(a)))
        for a, r in zip(angles, radii)
    ]


def _try_generate(
    rng: np.random.Generator, seed: int, size: int, resolution: float, style: RoadStyle, name: str
) -> Scenario | None:
    extent = size * resolution
    centre, width = _centreline(rng, extent, style)
    to_px = 1.0 / resolution  # metres -> pixel coordinates (pixel centre = cell centre)

    image, draw = _road_image(size, centre, width, to_px)

    # Rocks intruding from alternating (random) edges, spaced so two never close the road.
    inside = np.flatnonzero((centre[:, 0] > 0.2 * extent) & (centre[:, 0] < extent - 0.15 * extent))
    count = max(1, round(style.intrusions_per_100m * extent / 100.0))
    slots = np.linspace(inside[0], inside[-1], count + 2)[1:-1]
    jitter = (inside[-1] - inside[0]) / (count + 2) * 0.25
    side = 1.0 if rng.random() < 0.5 else -1.0
    for slot in slots:
        i = int(np.clip(slot + rng.uniform(-jitter, jitter), inside[0], inside[-1]))
        tangent = centre[min(i + 1, len(centre) - 1)] - centre[max(i - 1, 0)]
        normal = np.array([-tangent[1], tangent[0]]) / np.hypot(*tangent)
        depth = rng.uniform(0.25, style.max_intrusion) * width[i]
        radius = rng.uniform(1.5, 3.5)
        rock_centre = centre[i] + side * normal * (width[i] / 2 - depth + radius)
        draw.polygon(
            [(x * to_px, y * to_px) for x, y in _star_polygon(rng, rock_centre, radius)], fill=1
        )
        side = -side if rng.random() < 0.75 else side

    grid = np.asarray(image, dtype=np.uint8).astype(bool)
    start_xy = centre[np.argmin(np.abs(centre[:, 0] - 1.5))]
    goal_i = int(np.argmin(np.abs(centre[:, 0] - rng.uniform(extent - 5.0, extent - 2.0))))
    goal_xy = centre[goal_i] + np.array([0.0, rng.uniform(-0.25, 0.25) * width[goal_i]])
    start = _cell(start_xy, resolution, size)
    goal = _cell(goal_xy, resolution, size)
    if grid[start] or grid[goal]:
        return None
    labels, _ = ndimage.label(~grid)  # 4-connected: reachable without any diagonal
    if labels[start] != labels[goal]:
        return None
    return Scenario(
        name=name,
        seed=seed,
        grid=grid,
        resolution=resolution,
        start=start,
        goal=goal,
        centreline=centre,
        road_width=width,
        start_yaw=_heading(centre, start_xy),
        goal_yaw=_heading(centre, goal_xy),
    )


def _heading(centre: NDArray[np.float64], xy: NDArray[np.float64]) -> float:
    """Direction of the road (towards +x) at the centreline point nearest to ``xy``."""
    i = int(np.argmin(np.hypot(*(centre - xy).T)))
    a, b = centre[max(i - 2, 0)], centre[min(i + 2, len(centre) - 1)]
    return float(np.arctan2(b[1] - a[1], b[0] - a[0]))


# ---- drivable scenarios, sized to the truck -------------------------------------------------

#: The built-in drivable scenario of ``bevplan demo``.
HAUL_SEED = 7


def drivable(
    seed: int,
    size: int = 1000,
    resolution: float = 0.1,
    vehicle: VehicleConfig | None = None,
    margin: float = 0.1,
    name: str | None = None,
) -> Scenario:
    """A haul road the truck can drive, 100 m x 100 m by default: at least vehicle width + 3 m
    wide, centreline radius at least 1.5 R, rocks intruding while leaving the swept width free,
    start and goal poses on the centreline. Drivability is certified: the truck's footprint
    (grown by ``margin``) is collision-free at every centreline pose from start to goal, a path
    whose curvature is at most 1 / (1.5 R)."""
    vehicle = vehicle or VehicleConfig()
    _check_arguments(seed, size, resolution)
    extent = size * resolution
    radius = vehicle.min_turning_radius
    needed = 4 * vehicle.length + 20.0
    if extent < needed:
        raise InvalidInputError(
            f"a drivable scenario for this truck needs a map at least "
            f"{needed:.0f} m wide; {size} cells at {resolution} m is {extent:.1f} m"
        )
    for attempt in range(30):
        rng = np.random.default_rng([seed, 1000 + attempt])
        scenario = _try_drivable(
            rng,
            seed,
            size,
            resolution,
            vehicle,
            margin,
            radius,
            name or f"drive{seed}",
        )
        if scenario is not None:
            return scenario
    raise RuntimeError(
        f"could not generate a drivable scenario for seed {seed}"
    )  # pragma: no cover


def _try_drivable(
    rng: np.random.Generator,
    seed: int,
    size: int,
    resolution: float,
    vehicle: VehicleConfig,
    margin: float,
    radius: float,
    name: str,
) -> Scenario | None:
    extent = size * resolution
    x = np.arange(-2 * vehicle.length, extent + 2 * vehicle.length, 0.25)
    wavelength = rng.uniform(0.6, 1.0) * extent
    k = 2 * np.pi / wavelength
    # y = a sin(k x + p): curvature at most a k^2, kept below 1 / (1.5 R).
    amplitude = min(
        rng.uniform(0.3, 1.0) / (1.5 * radius * k * k), extent / 2 - vehicle.width - 8.0
    )
    phase = rng.uniform(0, 2 * np.pi)
    y = extent / 2 + amplitude * np.sin(k * x + phase)
    centre = np.column_stack([x, y])
    w_min = vehicle.width + 3.0
    width = w_min + rng.uniform(0.5, 3.0) * (0.5 + 0.5 * np.sin(k * 1.7 * x + rng.uniform(0, 6.3)))
    to_px = 1.0 / resolution
    image, draw = _road_image(size, centre, width, to_px)

    _place_rocks(
        rng,
        draw,
        centre,
        width,
        amplitude * k * k * np.abs(np.sin(k * x + phase)),
        vehicle,
        margin,
        extent,
        to_px,
    )
    grid = np.asarray(image, dtype=np.uint8).astype(bool)

    start_x = vehicle.rear_overhang + margin + 4.0
    goal_x = extent - vehicle.body(margin).front - rng.uniform(4.0, 12.0)
    yaw = np.arctan2(np.gradient(y), np.gradient(x))
    along = (x >= start_x) & (x <= goal_x)
    poses = np.column_stack([x[along], y[along], yaw[along]])
    planner = Planner(
        grid,
        PlannerConfig(
            resolution=resolution,
            vehicle=vehicle,
            kinematic=KinematicConfig(footprint_margin=margin),
        ),
    )
    if planner.trajectory_collides(poses).any():
        return None  # the certificate failed: try another draw
    start_xy, goal_xy = poses[0, :2], poses[-1, :2]
    return Scenario(
        name=name,
        seed=seed,
        grid=grid,
        resolution=resolution,
        start=_cell(start_xy, resolution, size),
        goal=_cell(goal_xy, resolution, size),
        centreline=centre,
        road_width=width,
        start_yaw=float(poses[0, 2]),
        goal_yaw=float(poses[-1, 2]),
    )


def _place_rocks(
    rng: np.random.Generator,
    draw: ImageDraw.ImageDraw,
    centre: NDArray[np.float64],
    width: NDArray[np.float64],
    curvature: NDArray[np.float64],
    vehicle: VehicleConfig,
    margin: float,
    extent: float,
    to_px: float,
) -> None:
    """Rocks intruding from alternate edges, each leaving at least the truck's swept width
    (wider on bends) plus a metre free."""
    x = centre[:, 0]
    front = vehicle.length - vehicle.rear_overhang
    swept = vehicle.width + 2 * margin + front**2 * curvature / 2 + 1.0
    inside = np.flatnonzero((x > 0.25 * extent) & (x < 0.8 * extent))
    count = int(rng.integers(3, 7))
    side = 1.0 if rng.random() < 0.5 else -1.0
    for slot in np.linspace(inside[0], inside[-1], count):
        i = int(slot)
        room = width[i] - swept[i]
        if room <= 0.3:
            continue
        depth = rng.uniform(0.4, 0.9) * room
        tangent = centre[min(i + 1, len(centre) - 1)] - centre[max(i - 1, 0)]
        normal = np.array([-tangent[1], tangent[0]]) / np.hypot(*tangent)
        rock_radius = rng.uniform(2.0, 5.0)
        # The rock's offset assumes its outline reaches rock_radius at most (see _star_polygon).
        rock_centre = centre[i] + side * normal * (width[i] / 2 - depth + rock_radius)
        outline = _star_polygon(rng, rock_centre, rock_radius)
        draw.polygon([(px * to_px, py * to_px) for px, py in outline], fill=1)
        side = -side


def _cell(xy: NDArray[np.float64], resolution: float, size: int) -> tuple[int, int]:
    col = int(np.clip(round(xy[0] / resolution), 0, size - 1))
    row = int(np.clip(round(xy[1] / resolution), 0, size - 1))
    return row, col
