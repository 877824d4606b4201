"""How far a body can wiggle away from a pose: a brute-force probe, independent of the search, of
whether a failed query's end is sealed in.

From the pose, sequences of runs alternating forward and reverse are tried breadth first, each
run at full lock either way, half lock either way or straight, driven in STEP metre steps until
the footprint touches an obstacle cell centre (the planner's own margin) or RUN_LIMIT is driven;
poses are merged on a lattice of MERGE_POSITION x MERGE_HEADING. The check is pointwise at STEP,
more permissive than the planner's continuous one, and a run may be as short as MIN_RUN (the
planner's runs are at least min_segment_length): evidence, not proof, that an end the probe
cannot leave is sealed in for the search too (the probe steers at LOCKS, not at the search's own
angles)."""

from __future__ import annotations

import math

import numpy as np

import bevplan
from bevplan.processing.arcs import drive_segments

#: Metres between the poses checked along a run.
STEP = 0.01
#: Shortest run the probe keeps (a shorter one is a touch, not a move).
MIN_RUN = 0.02
#: Longest run: past it the body is out in the open.
RUN_LIMIT = 3.0
#: Lattice on which the poses reached are merged (m, rad).
MERGE_POSITION = 0.02
MERGE_HEADING = math.radians(0.5)
#: Shares of full lock tried on each run.
LOCKS = (-1.0, -0.5, 0.0, 0.5, 1.0)
#: Runs in a sequence, at most.
RUNS = 15
#: The distance past which the probe stops: the body is out of whatever held it.
ENOUGH = 1.0

Pose = tuple[float, float, float]


def drive_to_contact(
    planner: bevplan.Planner, pose: Pose, curvature: float, direction: int
) -> tuple[Pose, float]:
    """The last free pose of a run from ``pose`` (free itself) and the metres driven to it."""
    poses = drive_segments(pose, [(curvature, direction * RUN_LIMIT)], STEP)
    touching = np.flatnonzero(planner.footprint_clearance(poses) <= 0.0)
    last = int(touching[0]) - 1 if len(touching) else len(poses) - 1
    x, y, yaw = poses[last]
    return (float(x), float(y), float(yaw)), last * STEP


def escape_distance(
    planner: bevplan.Planner, pose: Pose, enough: float = ENOUGH, runs: int = RUNS
) -> float:
    """The farthest (m, stopping once past ``enough``) the rear axle gets from ``pose`` in up to
    ``runs`` runs. ``planner`` is a kinematic Planner on the query's grid, vehicle
    and footprint margin."""
    kmax = 1.0 / planner.config.vehicle.min_turning_radius
    seen: set[tuple[int, int, int]] = set()
    frontier: list[tuple[Pose, int]] = [(pose, 0)]
    farthest = 0.0
    for _ in range(runs):
        reached: list[tuple[Pose, int]] = []
        for at, last_direction in frontier:
            for direction in (1, -1):
                if direction == last_direction:
                    continue
                for lock in LOCKS:
                    end, driven = drive_to_contact(planner, at, lock * kmax, direction)
                    key = (
                        round(end[0] / MERGE_POSITION),
                        round(end[1] / MERGE_POSITION),
                        round(end[2] / MERGE_HEADING),
                    )
                    if driven < MIN_RUN or key in seen:
                        continue
                    seen.add(key)
                    reached.append((end, direction))
                    farthest = max(farthest, math.dist(end[:2], pose[:2]))
                    if farthest >= enough:
                        return farthest
        frontier = reached
    return farthest
