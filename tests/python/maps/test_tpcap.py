"""TPCAP parking cases: the loader (frame, vehicle, a raster that keeps the real body off the
polygons, typed errors) and the kinematic profile on the 10 shared cases."""

import math
from pathlib import Path

import numpy as np
import pytest
from matplotlib.path import Path as PolygonPath

import bevplan
from bevplan import Goal, KinematicConfig, PlannerConfig
from bevplan.maps import MapFormatError, load_tpcap, tpcap
from conftest import DATA
from oracles.footprint_reference import ReferenceFootprint
from oracles.timing_reference import timing_problems

CASES = sorted((DATA / "tpcap").glob("Case*.csv"), key=lambda p: int(p.stem[4:]))
pytestmark = pytest.mark.usefixtures("shared_data")  # every test reads the shared cases


def test_the_shared_cases_are_there(shared_data: Path) -> None:
    assert len(sorted((shared_data / "tpcap").glob("Case*.csv"))) == 10


def test_loader_keeps_the_frame_the_vehicle_and_every_polygon() -> None:
    case = load_tpcap(CASES[0])
    assert case.vehicle.wheelbase == 2.8 and case.vehicle.width == pytest.approx(1.942)
    assert case.vehicle.length == pytest.approx(4.689)
    assert case.vehicle.max_steer_deg == pytest.approx(math.degrees(0.7))
    assert case.safe_margin == pytest.approx(0.1 / math.sqrt(2))
    text = CASES[0].read_text().strip().split(",")
    assert case.start == pytest.approx(tuple(float(v) for v in text[0:3]))
    assert case.goal == pytest.approx(tuple(float(v) for v in text[3:6]))
    gm = case.grid_map
    for polygon in case.polygons:  # every vertex and edge point lies in an obstacle cell
        for a, b in zip(polygon, np.roll(polygon, -1, axis=0)):
            for t in np.linspace(0, 1, 50):
                row, col = gm.to_cell(*(a + t * (b - a)))
                assert gm.occupancy[row, col]
    assert not gm.occupancy[gm.to_cell(*case.start[:2])]


def body_polygon(pose, vehicle):
    x, y, yaw = pose
    c, s = math.cos(yaw), math.sin(yaw)
    pts = []
    for lx, ly in (
        (-vehicle.rear_overhang, -vehicle.width / 2),
        (vehicle.length - vehicle.rear_overhang, -vehicle.width / 2),
        (vehicle.length - vehicle.rear_overhang, vehicle.width / 2),
        (-vehicle.rear_overhang, vehicle.width / 2),
    ):
        pts.append((x + c * lx - s * ly, y + s * lx + c * ly))
    return np.array(pts)


def segments_cross(p, q, a, b) -> bool:
    def orient(u, v, w):
        return np.sign((v[0] - u[0]) * (w[1] - u[1]) - (v[1] - u[1]) * (w[0] - u[0]))

    return orient(p, q, a) != orient(p, q, b) and orient(a, b, p) != orient(a, b, q)


def test_a_footprint_free_with_the_safe_margin_keeps_the_real_body_off_the_polygons() -> None:
    """Random map-frame poses whose footprint (grown by the safe margin) covers no obstacle cell
    centre: the real body, as a polygon, meets no obstacle polygon."""
    from matplotlib.path import Path as PolygonPath

    case = load_tpcap(CASES[3])
    gm, vehicle = case.grid_map, case.vehicle
    config = PlannerConfig(
        profile="kinematic",
        resolution=gm.resolution,
        vehicle=vehicle,
        kinematic=KinematicConfig(footprint_margin=case.safe_margin + 1e-9),
    )
    planner = bevplan.Planner(gm.occupancy, config)
    rng = np.random.default_rng(1)
    checked = 0
    xs = np.vstack(case.polygons)[:, 0]
    ys = np.vstack(case.polygons)[:, 1]
    for _ in range(1200):
        pose = (
            rng.uniform(xs.min(), xs.max()),
            rng.uniform(ys.min(), ys.max()),
            rng.uniform(-3.2, 3.2),
        )
        if planner.footprint_collides([gm.to_grid_pose(pose)])[0]:
            continue
        checked += 1
        body = body_polygon(pose, vehicle)
        for polygon in case.polygons:
            assert not PolygonPath(polygon).contains_points(body).any()
            assert not PolygonPath(body).contains_points(polygon).any()
            for a, b in zip(polygon, np.roll(polygon, -1, axis=0)):
                for p, q in zip(body, np.roll(body, -1, axis=0)):
                    assert not segments_cross(p, q, a, b)
    assert checked > 100


@pytest.mark.parametrize(
    "text, match",
    [
        ("1,2,3", "expected start"),
        ("0,0,0,1,1,0,1,3,0,0,1,0", "vertex coordinates"),
        ("0,0,0,1,1,0,1,2,0,0,1,0", "at least 3"),
        ("0,0,0,1,1,0,x", "not a number"),
        ("0,0,0,1,1,0,1.5,3,0,0,1,0,1,1", "polygon count"),
        ("0,0,0,1,nan,0,0", "finite"),
    ],
)
def test_malformed_cases_raise_map_format_errors(tmp_path: Path, text: str, match: str) -> None:
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(MapFormatError, match=match):
        load_tpcap(path)


def test_a_raster_too_large_is_refused_before_allocating(tmp_path: Path) -> None:
    path = tmp_path / "huge.csv"
    path.write_text("0,0,0,1e6,1e6,0,0")
    with pytest.raises(MapFormatError, match="exceeds"):
        load_tpcap(path)
    with pytest.raises(MapFormatError, match="resolution"):
        load_tpcap(CASES[0], resolution=0.0)


def test_nine_of_ten_cases_verified_with_defaults_from_the_vehicle() -> None:
    """The issue's setting: the competition's car, reverse allowed, margin 0.1 m, every other
    setting derived from the vehicle; each success checked between samples."""
    solved = []
    for path in CASES:
        case = load_tpcap(path)
        gm = case.grid_map
        config = PlannerConfig(
            profile="kinematic",
            max_planning_time=1.0,
            vehicle=case.vehicle,
            kinematic=KinematicConfig(allow_reverse=True),
        )
        plan = gm.plan(case.start, Goal(case.goal), config)
        if not plan.ok:
            continue
        traj = plan.trajectory
        reference = ReferenceFootprint(gm.occupancy, gm.resolution, case.vehicle, 0.1)
        grid_poses = np.array([gm.to_grid_pose(p) for p in traj.poses])
        assert not reference.trajectory_collides(grid_poses), path.name
        assert math.hypot(traj.x[-1] - case.goal[0], traj.y[-1] - case.goal[1]) <= 0.5 + 1e-9
        assert math.hypot(traj.x[0] - case.start[0], traj.y[0] - case.start[1]) <= 1e-6
        assert timing_problems(traj, case.vehicle) == [], path.name
        solved.append(path.name)
    assert len(solved) >= 9, solved


def _square_meets_polygon(
    row: int, col: int, polygon: np.ndarray, rows: int, grow: float = 0.0
) -> bool:
    """Brute force, in cell units with y up: the closed square of cell (row, col), grown by
    ``grow``, meets the polygon when a corner is inside it, a vertex inside the square, or an
    edge crosses a side."""
    x0, y0, x1, y1 = col - grow, rows - 1 - row - grow, col + 1 + grow, rows - row + grow
    square = np.array([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], dtype=float)
    if PolygonPath(polygon).contains_points(square).any():
        return True
    inside = (polygon >= (x0, y0)) & (polygon <= (x1, y1))
    if inside.all(axis=1).any():
        return True
    edges = zip(polygon, np.roll(polygon, -1, axis=0))
    sides = list(zip(square, np.roll(square, -1, axis=0)))
    return any(segments_cross(a, b, p, q) for a, b in edges for p, q in sides)


def test_the_raster_is_every_square_the_polygon_meets_checked_by_brute_force() -> None:
    rng = np.random.default_rng(5)
    rows = cols = 24
    for trial in range(40):
        n = int(rng.integers(3, 9))
        angles = np.sort(rng.uniform(0, 2 * np.pi, n))
        radii = rng.uniform(1.0, 9.0, n)
        polygon = np.column_stack([12 + radii * np.cos(angles), 12 + radii * np.sin(angles)])
        if trial % 2:  # vertices on cell boundaries, where rounding decides
            polygon = np.round(polygon)
        raster = tpcap._rasterise(polygon, (rows, cols))
        for row in range(rows):
            for col in range(cols):
                # Every square the polygon meets is marked; a marked square is one the polygon
                # meets, or all but meets (within the loader's rounding reach).
                if _square_meets_polygon(row, col, polygon, rows):
                    assert raster[row, col], (trial, row, col)
                elif raster[row, col]:
                    assert _square_meets_polygon(row, col, polygon, rows, grow=1e-6)
