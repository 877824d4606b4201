"""Parallel parking into crafted slots, exactly (5 cm): the planner parks where a slot can be
left, at any heading of the slot on the grid, checked by the independent footprint reference;
and the benchmarks' brute-force escape probe (benchmarks/slot_escape.py), which the reports cite
as the evidence for a parking failure, tells a sealed-in goal from one that can be left."""

import math
import sys

import numpy as np
import pytest

import bevplan
from bevplan import Goal, KinematicConfig, PlannerConfig
from bevplan.maps.tpcap import TPCAP_VEHICLE
from conftest import REPO
from oracles.footprint_reference import ReferenceFootprint

sys.path.insert(0, str(REPO / "benchmarks"))
from slot_escape import escape_distance

RESOLUTION = 0.1
MARGIN = 0.05
Pose = tuple[float, float, float]


def slot_map(
    end_room: float, side_room: float = 0.15, heading: float = 0.0
) -> tuple[np.ndarray, Pose, Pose]:
    """A 32 m square with a parallel-parking slot: the car parked with its rear axle at the
    centre, facing ``heading``; a curb ``side_room`` metres to its left; the cars behind and
    ahead, level with it, ``end_room`` metres from its bumpers; the road open to its right.
    Returns the grid, the parked pose and a start on the road ahead (grid frame, metres)."""
    v = TPCAP_VEHICLE
    y, x = np.mgrid[0:320, 0:320] * RESOLUTION
    centre = 16.0
    c, s = math.cos(heading), math.sin(heading)
    along = (x - centre) * c + (y - centre) * s
    across = -(x - centre) * s + (y - centre) * c
    rear, front = -v.rear_overhang - end_room, v.length - v.rear_overhang + end_room
    curb = v.width / 2 + side_room
    level = (across >= -v.width / 2) & (across < curb)
    grid = (
        ((along > rear - 2) & (along < front + 2) & (across >= curb) & (across < curb + 0.4))
        | ((along > rear - 4) & (along <= rear) & level)
        | ((along >= front) & (along < front + 4) & level)
    )
    ahead, right = front + 2.0, -4.0
    start = (centre + ahead * c - right * s, centre + ahead * s + right * c, heading)
    return grid.astype(np.uint8), (centre, centre, heading), start


def planner_on(grid: np.ndarray, budget: float) -> bevplan.Planner:
    config = PlannerConfig(
        profile="kinematic",
        resolution=RESOLUTION,
        vehicle=TPCAP_VEHICLE,
        max_planning_time=budget,
        kinematic=KinematicConfig(allow_reverse=True, footprint_margin=MARGIN),
    )
    return bevplan.Planner(grid, config)


def park(planner: bevplan.Planner, parked: Pose, start: Pose) -> bevplan.Plan:
    """Into the slot, the goal held within 5 cm of the parked pose (the probe's claim is about
    that pose)."""
    return planner.plan_pose(start, Goal(parked, position_tolerance=0.05))


def assert_parked(grid: np.ndarray, plan: bevplan.Plan) -> None:
    assert plan.ok and plan.trajectory is not None, plan.message
    reference = ReferenceFootprint(grid.astype(bool), RESOLUTION, TPCAP_VEHICLE, MARGIN)
    assert not reference.trajectory_collides(plan.trajectory.poses)
    assert plan.trajectory.cusps >= 1  # in reverse, as a car parks parallel


def test_an_open_map_is_left_at_once() -> None:
    planner = planner_on(np.zeros((300, 300), np.uint8), 1.0)
    assert escape_distance(planner, (15.0, 15.0, 0.3)) >= 1.0


def test_a_slot_with_a_hand_to_spare_at_each_end_seals_the_car_in() -> None:
    grid, parked, start = slot_map(end_room=0.15)
    planner = planner_on(grid, 1.0)
    assert planner.footprint_clearance([parked])[0] > 0.0  # the parked pose itself is free
    assert escape_distance(planner, parked) < 0.3
    plan = park(planner, parked, start)
    # NO_PATH as soon as the goal's tree has searched the finer lattice too, not a TIMEOUT
    # after growing the start's tree for the whole budget.
    assert plan.status == bevplan.Status.NO_PATH, plan.message
    assert "back from the goal expanded every bin it reached" in plan.message
    assert "the goal is sealed in under these limits" in plan.message


@pytest.mark.parametrize("end_room", [0.6, 0.8, 1.5])
def test_a_slot_that_can_be_left_is_parked_in(end_room: float) -> None:
    grid, parked, start = slot_map(end_room)
    planner = planner_on(grid, 5.0)
    assert escape_distance(planner, parked) >= 1.0
    assert_parked(grid, park(planner, parked, start))


def test_slots_at_any_heading_are_parked_in() -> None:
    # 0.75-1.2 m to spare at each end, 0.12-0.3 m beside the curb: the raster of a slot at an
    # angle to the grid loses up to a cell diagonal at every edge. (The coarse lattice alone
    # times out on 2 of these 16.)
    rng = np.random.default_rng(8)
    for _ in range(16):
        end_room, side_room = rng.uniform(0.75, 1.2), rng.uniform(0.12, 0.3)
        grid, parked, start = slot_map(end_room, side_room, rng.uniform(-math.pi, math.pi))
        assert_parked(grid, park(planner_on(grid, 5.0), parked, start))
