"""A trajectory in time: the speed profile the vehicle's limits allow (the C++
``bevplan::time_parameterize``), put on a :class:`Trajectory`."""

from __future__ import annotations

import math

import numpy as np

from .. import _core
from ..config import VehicleConfig
from ..trajectory import Trajectory, arc_length


def time_parameterize(
    trajectory: Trajectory, vehicle: VehicleConfig, stop_to_steer_above: float = math.inf
) -> Trajectory:
    """``trajectory`` with ``t``, ``v`` and ``steering``: it starts and ends at rest, keeps to
    the speed, acceleration, lateral-acceleration and steering-rate limits, and stands still to
    change gear (gear_change_time). Where the wheels must turn more than ``stop_to_steer_above``
    radians between two samples it stops to steer in place; by default it slows down instead.

    The timed trajectory's ``curvature`` is the one its wheels drive, tan(steering) / wheelbase,
    so that the two fields never disagree: where the truck crawls through a curvature jump or
    turns its wheels standing at a cusp, both say where the wheels are, within the steering
    rate from one sample to the next."""
    if len(trajectory) == 0:
        return trajectory
    poses, direction, t, v, steering, _source, _time, _stops = _core.time_parameterize(
        trajectory.poses,
        trajectory.direction.astype(np.int32),
        vehicle.to_core(),
        stop_to_steer_above,
    )
    x, y = poses[:, 0].copy(), poses[:, 1].copy()
    return Trajectory(
        x=x,
        y=y,
        yaw=poses[:, 2].copy(),
        curvature=np.tan(steering) / vehicle.wheelbase,
        s=arc_length(x, y),
        direction=direction.astype(np.int8),
        t=t,
        v=v,
        steering=steering,
    )
