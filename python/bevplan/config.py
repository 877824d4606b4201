"""Planner configuration: one dataclass mirroring the C++ ``PlannerConfig`` plus smoothing."""

from __future__ import annotations

import dataclasses
import math
import sys
from numbers import Integral, Real
from pathlib import Path
from typing import Any, Mapping

from . import _core
from ._core import InvalidConfigError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised only on Python 3.10
    import tomli as tomllib

PROFILES = ("astar", "paper")
_CORE_PROFILE = {"astar": _core.Profile.ASTAR, "paper": _core.Profile.PAPER}


@dataclasses.dataclass(frozen=True)
class PlannerConfig:
    """How to plan. Validated on construction; bad values raise :class:`InvalidConfigError`.

    Attributes
    ----------
    profile : "astar" (plain 8-connected A*, the paper's baseline) or "paper" (heading-aware
        search with steering penalty, pruning and the safety potential).
    resolution : metres per cell of the grid.
    alpha, eps : the potential ``alpha / (d * resolution + eps)``.
    steer_weight : cost per 45-degree heading index of turning.
    max_steer_diff_deg : steps turning by more than this are pruned.
    goal_tolerance : metres; 0 means the goal cell itself.
    max_expansions : 0 means no limit.
    max_planning_time : seconds for the search, > 0.
    smoothing : ``scipy.interpolate.splprep`` smoothing factor ``s`` (square metres).
    sample_spacing : metres between trajectory samples.
    """

    profile: str = "paper"
    resolution: float = 0.1
    alpha: float = 1.0
    eps: float = 1.0
    steer_weight: float = 0.5
    max_steer_diff_deg: float = 45.0
    goal_tolerance: float = 0.0
    max_expansions: int = 0
    max_planning_time: float = 5.0
    smoothing: float = 1.0
    sample_spacing: float = 0.1

    def __post_init__(self) -> None:
        if self.profile not in PROFILES:
            raise InvalidConfigError(
                f"profile must be one of {', '.join(PROFILES)}; got {self.profile!r}"
            )
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if field.name == "profile":
                continue
            if field.type == "int":
                if isinstance(value, bool) or not isinstance(value, Integral):
                    raise InvalidConfigError(f"{field.name} must be an integer, got {value!r}")
            elif isinstance(value, bool) or not isinstance(value, Real):
                raise InvalidConfigError(f"{field.name} must be a number, got {value!r}")
        if not (math.isfinite(self.resolution) and self.resolution > 0):
            raise InvalidConfigError(
                f"resolution must be a positive finite number of metres, got {self.resolution}"
            )
        if not (math.isfinite(self.smoothing) and self.smoothing >= 0):
            raise InvalidConfigError(f"smoothing must be finite and >= 0, got {self.smoothing}")
        if not (math.isfinite(self.sample_spacing) and self.sample_spacing > 0):
            raise InvalidConfigError(
                f"sample_spacing must be a positive finite number of metres, got {self.sample_spacing}"
            )
        self.to_core().validate()  # the C++ rules for the search parameters, in one place

    def to_core(self) -> _core.PlannerConfig:
        """The C++ configuration for these values."""
        core = _core.PlannerConfig()
        core.profile = _CORE_PROFILE[self.profile]
        core.alpha = float(self.alpha)
        core.eps = float(self.eps)
        core.steer_weight = float(self.steer_weight)
        core.max_steer_diff_deg = float(self.max_steer_diff_deg)
        core.goal_tolerance = float(self.goal_tolerance)
        core.max_expansions = int(self.max_expansions)
        core.max_planning_time = float(self.max_planning_time)
        return core

    def replace(self, **changes: Any) -> "PlannerConfig":
        """A copy with some values changed (validated again)."""
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, values: Mapping[str, Any]) -> "PlannerConfig":
        """Build from a mapping; unknown keys are an error, missing ones take defaults."""
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(values) - known)
        if unknown:
            raise InvalidConfigError(
                f"unknown config key(s): {', '.join(unknown)}; known: {', '.join(sorted(known))}"
            )
        return cls(**dict(values))

    @classmethod
    def from_toml(cls, path: str | Path) -> "PlannerConfig":
        """Read a TOML file: keys at top level or in a ``[planner]`` table."""
        path = Path(path)
        try:
            with path.open("rb") as handle:
                data = tomllib.load(handle)
        except OSError as exc:
            raise InvalidConfigError(f"{path}: cannot read config file: {exc.strerror}") from exc
        except tomllib.TOMLDecodeError as exc:
            raise InvalidConfigError(f"{path}: not valid TOML: {exc}") from exc
        table = data.get("planner", data)
        if not isinstance(table, dict):
            raise InvalidConfigError(f"{path}: [planner] must be a table")
        try:
            return cls.from_dict(table)
        except InvalidConfigError as exc:
            raise InvalidConfigError(f"{path}: {exc}") from exc
