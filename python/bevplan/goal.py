"""Where and how the truck must arrive: :class:`Goal`."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from numbers import Real

from . import _core
from ._checks import as_pose, config_float, shown
from ._core import InvalidConfigError

_TOLERANCES = (
    "position_tolerance",
    "heading_tolerance_deg",
    "longitudinal_tolerance",
    "lateral_tolerance",
)


@dataclasses.dataclass(frozen=True)
class Goal:
    """A goal pose (grid-frame x, y in metres, yaw in radians) with how closely to reach it and
    an optional straight approach.

    ``position_tolerance`` (m) and ``heading_tolerance_deg`` default to the planner's
    ``kinematic.goal_position_tolerance`` and ``goal_heading_tolerance_deg``;
    ``longitudinal_tolerance`` and ``lateral_tolerance`` (m, along and across the goal heading)
    add limits of their own. ``approach_length > 0`` makes the trajectory's last
    ``approach_length`` metres a straight line driven in ``approach_direction`` (+1 forward,
    -1 reverse) that ends on the goal pose exactly: the last metres into a loading pocket or up
    to a dump edge.
    """

    pose: tuple[float, float, float]
    position_tolerance: float | None = None
    heading_tolerance_deg: float | None = None
    approach_length: float = 0.0
    approach_direction: int = 1
    longitudinal_tolerance: float | None = None
    lateral_tolerance: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "pose", as_pose(self.pose, "goal"))
        for name in (*_TOLERANCES, "approach_length"):
            value = getattr(self, name)
            if value is None and name != "approach_length":
                continue
            # As the config takes its numbers: any real (numpy's too), but not a bool.
            if isinstance(value, bool) or not isinstance(value, Real):
                raise InvalidConfigError(f"goal.{name} must be a number, got {shown(value)}")
        if isinstance(self.approach_direction, bool) or self.approach_direction not in (1, -1):
            raise InvalidConfigError(
                f"goal.approach_direction must be +1 (forward) or -1 (reverse), got "
                f"{shown(self.approach_direction)}"
            )
        self.to_core().validate()

    def to_core(self) -> _core.Goal:
        core = _core.Goal()
        core.pose = self.pose
        for name in _TOLERANCES:
            value = getattr(self, name)
            setattr(core, name, None if value is None else config_float(f"goal.{name}", value))
        core.approach_length = config_float("goal.approach_length", self.approach_length)
        core.approach_direction = int(self.approach_direction)
        return core

    def check_grid_profile(self) -> None:
        """InvalidConfigError unless the grid profiles can honour this goal: they end within
        ``goal_tolerance`` cells of the goal cell, with no approach and no tolerances of the
        goal's own (the core's rule, for goals the package hands to those profiles itself)."""
        if self.approach_length > 0:
            raise InvalidConfigError("goal.approach_length needs the kinematic profile")
        for name in _TOLERANCES:
            if getattr(self, name) is not None:
                raise InvalidConfigError(
                    f"goal.{name} needs the kinematic profile (the grid profiles end within "
                    "goal_tolerance cells of the goal cell)"
                )

    @property
    def approach_start(self) -> tuple[float, float, float]:
        """Where the straight approach begins (the goal pose itself without one)."""
        x, y, yaw = self.to_core().approach_start()
        return float(x), float(y), float(yaw)


def as_goal(value: Goal | Sequence[float]) -> Goal:
    """A :class:`Goal` as given, or one made from an (x, y, yaw) pose."""
    return value if isinstance(value, Goal) else Goal(as_pose(value, "goal"))
