"""The simulated truck: a kinematic bicycle on the rear axle whose wheels follow the command
with a lag and at most ``max_steering_rate_deg``, within the acceleration and braking limits,
changing gear only at rest."""

from __future__ import annotations

import dataclasses
import math

from ..config import VehicleConfig
from ..rolling import VehicleState

#: Seconds the steering actuator lags the command (first order).
STEERING_LAG = 0.3


@dataclasses.dataclass
class TruckModel:
    """The truck's true state; :meth:`step` drives it for ``dt`` seconds."""

    vehicle: VehicleConfig
    x: float
    y: float
    yaw: float
    v: float = 0.0  # >= 0, in the gear `direction`
    steering: float = 0.0
    direction: int = 1
    acceleration: float = 0.0  # of the last step (m/s², signed along the direction of travel)
    _wheels_asked: float = 0.0

    @property
    def state(self) -> VehicleState:
        return VehicleState(self.x, self.y, self.yaw, self.v, self.steering, self.direction)

    @property
    def pose(self) -> tuple[float, float, float]:
        return self.x, self.y, self.yaw

    def step(self, dt: float, speed: float, direction: int, steering: float) -> None:
        """Drive ``dt`` seconds towards ``speed`` (m/s, >= 0) in gear ``direction`` with the
        wheels asked to ``steering`` (rad). A gear other than the engaged one brakes to rest
        first; the gear changes there."""
        v = self.vehicle
        limit = math.radians(v.max_steer_deg)
        self._wheels_asked += (max(-limit, min(limit, steering)) - self._wheels_asked) * min(
            1.0, dt / STEERING_LAG
        )
        most = math.radians(v.max_steering_rate_deg) * dt
        self.steering += max(-most, min(most, self._wheels_asked - self.steering))
        if direction != self.direction:
            speed = 0.0
            if self.v <= 1e-9:
                self.direction = direction
        cap = v.max_speed if self.direction > 0 else v.max_reverse_speed
        wanted = (max(0.0, min(cap, speed)) - self.v) / dt
        self.acceleration = max(-v.max_deceleration, min(v.max_acceleration, wanted))
        before = self.v
        self.v = max(0.0, self.v + self.acceleration * dt)
        travelled = self.direction * 0.5 * (before + self.v) * dt
        turned = travelled * math.tan(self.steering) / v.wheelbase
        mid = self.yaw + 0.5 * turned
        self.x += travelled * math.cos(mid)
        self.y += travelled * math.sin(mid)
        self.yaw += turned
