"""Seeded loading areas where the truck must spot: a bench floor below the highwall (the face),
a shovel with the loading pocket beside it, a muck pile on the pocket's far side, boulders, and
a dump edge with its safety windrow across the area. The truck enters on the haul lane; it must
reverse into the pocket, and to the dump edge, each time along a straight approach.

Every area is certified solvable: the geometry is laid out round two witness manoeuvres (drive
forward along the lane past the spot, stop, reverse on a gentle arc, reverse straight onto the
spot) whose footprints, driven as continuous motions, stay off every obstacle."""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np
from numpy.typing import NDArray
from PIL import Image, ImageDraw

from .._checks import check_seed
from ..angles import wrap
from ..config import KinematicConfig, PlannerConfig, Profile, VehicleConfig
from ..goal import Goal
from ..planner import Planner
from ..processing.arcs import drive_segments
from ._common import check_resolution, reversing_config

#: Extra clearance (m) the witnesses keep from every obstacle beyond the footprint margin.
WITNESS_CLEARANCE = 0.3
#: Rock-free band (m) round the witnesses' swept area when boulders are scattered.
BOULDER_CLEARANCE = 1.0


@dataclasses.dataclass(frozen=True)
class LoadingArea:
    """A spotting scenario in the grid frame (x = col * r, y = row * r, metres; yaw radians).

    ``goal`` is the loading pocket beside the shovel, ``dump_goal`` the spot at the dump edge;
    both are reverse approaches. ``witness`` and ``dump_witness`` are the certified manoeuvres
    (N x 3 poses) that reach them from ``start``; ``cusps`` their gear changes."""

    name: str
    seed: int
    grid: NDArray[np.bool_]
    resolution: float
    start: tuple[float, float, float]
    goal: Goal
    dump_goal: Goal
    witness: NDArray[np.float64]
    dump_witness: NDArray[np.float64]
    vehicle: VehicleConfig

    def config(self, **kinematic: Any) -> PlannerConfig:
        """The planner configuration these areas are made for: the truck, reverse allowed."""
        return reversing_config(self.resolution, self.vehicle, **kinematic)


def _rectangle(
    centre: tuple[float, float], half_x: float, half_y: float
) -> list[tuple[float, float]]:
    x, y = centre
    return [
        (x - half_x, y - half_y),
        (x + half_x, y - half_y),
        (x + half_x, y + half_y),
        (x - half_x, y + half_y),
    ]


def _blob(
    rng: np.random.Generator, centre: tuple[float, float], radius: float
) -> list[tuple[float, float]]:
    """An irregular outline reaching at most ``radius`` from ``centre``."""
    n = int(rng.integers(7, 12))
    angles = np.sort(rng.uniform(0, 2 * np.pi, n))
    radii = radius * rng.uniform(0.6, 1.0, n)
    return [
        (centre[0] + r * math.cos(a), centre[1] + r * math.sin(a)) for a, r in zip(angles, radii)
    ]


def _witness(
    spot: tuple[float, float, float], approach: float, radius: float, run_in: float, side: int
) -> tuple[NDArray[np.float64], tuple[float, float, float]]:
    """The manoeuvre onto ``spot`` (facing away from where it reverses to): forward along the
    lane, a cusp, a quarter turn in reverse of ``radius``, ``approach`` metres straight in
    reverse. Built backwards from the spot; returns its poses (start first) and the start."""
    # From the spot, drive the manoeuvre backwards in time: forward out of the spot, forward on
    # the quarter turn, then reverse back along the lane to the start.
    back = drive_segments(
        spot, [(0.0, approach), (side / radius, radius * math.pi / 2), (0.0, -run_in)], step=0.05
    )
    return back[::-1].copy(), (float(back[-1, 0]), float(back[-1, 1]), float(back[-1, 2]))


def pocket(
    seed: int,
    resolution: float = 0.1,
    vehicle: VehicleConfig | None = None,
    margin: float = 0.1,
    name: str | None = None,
) -> LoadingArea:
    """A certified loading area for ``vehicle`` (the default truck), the same for the same seed:
    the truck must reverse into the pocket beside the shovel (and to the dump edge) along a
    straight approach."""
    check_seed(seed)
    vehicle = vehicle or VehicleConfig()
    resolution = check_resolution(resolution)
    for attempt in range(40):
        rng = np.random.default_rng([seed, 2000 + attempt])
        area = _try_loading_area(rng, seed, resolution, vehicle, margin, name or f"pocket{seed}")
        if area is not None:
            return area
    raise RuntimeError(f"could not generate a loading area for seed {seed}")  # pragma: no cover


@dataclasses.dataclass
class _Layout:
    """Where things go, in a frame with the pocket at x = 0 and the face at y = FACE_Y."""

    pocket: tuple[float, float, float]
    approach: float
    dump: tuple[float, float, float]
    dump_approach: float
    start: tuple[float, float, float]
    witness: NDArray[np.float64]
    dump_witness: NDArray[np.float64]
    windrow_y: float


#: The face's edge in the layout frame (m); the map begins 6 m above it.
FACE_Y = 12.0


def _layout(rng: np.random.Generator, vehicle: VehicleConfig, margin: float) -> _Layout | None:
    """The two spots and the witness manoeuvres onto them from one start on the lane."""
    length, rear = vehicle.length, vehicle.rear_overhang
    turn = vehicle.min_turning_radius / KinematicConfig().steer_fraction * rng.uniform(1.2, 1.5)
    # The pocket: the truck faces down the map (+y), its rear towards the face at the top.
    pocket = (0.0, FACE_Y + rng.uniform(1.0, 2.5) + rear + margin, math.pi / 2)
    approach = rng.uniform(0.8, 1.3) * length
    side = 1 if rng.random() < 0.5 else -1  # which way the lane runs past the pocket
    witness, start = _witness(pocket, approach, turn, rng.uniform(20.0, 35.0), side)
    # The dump spot: across the lane, the truck facing up (-y), its rear towards the windrow.
    dump_approach = rng.uniform(0.6, 1.0) * length
    dump = (-side * rng.uniform(1.0, 1.6) * length, start[1] + turn + dump_approach, -math.pi / 2)
    # Facing the other way, the same turn onto the lane bends the other way.
    dump_witness, dump_start = _witness(dump, dump_approach, turn, 0.0, -side)
    # Both manoeuvres start on the lane: the dump one begins where the pocket's does.
    if abs(dump_start[1] - start[1]) > 1e-6 or abs(float(wrap(dump_start[2] - start[2]))) > 1e-6:
        raise AssertionError("the two manoeuvres do not meet on the lane")  # pragma: no cover
    run = (dump_start[0] - start[0]) * math.cos(start[2])
    if run < 0:
        return None
    lead = drive_segments(start, [(0.0, run)], step=0.05)
    return _Layout(
        pocket,
        approach,
        dump,
        dump_approach,
        start,
        witness,
        np.vstack([lead, dump_witness[1:]]),
        dump[1] + rear + margin + rng.uniform(1.0, 2.0),
    )


def _draw(
    rng: np.random.Generator,
    layout: _Layout,
    vehicle: VehicleConfig,
    margin: float,
    resolution: float,
) -> tuple[NDArray[np.bool_], NDArray[np.float64]]:
    """The face, the windrow, the side berms, the shovel and the muck pile, on a map covering
    everything the manoeuvres reach, 6 m round. Returns the grid and the shift from the layout
    frame to the grid frame."""
    everything = np.vstack([layout.witness[:, :2], layout.dump_witness[:, :2]])
    reach = math.hypot(vehicle.length, vehicle.width)
    lo = everything.min(axis=0) - reach - 6.0
    hi = everything.max(axis=0) + reach + 6.0
    lo[1], hi[1] = FACE_Y - 6.0, max(hi[1], layout.windrow_y + 6.0)
    shift = -lo
    cols, rows = (math.ceil(v / resolution) for v in hi - lo)
    to_px = 1.0 / resolution

    def px(points: list[tuple[float, float]]) -> list[tuple[float, float]]:
        return [((x + shift[0]) * to_px, (y + shift[1]) * to_px) for x, y in points]

    image = Image.new("L", (cols, rows), 0)
    draw = ImageDraw.Draw(image)
    berm = 1.5 * to_px
    draw.rectangle([0, 0, cols - 1, (FACE_Y + shift[1]) * to_px], fill=1)  # the face
    draw.rectangle([0, (layout.windrow_y + shift[1]) * to_px, cols - 1, rows - 1], fill=1)
    draw.rectangle([0, 0, berm, rows - 1], fill=1)  # side berms
    draw.rectangle([cols - 1 - berm, 0, cols - 1, rows - 1], fill=1)
    # The shovel on one side of the pocket, the muck pile on the other, both from the face down,
    # each a metre or two from the truck's side.
    half = vehicle.width / 2 + margin
    depth = rng.uniform(0.9, 1.1) * vehicle.length + rng.uniform(0.3, 0.6) * layout.approach
    shovel_side = 1 if rng.random() < 0.5 else -1
    shovel_w = rng.uniform(6.0, 8.0)
    shovel_x = shovel_side * (half + rng.uniform(1.0, 2.0) + shovel_w / 2)
    draw.polygon(px(_rectangle((shovel_x, FACE_Y + depth / 2), shovel_w / 2, depth / 2)), fill=1)
    pile_x = -shovel_side * (half + rng.uniform(1.0, 2.5))
    pile = [
        (pile_x, FACE_Y),
        (pile_x, FACE_Y + depth * rng.uniform(0.6, 1.0)),
        (pile_x - shovel_side * rng.uniform(6.0, 10.0), FACE_Y + depth * rng.uniform(0.8, 1.3)),
        (pile_x - shovel_side * 14.0, FACE_Y),
    ]
    draw.polygon(px(pile), fill=1)
    return np.asarray(image, dtype=np.uint8).astype(bool), shift


def _try_loading_area(
    rng: np.random.Generator,
    seed: int,
    resolution: float,
    vehicle: VehicleConfig,
    margin: float,
    name: str,
) -> LoadingArea | None:
    layout = _layout(rng, vehicle, margin)
    if layout is None:
        return None
    grid, shift = _draw(rng, layout, vehicle, margin, resolution)

    def moved(pose: tuple[float, float, float]) -> tuple[float, float, float]:
        return (float(pose[0] + shift[0]), float(pose[1] + shift[1]), float(pose[2]))

    witnesses = [
        np.column_stack([w[:, 0] + shift[0], w[:, 1] + shift[1], w[:, 2]])
        for w in (layout.witness, layout.dump_witness)
    ]
    grid = _scatter_boulders(rng, grid, resolution, witnesses, vehicle, margin)
    # The certificate: both manoeuvres, as continuous motions, keep the footprint grown by the
    # margin and a further WITNESS_CLEARANCE off every obstacle.
    config = PlannerConfig(
        profile=Profile.KINEMATIC,
        resolution=resolution,
        vehicle=vehicle,
        kinematic=KinematicConfig(footprint_margin=margin + WITNESS_CLEARANCE),
    )
    if any(Planner(grid, config).trajectory_collides(w).any() for w in witnesses):
        return None

    def spot(goal: tuple[float, float, float], approach: float) -> Goal:
        return Goal(
            pose=moved(goal),
            position_tolerance=0.05,
            heading_tolerance_deg=0.5,
            approach_length=approach,
            approach_direction=-1,
        )

    return LoadingArea(
        name=name,
        seed=seed,
        grid=grid,
        resolution=resolution,
        start=moved(layout.start),
        goal=spot(layout.pocket, layout.approach),
        dump_goal=spot(layout.dump, layout.dump_approach),
        witness=witnesses[0],
        dump_witness=witnesses[1],
        vehicle=vehicle,
    )


def _clear_of(
    witnesses: list[NDArray[np.float64]],
    vehicle: VehicleConfig,
    centre: tuple[float, float],
    distance: float,
) -> bool:
    """Whether ``centre`` is more than ``distance`` from the body at every witness pose."""
    body = vehicle.body()
    return all(body.distance(poses, centre).min() > distance for poses in witnesses)


def _scatter_boulders(
    rng: np.random.Generator,
    grid: NDArray[np.bool_],
    resolution: float,
    witnesses: list[NDArray[np.float64]],
    vehicle: VehicleConfig,
    margin: float,
) -> NDArray[np.bool_]:
    """Boulders on the bench floor, each kept only where it leaves the witnesses clear."""
    rows, cols = grid.shape
    image = Image.fromarray(grid.astype(np.uint8))
    draw = ImageDraw.Draw(image)
    for _ in range(int(rng.integers(10, 25))):
        centre = (rng.uniform(0, cols * resolution), rng.uniform(0, rows * resolution))
        radius = rng.uniform(0.6, 1.8)
        # The raster marks cells whose centres lie inside the outline: within half a cell more.
        if not _clear_of(
            witnesses, vehicle, centre, radius + margin + BOULDER_CLEARANCE + resolution
        ):
            continue
        draw.polygon(
            [(x / resolution, y / resolution) for x, y in _blob(rng, centre, radius)], fill=1
        )
    return np.asarray(image, dtype=np.uint8).astype(bool)
