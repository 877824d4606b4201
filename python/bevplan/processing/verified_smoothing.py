"""Smoothing that keeps a kinematic path drivable. Each forward/reverse segment is cut into
stretches of a few turning radii (the straight approach onto the goal kept as it is), and each
stretch is a B-spline verified on its own: curvature within 1/R, the footprint collision-free
along the continuous motion, heading continuous. A stretch that fails is fitted again with less
smoothing, then in two pieces cut where the search's curvature jumps, and finally kept as the
search drove it. The joined trajectory is verified whole (the stretches' joins, end poses and
approach too) before it is returned; else the raw path is."""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from .. import _core
from ..angles import wrap
from ..trajectory import Trajectory, arc_length
from .smoothing import bspline, factors

#: Largest gap between checked samples (m), as the footprint definition requires.
CHECK_SPACING = 0.1
#: Samples are laid this far apart so that no gap exceeds CHECK_SPACING.
SAMPLE_SPACING = 0.08
#: Relative slack on the curvature limit (numerical noise of the samples).
CURVATURE_SLACK = 1e-4
#: Smoothing factors tried before interpolation (see smoothing.factors).
RETRIES = 4
#: Samples pinned at either end of a stretch (smoothing.bspline): three fix its end position,
#: heading and curvature, so that neighbouring stretches meet without a kink.
PINNED = 3
#: Their weight: the curve passes within sqrt(s) / END_WEIGHT of them.
END_WEIGHT = 1.0e6
#: Straight runs at least this long are where stretches are preferably cut.
STRAIGHT_SAMPLES = 8
#: A stretch no factor verifies is cut in two at most this many times deep (MAX_SPLITS = 3:
#: eight pieces), each cut at least SPLIT_MARGIN samples from either end, so that each piece
#: holds at least the PINNED samples (a piece too short to fit is the search's).
MAX_SPLITS = 3
SPLIT_MARGIN = PINNED - 1
#: Stretches are about this many turning radii long. One smoothing factor for a whole path
#: rarely suits all its turns, since the smoothing spline's curvature is not monotone in s; a
#: stretch this long holds a turn or two, so a factor is found for each, and FITPACK's time,
#: which grows faster than the points it fits, stays small.
STRETCH_RADII = 2.0

Collides = Callable[[NDArray[np.float64]], NDArray[np.bool_]]


@dataclasses.dataclass(frozen=True)
class Endpoints:
    """Where the trajectory must start and end, how closely, and its straight approach."""

    start: tuple[float, float, float]
    goal: tuple[float, float, float]
    position_tolerance: float
    heading_tolerance: float  # radians
    approach_length: float = 0.0
    approach_direction: int = 1
    longitudinal_tolerance: float | None = None  # m, along the goal heading
    lateral_tolerance: float | None = None  # m, across it


def end_problem(traj: Trajectory, goal: Endpoints) -> str | None:
    """Why the trajectory's last pose misses the goal's tolerances, or None."""
    gx, gy, gyaw = goal.goal
    dx, dy = traj.x[-1] - gx, traj.y[-1] - gy
    if (
        math.hypot(dx, dy) > goal.position_tolerance + 1e-9
        or abs(wrap(traj.yaw[-1] - gyaw)) > goal.heading_tolerance + 1e-9
    ):
        return "the trajectory does not end at the goal pose"
    along = dx * math.cos(gyaw) + dy * math.sin(gyaw)
    across = -dx * math.sin(gyaw) + dy * math.cos(gyaw)
    for offset, tolerance, name in (
        (along, goal.longitudinal_tolerance, "longitudinal"),
        (across, goal.lateral_tolerance, "lateral"),
    ):
        if tolerance is not None and abs(offset) > tolerance + 1e-9:
            return f"the trajectory ends {abs(offset):.3f} m off the goal, {name}ly"
    return None


#: Slack (m) on the straightness and length of the approach: numerical noise of the samples.
APPROACH_SLACK = 1e-6
#: How far (m, and rad) the trajectory may begin from the start pose; a stretch's ends may
#: turn this far from the search's headings there.
START_TOLERANCE = 1e-3


def segments(direction: NDArray[np.int8]) -> list[slice]:
    """Index ranges of constant direction; neighbouring ranges share the cusp sample."""
    cuts = np.flatnonzero(np.diff(direction) != 0) + 1
    bounds = [0, *cuts.tolist(), len(direction)]
    return [
        slice(max(a - 1, 0) if i else a, b) for i, (a, b) in enumerate(zip(bounds[:-1], bounds[1:]))
    ]


def approach_start_index(traj: Trajectory, length: float) -> int:
    """Index of the sample where the last ``length`` metres begin."""
    return int(min(np.searchsorted(traj.s, traj.s[-1] - length - APPROACH_SLACK), len(traj) - 1))


def approach_problem(traj: Trajectory, goal: Endpoints) -> str | None:
    """None when the trajectory ends with the straight approach the goal asks for."""
    if goal.approach_length <= 0:
        return None
    first = approach_start_index(traj, goal.approach_length)
    if traj.s[-1] - traj.s[first] < goal.approach_length - 1e-3:
        return "the trajectory is shorter than the approach"
    # The samples from the approach start on: one direction, on the line through the last one.
    part = slice(first, len(traj))
    if np.any(traj.direction[part][1:] != goal.approach_direction):
        return "the approach is not driven in the asked direction"
    heading = traj.yaw[-1] + (np.pi if goal.approach_direction < 0 else 0.0)
    offsets = -(traj.x[part] - traj.x[-1]) * math.sin(heading) + (
        traj.y[part] - traj.y[-1]
    ) * math.cos(heading)
    # The first sample joins the approach to what comes before: its heading is that curve's.
    turns = np.abs(wrap(traj.yaw[first + 1 :] - traj.yaw[-1]))
    if np.abs(offsets).max() > APPROACH_SLACK or (len(turns) and turns.max() > 1e-6):
        return f"the approach bends ({np.abs(offsets).max():.2e} m off its line)"
    return None


def shape_problem(traj: Trajectory, max_curvature: float) -> str | None:
    """None when the samples are close enough, within the curvature limit (as reported and as
    the samples themselves bend) and without a heading jump; else the first problem (the core's
    ``shape_problem``, which releases the GIL)."""
    limits = _core.ShapeLimits(max_curvature, CHECK_SPACING, CURVATURE_SLACK)
    return _core.shape_problem(traj.poses, traj.curvature, traj.direction, limits)


def ends_problem(piece: Trajectory, raw: Trajectory, part: slice) -> str | None:
    """None when the fitted stretch begins and ends in the search's headings there: where the
    search's curvature changes among the pinned samples, the spline's end tangent can miss it,
    and a neighbour (or the start pose) would meet it at a kink."""
    for end in (0, -1):
        off = abs(float(wrap(piece.yaw[end] - raw.yaw[part][end])))
        if off > START_TOLERANCE:
            return f"its {'first' if end == 0 else 'last'} heading is {off:.2e} rad off the path's"
    return None


def collision_problem(traj: Trajectory, collides: Collides) -> str | None:
    hits = collides(traj.poses)
    return f"footprint collides at or after {int(hits.sum())} samples" if hits.any() else None


def check(
    traj: Trajectory, collides: Collides, max_curvature: float, goal: Endpoints
) -> str | None:
    """None when the trajectory is drivable, else the first reason it is not."""
    if len(traj) == 0:
        return "empty trajectory"
    reason = shape_problem(traj, max_curvature)
    if reason is not None:
        return reason
    sx, sy, syaw = goal.start
    if (
        math.hypot(traj.x[0] - sx, traj.y[0] - sy) > START_TOLERANCE
        or abs(wrap(traj.yaw[0] - syaw)) > START_TOLERANCE
    ):
        return "the trajectory does not start at the start pose"
    reason = end_problem(traj, goal) or approach_problem(traj, goal)
    if reason is not None:
        return reason
    return collision_problem(traj, collides)


def _smooth_segment(
    x: NDArray[np.float64], y: NDArray[np.float64], direction: int, smoothing: float
) -> Trajectory | None:
    """One forward or reverse stretch as a cubic B-spline with PINNED samples pinned at either
    end; None when too short."""
    keep = np.concatenate([[True], np.hypot(np.diff(x), np.diff(y)) > 1e-9])
    x, y = x[keep], y[keep]
    if len(x) < 6:
        return None
    geometric = bspline(
        np.column_stack([x, y]),
        smoothing,
        SAMPLE_SPACING,
        pinned=PINNED,
        end_weight=END_WEIGHT,
        minimum_samples=4,
    )
    px = geometric.x
    if direction > 0:
        return dataclasses.replace(geometric, direction=np.ones(len(px), dtype=np.int8))
    # Reversing: the body faces against the direction of travel, and the steering curvature
    # (yaw change per signed metre) is minus the path's.
    return dataclasses.replace(
        geometric,
        yaw=np.asarray(wrap(geometric.yaw + np.pi)),
        curvature=-geometric.curvature,
        direction=np.full(len(px), -1, dtype=np.int8),
    )


def _slice(traj: Trajectory, part: slice) -> Trajectory:
    return Trajectory(
        x=traj.x[part],
        y=traj.y[part],
        yaw=traj.yaw[part],
        curvature=traj.curvature[part],
        s=traj.s[part],
        direction=traj.direction[part],
    )


def _join(parts: list[Trajectory]) -> Trajectory:
    """Consecutive pieces that share their end samples, as one trajectory."""
    first = parts[0]
    columns = {name: [getattr(first, name)] for name in ("x", "y", "yaw", "curvature", "direction")}
    for piece in parts[1:]:
        for name in columns:
            columns[name].append(getattr(piece, name)[1:])  # the shared sample once
    x, y = np.concatenate(columns["x"]), np.concatenate(columns["y"])
    return Trajectory(
        x=x,
        y=y,
        yaw=np.concatenate(columns["yaw"]),
        curvature=np.concatenate(columns["curvature"]),
        s=arc_length(x, y),
        direction=np.concatenate(columns["direction"]).astype(np.int8),
    )


def straight_middles(raw: Trajectory, first: int, last: int) -> NDArray[np.int64]:
    """The middle sample of each straight run of raw[first:last + 1] of at least
    STRAIGHT_SAMPLES samples."""
    straight = np.abs(raw.curvature[first : last + 1]) == 0.0
    edges = np.flatnonzero(np.diff(np.concatenate([[0], straight.astype(np.int8), [0]])))
    begins, ends = edges[::2], edges[1::2]
    long = ends - begins >= STRAIGHT_SAMPLES
    return np.asarray((begins[long] + ends[long] - 1) // 2 + first, dtype=np.int64)


def cut_points(raw: Trajectory, first: int, last: int, length: float) -> list[int]:
    """Where one gear's samples first..last are cut: about every ``length`` metres, each cut
    moved to the middle of the nearest straight run within half a stretch, where the pinned
    samples on either side fix the same heading."""
    span = float(raw.s[last] - raw.s[first])
    count = max(1, round(span / length))
    middles = straight_middles(raw, first, last)
    cuts = [first]
    for target in raw.s[first] + span * np.arange(1, count) / count:
        cut = int(np.searchsorted(raw.s[first : last + 1], target)) + first
        if len(middles):
            nearest = int(middles[np.argmin(np.abs(raw.s[middles] - target))])
            if abs(raw.s[nearest] - target) < length / 2:
                cut = nearest
        if raw.s[cut] - raw.s[cuts[-1]] >= length / 4 and raw.s[last] - raw.s[cut] >= length / 4:
            cuts.append(cut)
    return [*cuts, last] if last > first else cuts


def stretches(
    raw: Trajectory, length: float, approach_length: float = 0.0
) -> list[tuple[slice, bool]]:
    """Index ranges, each with whether it is to be fitted: each gear's segment cut into
    stretches of about ``length`` metres (cut_points), then the last ``approach_length``
    metres, kept. Neighbouring ranges share the sample at their cut."""
    end = len(raw)
    if approach_length > 0:
        end = approach_start_index(raw, approach_length) + 1
    parts: list[tuple[slice, bool]] = []
    for part in segments(raw.direction[:end]):
        cuts = cut_points(raw, part.start, part.stop - 1, length)
        parts += [(slice(a, b + 1), True) for a, b in zip(cuts[:-1], cuts[1:])]
    if end < len(raw):
        parts.append((slice(end - 1, len(raw)), False))
    return parts


@dataclasses.dataclass(frozen=True)
class Stretch:
    """One stretch as it is returned: smoothed with ``factor``, or as the search drove it
    (``factor`` None) because it is too short to fit, it is the approach, or every fit failed
    (``kept``). ``failures`` say why each fit that was refused failed."""

    trajectory: Trajectory
    factor: float | None
    failures: tuple[str, ...] = ()
    kept: bool = False


class TimedOut(Exception):
    """The deadline passed, or the query was cancelled, before the smoothing was done."""


def _never() -> bool:
    return False


def largest_curvature_jump(raw: Trajectory, part: slice) -> int | None:
    """The sample of ``raw[part]`` where the search's curvature jumps most (a sample's
    curvature is that of the motion arriving at it), at least SPLIT_MARGIN from either end;
    None without a jump there."""
    first, last = part.start + SPLIT_MARGIN, part.stop - 1 - SPLIT_MARGIN
    if last < first:
        return None
    jumps = np.abs(np.diff(raw.curvature[first : last + 2]))
    best = int(np.argmax(jumps))
    return first + best if jumps[best] > 0 else None


def fit_stretch(
    raw: Trajectory,
    part: slice,
    smoothing: float,
    collides: Collides,
    max_curvature: float,
    deadline: float,
    splits: int = MAX_SPLITS,
    cancelled: Callable[[], bool] = _never,
) -> list[Stretch]:
    """The smoothest B-spline of ``raw[part]`` (one gear) that passes the checks a stretch can
    pass alone (shape and collisions). When none does, the stretch is cut where the search's
    curvature jumps most and each half fitted alike (``splits`` times deep): a spline through
    such a jump overshoots the curvature on either side of it, while at the cut the samples
    pinned on either side are the search's, whose jump is drivable. Finally the stretch as
    the search drove it."""
    direction = int(raw.direction[part][-1])
    where = f"{raw.s[part][0]:.1f}-{raw.s[part][-1]:.1f} m"
    failures: list[str] = []
    for factor in factors(smoothing, RETRIES):
        if time.perf_counter() > deadline or cancelled():
            raise TimedOut
        piece = _smooth_segment(raw.x[part], raw.y[part], direction, factor)
        if piece is None:
            return [Stretch(_slice(raw, part), None)]
        reason = (
            shape_problem(piece, max_curvature)
            or ends_problem(piece, raw, part)
            or collision_problem(piece, collides)
        )
        if reason is None:
            return [Stretch(piece, factor, tuple(failures))]
        failures.append(f"{where}, s={factor:g}: {reason}")
    cut = largest_curvature_jump(raw, part) if splits > 0 else None
    if cut is None:
        return [Stretch(_slice(raw, part), None, tuple(failures), kept=True)]
    halves = [
        fit_stretch(raw, half, smoothing, collides, max_curvature, deadline, splits - 1, cancelled)
        for half in (slice(part.start, cut + 1), slice(cut, part.stop))
    ]
    # The whole stretch's failures are told before those of its pieces.
    first = halves[0][0]
    halves[0][0] = dataclasses.replace(first, failures=(*failures, *first.failures))
    return halves[0] + halves[1]


@dataclasses.dataclass(frozen=True)
class DrivableResult:
    """``source`` is "smoothed" (every stretch that could be fitted was), "partly smoothed"
    (some stretches kept as the search drove them), "raw" (the raw path, after the joined
    trajectory failed verification or no stretch was smoothed) or "none"; ``smoothing_factor``
    is the smallest factor a stretch was fitted with (None for the raw path)."""

    trajectory: Trajectory | None
    smoothing_factor: float | None
    source: str
    attempts: list[str]  # why each rejected candidate failed
    timed_out: bool = False


def make_drivable(
    raw: Trajectory,
    smoothing: float,
    collides: Collides,
    max_curvature: float,
    goal: Endpoints,
    deadline: float,
    cancelled: Callable[[], bool] = _never,
) -> DrivableResult:
    """The raw kinematic path smoothed stretch by stretch as far as verification allows, then
    verified whole; the raw path (feasible by construction, and verified too) when that fails.
    Past ``deadline`` (time.perf_counter), or once ``cancelled()``, it gives up: ``timed_out``."""
    length = STRETCH_RADII / max_curvature
    try:
        pieces = [
            piece
            for part, fitted in stretches(raw, length, goal.approach_length)
            for piece in (
                fit_stretch(
                    raw, part, smoothing, collides, max_curvature, deadline, cancelled=cancelled
                )
                if fitted
                else [Stretch(_slice(raw, part), None)]
            )
        ]
    except TimedOut:
        return DrivableResult(None, None, "none", [], timed_out=True)
    attempts = [failure for piece in pieces for failure in piece.failures]
    factors_used = [piece.factor for piece in pieces if piece.factor is not None]
    if factors_used:
        candidate = _join([piece.trajectory for piece in pieces])
        reason = check(candidate, collides, max_curvature, goal)
        if reason is None:
            source = "partly smoothed" if any(piece.kept for piece in pieces) else "smoothed"
            return DrivableResult(candidate, min(factors_used), source, attempts)
        attempts.append(f"joined: {reason}")
    reason = check(raw, collides, max_curvature, goal)
    if reason is not None:  # the search guarantees the raw path; this guards the guarantee
        attempts.append(f"raw: {reason}")
        return DrivableResult(None, None, "none", attempts)
    return DrivableResult(raw, None, "raw", attempts)
