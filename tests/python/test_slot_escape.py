"""Parallel parking into crafted slots, exactly (5 cm): the planner parks where a slot can be
left, checked by the independent footprint reference; and the benchmarks' brute-force escape
probe (benchmarks/slot_escape.py), which the reports cite as the evidence for a parking failure,
tells a sealed-in goal from one that can be left."""

import sys

import numpy as np
import pytest

import bevplan
from bevplan import Goal, KinematicConfig, PlannerConfig
from bevplan.maps.tpcap import TPCAP_VEHICLE
from conftest import REPO
from footprint_reference import ReferenceFootprint

sys.path.insert(0, str(REPO / "benchmarks"))
from slot_escape import escape_distance

RESOLUTION = 0.1
SIDE_ROOM = 0.15  # metres between the car's side and the curb


def slot_map(end_room: float) -> tuple[np.ndarray, tuple[float, float, float]]:
    """A 30 m square with a parallel-parking slot along x open to the road below: a curb above
    the parked car and walls ``end_room`` metres beyond its rear and front. Returns the grid and
    the parked pose of the rear axle (grid frame, metres)."""
    grid = np.zeros((300, 300), np.uint8)
    v = TPCAP_VEHICLE
    x, y = 12.0, 20.0
    rear, front = x - v.rear_overhang - end_room, x + v.length - v.rear_overhang + end_room
    curb = y + v.width / 2 + SIDE_ROOM

    def cell(metres: float) -> int:  # the cell whose centre lies at or beyond `metres`
        return int(np.ceil(metres / RESOLUTION - 0.5))

    grid[cell(curb) : cell(curb) + 3, cell(rear) - 20 : cell(front) + 20] = 1  # curb
    below = cell(y - v.width / 2)  # the parked cars are level with the car, as in TPCAP
    grid[below : cell(curb), cell(rear) - 20 : cell(rear)] = 1  # the car behind
    grid[below : cell(curb), cell(front) + 1 : cell(front) + 20] = 1  # the car ahead
    return grid, (x, y, 0.0)


def planner_on(grid: np.ndarray, budget: float) -> bevplan.Planner:
    config = PlannerConfig(
        profile="kinematic",
        resolution=RESOLUTION,
        vehicle=TPCAP_VEHICLE,
        max_planning_time=budget,
        kinematic=KinematicConfig(allow_reverse=True, footprint_margin=0.05),
    )
    return bevplan.Planner(grid, config)


def park(planner: bevplan.Planner, parked: tuple[float, float, float]) -> bevplan.Plan:
    """From the road below and ahead into the slot, the goal held within 5 cm of the parked
    pose (the probe's claim is about that pose)."""
    start = (parked[0] + 6.0, parked[1] - 4.0, 0.0)
    return planner.plan_pose(start, Goal(parked, position_tolerance=0.05))


def test_an_open_map_is_left_at_once() -> None:
    planner = planner_on(np.zeros((300, 300), np.uint8), 1.0)
    assert escape_distance(planner, (15.0, 15.0, 0.3)) >= 1.0


def test_a_slot_a_car_length_and_a_hand_long_seals_the_car_in() -> None:
    grid, parked = slot_map(end_room=0.15)
    planner = planner_on(grid, 1.0)
    assert planner.footprint_clearance([parked])[0] > 0.0  # the parked pose itself is free
    assert escape_distance(planner, parked) < 0.3
    assert not park(planner, parked).ok


@pytest.mark.parametrize("end_room", [0.6, 0.8, 1.5])
def test_a_slot_that_can_be_left_is_parked_in(end_room: float) -> None:
    grid, parked = slot_map(end_room)
    planner = planner_on(grid, 5.0)
    assert escape_distance(planner, parked) >= 1.0
    plan = park(planner, parked)
    assert plan.ok and plan.trajectory is not None, plan.message
    reference = ReferenceFootprint(grid.astype(bool), RESOLUTION, TPCAP_VEHICLE, 0.05)
    assert not reference.trajectory_collides(plan.trajectory.poses)
    assert plan.trajectory.cusps >= 1  # in reverse, as a car parks parallel
