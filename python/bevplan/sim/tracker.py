"""A path tracker of the kind vehicle stacks use: rear-wheel feedback with curvature
feed-forward for the wheels, and the trajectory's speed profile (in time, corrected by how far
ahead or behind the truck is) for the speed; forward and reverse alike, gear changes at the
trajectory's cusps."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..angles import wrap
from ..config import VehicleConfig
from ..trajectory import Trajectory
from .truck import STEERING_LAG, TruckModel

#: Samples before and after the one due now among which the truck's nearest is looked for:
#: far back, since a truck that waited (at a cusp, for its wheels) is behind the schedule.
BEHIND, AHEAD = 600, 80


@dataclasses.dataclass(frozen=True)
class Command:
    speed: float  # m/s, >= 0
    direction: int
    steering: float  # rad
    lateral_error: float  # m, + left of the trajectory


@dataclasses.dataclass(frozen=True)
class RearWheelFeedback:
    """Rear-wheel feedback (Samson's law): wheel angle = atan(L * (kappa cos(e_yaw) / (1 -
    kappa e) - k_yaw sign(v) e_yaw - k_lateral e sinc(e_yaw))), kappa read a lag ahead. Its
    error dynamics along the path, e'' + k_yaw e' + k_lateral e = 0, hold in reverse too."""

    vehicle: VehicleConfig
    k_lateral: float = 0.1  # 1/m²: a 20 m wavelength
    k_yaw: float = 0.6  # 1/m: about critically damped
    k_speed: float = 0.5  # 1/s on the along-track error

    def command(self, trajectory: Trajectory | None, truck: TruckModel, now: float) -> Command:
        if (
            trajectory is None
            or trajectory.t is None
            or trajectory.v is None
            or len(trajectory) < 1
        ):
            return Command(0.0, truck.direction, truck.steering, 0.0)
        t, v = trajectory.t, trajectory.v
        due = int(np.clip(np.searchsorted(t, now, side="right") - 1, 0, len(t) - 1))
        gear = int(trajectory.direction[min(due + 1, len(t) - 1)])
        lo, hi = max(0, due - BEHIND), min(len(t), due + AHEAD + 1)
        same = np.flatnonzero(trajectory.direction[lo:hi] == truck.direction) + lo
        if len(same) == 0:
            same = np.arange(lo, hi)
        dx, dy = trajectory.x[same] - truck.x, trajectory.y[same] - truck.y
        near = int(same[np.argmin(dx * dx + dy * dy)])
        yaw_ref = trajectory.yaw[near]
        lateral = -(truck.x - trajectory.x[near]) * math.sin(yaw_ref) + (
            truck.y - trajectory.y[near]
        ) * math.cos(yaw_ref)
        along = float(trajectory.s[due] - trajectory.s[near])  # > 0: behind schedule
        speed_ref = float(np.interp(now, t, v))
        # Catching up with the schedule, but never faster than the profile allows where the
        # truck is: its speed there is capped for the curvature and the steering rate.
        allowed = float(v[near : near + 15].max())  # the next metre or so (stands included)
        speed = max(0.0, min(speed_ref + self.k_speed * along, allowed))
        if gear != truck.direction:
            speed = 0.0
        if speed_ref <= 1e-6 and along <= 0.05:
            speed = 0.0
        preview = trajectory.s[near] + max(truck.v, 0.3) * STEERING_LAG
        k_ahead = float(np.interp(preview, trajectory.s[near:hi], trajectory.curvature[near:hi]))
        e_yaw = float(wrap(truck.yaw - yaw_ref))
        sinc = math.sin(e_yaw) / e_yaw if abs(e_yaw) > 1e-6 else 1.0
        feed = k_ahead * math.cos(e_yaw) / max(0.2, 1.0 - k_ahead * lateral)
        rate = feed - self.k_yaw * truck.direction * e_yaw - self.k_lateral * lateral * sinc
        steering = math.atan(self.vehicle.wheelbase * rate)
        if speed <= 1e-6 and truck.v <= 0.05 and trajectory.steering is not None:
            # Standing (a cusp, a start): the wheels turn as the trajectory turns them, in time.
            steering = float(np.interp(now + STEERING_LAG, t, trajectory.steering))
        return Command(speed, gear, steering, float(lateral))


@dataclasses.dataclass(frozen=True)
class PurePursuit:
    """Pure pursuit on the rear axle: the wheels steer the arc through a point ``lookahead``
    metres ahead on the trajectory (at least ``min_lookahead``, growing with speed), in
    reverse towards a point behind; the speed as :class:`RearWheelFeedback` sets it."""

    vehicle: VehicleConfig
    lookahead_time: float = 1.5  # s
    min_lookahead: float = 4.0  # m

    def command(self, trajectory: Trajectory | None, truck: TruckModel, now: float) -> Command:
        base = RearWheelFeedback(self.vehicle).command(trajectory, truck, now)
        if trajectory is None or len(trajectory) < 2 or base.speed <= 1e-6:
            return base
        dx, dy = trajectory.x - truck.x, trajectory.y - truck.y
        same = trajectory.direction == truck.direction
        near = int(np.argmin(np.where(same, dx * dx + dy * dy, np.inf)))
        reach = max(self.min_lookahead, truck.v * self.lookahead_time)
        ahead = near + int(np.searchsorted(trajectory.s[near:], trajectory.s[near] + reach))
        ahead = min(ahead, len(trajectory) - 1)
        while ahead > near and trajectory.direction[ahead] != truck.direction:
            ahead -= 1  # not past the next cusp
        px, py = float(trajectory.x[ahead]), float(trajectory.y[ahead])
        short = float(trajectory.s[near] + reach - trajectory.s[ahead])
        if short > 0:  # the path ends (or turns back) sooner: on along its last heading
            yaw = float(trajectory.yaw[ahead]) + (math.pi if truck.direction < 0 else 0.0)
            px, py = px + short * math.cos(yaw), py + short * math.sin(yaw)
        heading = truck.yaw + (math.pi if truck.direction < 0 else 0.0)
        alpha = math.atan2(py - truck.y, px - truck.x) - heading
        distance = max(1e-6, math.hypot(px - truck.x, py - truck.y))
        curvature = 2.0 * math.sin(alpha) / distance * truck.direction
        steering = math.atan(self.vehicle.wheelbase * curvature)
        return Command(base.speed, base.direction, steering, base.lateral_error)
