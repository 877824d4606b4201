"""What the manoeuvring scenarios share: the resolutions they are drawn at, and the planner
configuration they are made for."""

from __future__ import annotations

from typing import Any

from .._checks import is_real, shown
from .._core import InvalidInputError
from ..config import KinematicConfig, PlannerConfig, Profile, VehicleConfig


def check_resolution(resolution: float) -> float:
    """``resolution`` as a float, or an InvalidInputError unless it is in [0.02, 0.5] m."""
    if not (is_real(resolution) and 0.02 <= float(resolution) <= 0.5):
        raise InvalidInputError(f"resolution must be in [0.02, 0.5] m, got {shown(resolution)}")
    return float(resolution)


def reversing_config(resolution: float, vehicle: VehicleConfig, **kinematic: Any) -> PlannerConfig:
    """The kinematic profile for ``vehicle`` at ``resolution``, reverse allowed, with any other
    kinematic settings given."""
    return PlannerConfig(
        profile=Profile.KINEMATIC,
        resolution=resolution,
        vehicle=vehicle,
        kinematic=KinematicConfig(allow_reverse=True, **kinematic),
    )
