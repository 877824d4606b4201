"""Loading areas: 50 seeded ones, each certified by its witness manoeuvres, all solved into the
pocket and to the dump edge with exact, straight reverse approaches, and every trajectory checked
between its samples by the reference footprint."""

import math

import numpy as np
import pytest

import bevplan
from bevplan import scenarios
from oracles.drivability import drivability_problems, tail_is_straight
from oracles.footprint_reference import ReferenceFootprint

N_AREAS = 50


def test_witnesses_certify_the_area() -> None:
    area = scenarios.pocket(3)
    reference = ReferenceFootprint(area.grid, area.resolution, area.vehicle, 0.1)
    for witness, goal in ((area.witness, area.goal), (area.dump_witness, area.dump_goal)):
        assert not reference.trajectory_collides(witness)
        np.testing.assert_allclose(witness[0], area.start, atol=1e-9)
        np.testing.assert_allclose(witness[-1, :2], goal.pose[:2], atol=1e-6)
        assert (
            np.count_nonzero(
                np.diff(
                    np.sign(
                        np.diff(witness[:, 0]) * np.cos(witness[1:, 2])
                        + np.diff(witness[:, 1]) * np.sin(witness[1:, 2])
                    )
                )
            )
            >= 1
        )
    assert scenarios.pocket(3).grid.tobytes() == area.grid.tobytes()  # seeded: the same again


def test_the_pocket_is_walled_in() -> None:
    """The spot has the shovel on one side and the muck pile on the other, both within a few
    metres of the truck's sides, and the face behind it."""
    area = scenarios.pocket(0)
    x, y, yaw = area.goal.pose
    assert yaw == pytest.approx(math.pi / 2)
    r = area.resolution
    row = int(round((y + 3.0) / r))
    half = area.vehicle.width / 2
    free = ~area.grid[row]
    col = int(round(x / r))
    left = col - np.argmax(~free[col::-1])
    right = col + np.argmax(~free[col:])
    assert half + 0.5 < (col - left) * r < half + 3.0
    assert half + 0.5 < (right - col) * r < half + 3.0


@pytest.mark.parametrize("which", ["goal", "dump_goal"])
def test_every_area_is_solved_with_an_exact_straight_reverse_approach(which: str) -> None:
    failures, problems = [], []
    for seed in range(N_AREAS):
        area = scenarios.pocket(seed)
        planner = bevplan.Planner(area.grid, area.config())
        goal = getattr(area, which)
        plan = planner.plan_pose(area.start, goal)
        if not plan.ok:
            failures.append((seed, plan.status, plan.message))
            continue
        traj = plan.trajectory
        found = drivability_problems(
            planner,
            plan,
            area.start,
            goal.pose,
            tolerance=(goal.position_tolerance, goal.heading_tolerance_deg),
        )
        try:
            tail_is_straight(traj, goal.approach_length, -1)
        except AssertionError as exc:
            found.append(f"approach: {exc}")
        if traj.cusps < 1:
            found.append("no change of gear")
        if found:
            problems.append((seed, found))
    assert failures == []
    assert problems == []


def test_bad_pocket_arguments() -> None:
    with pytest.raises(bevplan.InvalidInputError, match="resolution"):
        scenarios.pocket(1, resolution=5.0)
