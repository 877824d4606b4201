"""Planner configuration: one dataclass mirroring the C++ ``PlannerConfig`` plus smoothing."""

from __future__ import annotations

import dataclasses
import enum
import math
import sys
from collections.abc import Mapping, Sequence
from numbers import Integral, Real
from pathlib import Path
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray

from . import _core
from ._checks import config_float, shown
from ._core import InvalidConfigError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised only on Python 3.10
    import tomli as tomllib

_Core = TypeVar("_Core")
# The defaults are the C++ structs' own: each field below reads its default from these.
_VEHICLE = _core.VehicleConfig()
_KINEMATIC = _core.KinematicConfig()
_PLANNER = _core.PlannerConfig()


class Profile(str, enum.Enum):
    """Which search plans: the C++ ``bevplan::Profile``. A profile is also its name, so
    ``"kinematic"`` works wherever a Profile does."""

    ASTAR = "astar"  # the paper's baseline: jump point search, minimum length
    PAPER = "paper"  # the paper's (row, col, heading) search
    KINEMATIC = "kinematic"  # Hybrid A* for the truck

    def __str__(self) -> str:
        return self.value

    @property
    def kinematic(self) -> bool:
        """Plans between poses for the vehicle (else between cells)."""
        return self is Profile.KINEMATIC


PROFILES = tuple(p.value for p in Profile)
#: Metres per cell the planner accepts (the C++ GridView's rule).
MIN_RESOLUTION, MAX_RESOLUTION = _core.MIN_RESOLUTION, _core.MAX_RESOLUTION
#: Metres between trajectory samples, and the largest smoothing factor (square metres).
MIN_SAMPLE_SPACING, MAX_SAMPLE_SPACING = 1e-3, 10.0
MAX_SMOOTHING = 1e6
_CORE_PROFILE = {
    Profile.ASTAR: _core.Profile.ASTAR,
    Profile.PAPER: _core.Profile.PAPER,
    Profile.KINEMATIC: _core.Profile.KINEMATIC,
}


def core_fields(core: Any) -> list[str]:
    """The fields of a C++ config struct, as the binding exposes them."""
    return sorted(
        name for name in dir(type(core)) if isinstance(getattr(type(core), name), property)
    )


def _check_numbers(obj: Any, prefix: str = "") -> None:
    """Every field of a config dataclass has the type it declares (bools are not numbers)."""
    for field in dataclasses.fields(obj):
        value = getattr(obj, field.name)
        name = prefix + field.name
        if field.type == "float | None" and value is None:
            continue
        if field.type == "int":
            if isinstance(value, bool) or not isinstance(value, Integral):
                raise InvalidConfigError(f"{name} must be an integer, got {shown(value)}")
        elif field.type in ("float", "float | None"):
            if isinstance(value, bool) or not isinstance(value, Real):
                raise InvalidConfigError(f"{name} must be a number, got {shown(value)}")
        elif field.type == "bool" and not isinstance(value, bool):
            raise InvalidConfigError(f"{name} must be true or false, got {shown(value)}")


def _set(core: Any, name: str, value: Any, prefix: str = "") -> None:
    """``core.name = value``, refusing by name an integer too big for the C++ field (the binding
    would raise a bare TypeError)."""
    try:
        setattr(core, name, value)
    except (TypeError, OverflowError):
        raise InvalidConfigError(f"{prefix}{name} is out of range, got {shown(value)}") from None


def _copy_fields(source: Any, core: _Core, prefix: str) -> _Core:
    """Each dataclass field of ``source`` onto the C++ config ``core`` of the same field names."""
    for field in dataclasses.fields(source):
        _set(core, field.name, getattr(source, field.name), prefix)
    return core


def _from_mapping(cls: Any, values: Mapping[str, Any], prefix: str = "") -> Any:
    if not isinstance(values, Mapping):
        raise InvalidConfigError(f"{prefix.rstrip('.') or 'config'} must be a table of values")
    known = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(values) - known)
    if unknown:
        raise InvalidConfigError(
            f"unknown config key(s): {', '.join(prefix + u for u in unknown)}; known: "
            f"{', '.join(sorted(known))}"
        )
    return values


@dataclasses.dataclass(frozen=True)
class BodyRectangle:
    """The body as a rectangle in the vehicle frame (x forward from the reference point, y left),
    as the C++ ``BodyRectangle``: the one description of the vehicle's shape the footprint
    checks, plots and scenarios use."""

    rear: float
    front: float
    half_width: float

    def corners(self, pose: Sequence[float]) -> NDArray[np.float64]:
        """The corners (closed, 5 x 2) at a reference-point pose (x, y, yaw)."""
        x, y, yaw = (float(v) for v in pose)
        local = np.array(
            [
                [-self.rear, -self.half_width],
                [self.front, -self.half_width],
                [self.front, self.half_width],
                [-self.rear, self.half_width],
                [-self.rear, -self.half_width],
            ]
        )
        c, s = math.cos(yaw), math.sin(yaw)
        return np.asarray(local @ np.array([[c, s], [-s, c]]) + np.array([x, y]), dtype=np.float64)

    def distance(self, poses: NDArray[np.float64], point: Sequence[float]) -> NDArray[np.float64]:
        """For each pose (N x 3), the distance from the rectangle there to ``point`` (x, y)."""
        c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
        dx, dy = point[0] - poses[:, 0], point[1] - poses[:, 1]
        along, across = c * dx + s * dy, -s * dx + c * dy
        ex = np.maximum(np.maximum(-self.rear - along, along - self.front), 0.0)
        ey = np.maximum(np.abs(across) - self.half_width, 0.0)
        return np.asarray(np.hypot(ex, ey), dtype=np.float64)


@dataclasses.dataclass(frozen=True)
class VehicleConfig:
    """The truck: body and steering. Defaults approximate a 90-100 t rigid-frame haul truck
    (the class of the Caterpillar 777 and Komatsu HD785); use your truck's specification sheet.

    The reference point is the rear axle centre; R = wheelbase / tan(max_steer_deg). How it
    may drive: ``max_speed`` and ``max_reverse_speed`` (m/s), ``max_acceleration`` and
    ``max_deceleration`` (m/s²), ``max_lateral_acceleration`` (v²|κ|, m/s²),
    ``max_steering_rate_deg`` (deg/s of the front-wheel angle) and ``gear_change_time`` (s
    standing to change gear); the defaults are a loaded truck's in a loading area.
    """

    length: float = _VEHICLE.length
    width: float = _VEHICLE.width
    wheelbase: float = _VEHICLE.wheelbase
    rear_overhang: float = _VEHICLE.rear_overhang
    max_steer_deg: float = _VEHICLE.max_steer_deg
    max_speed: float = _VEHICLE.max_speed
    max_reverse_speed: float = _VEHICLE.max_reverse_speed
    max_acceleration: float = _VEHICLE.max_acceleration
    max_deceleration: float = _VEHICLE.max_deceleration
    max_lateral_acceleration: float = _VEHICLE.max_lateral_acceleration
    max_steering_rate_deg: float = _VEHICLE.max_steering_rate_deg
    gear_change_time: float = _VEHICLE.gear_change_time

    def __post_init__(self) -> None:
        _check_numbers(self, "vehicle.")
        self.to_core().validate()

    @property
    def min_turning_radius(self) -> float:
        return self.wheelbase / math.tan(math.radians(self.max_steer_deg))

    @property
    def max_curvature(self) -> float:
        return 1.0 / self.min_turning_radius

    def body(self, margin: float = 0.0) -> BodyRectangle:
        """The body grown by ``margin`` on every side."""
        return BodyRectangle(
            self.rear_overhang + margin,
            self.length - self.rear_overhang + margin,
            self.width / 2 + margin,
        )

    def to_core(self) -> _core.VehicleConfig:
        return _copy_fields(self, _core.VehicleConfig(), "vehicle.")


@dataclasses.dataclass(frozen=True)
class KinematicConfig:
    """Hybrid A* settings of the ``kinematic`` profile (see the C++ ``KinematicConfig``, which
    defines the defaults). The settings left None are derived from the vehicle: ``step_length``
    (one heading bin at the tightest planning turn), ``bin_size`` (half a step),
    ``min_segment_length`` (one step), ``gear_switch_penalty`` (the wheelbase) and
    ``analytic_max_length`` (8 planning radii, at least 30 m);
    :meth:`bevplan.Planner.kinematic_settings` gives the values used. A ``step_length`` shorter
    than a bin's diagonal, or turning less than half a heading bin, holds the search in its bins
    (a NO_PATH then says so). Where the body is farther from every obstacle than a doubled
    primitive is long, the search drives doubled primitives in doubled bins, up to
    ``open_space_levels`` times."""

    heading_bins: int = _KINEMATIC.heading_bins
    steering_samples: int = _KINEMATIC.steering_samples
    open_space_levels: int = _KINEMATIC.open_space_levels
    steer_fraction: float = _KINEMATIC.steer_fraction
    step_length: float | None = _KINEMATIC.step_length
    bin_size: float | None = _KINEMATIC.bin_size
    allow_reverse: bool = _KINEMATIC.allow_reverse
    reverse_penalty: float = _KINEMATIC.reverse_penalty
    gear_switch_penalty: float | None = _KINEMATIC.gear_switch_penalty
    min_segment_length: float | None = _KINEMATIC.min_segment_length
    steer_penalty: float = _KINEMATIC.steer_penalty
    steer_change_penalty: float = _KINEMATIC.steer_change_penalty
    safety_weight: float = _KINEMATIC.safety_weight
    footprint_margin: float = _KINEMATIC.footprint_margin
    goal_position_tolerance: float = _KINEMATIC.goal_position_tolerance
    goal_heading_tolerance_deg: float = _KINEMATIC.goal_heading_tolerance_deg
    heuristic_weight: float = _KINEMATIC.heuristic_weight
    analytic_max_length: float | None = _KINEMATIC.analytic_max_length
    collision_step: float = _KINEMATIC.collision_step
    stop_penalty: float = _KINEMATIC.stop_penalty

    def __post_init__(self) -> None:
        _check_numbers(self, "kinematic.")
        self.to_core().validate()

    def to_core(self) -> _core.KinematicConfig:
        return _copy_fields(self, _core.KinematicConfig(), "kinematic.")


@dataclasses.dataclass(frozen=True)
class PlannerConfig:
    """How to plan. Validated on construction; bad values raise :class:`InvalidConfigError`.

    Attributes
    ----------
    profile : "astar" (the paper's baseline: minimum-length 8-connected path without corner
        cutting, found by jump point search), "paper" (heading-aware
        search with steering penalty, pruning and the safety potential) or "kinematic" (Hybrid
        A* for the truck: footprint, turning radius, verified smoothing).
    resolution : metres per cell of the grid.
    alpha, eps : the potential ``alpha / (d * resolution + eps)``.
    steer_weight : cost per 45-degree heading index of turning.
    max_steer_diff_deg : steps turning by more than this are pruned.
    goal_tolerance : metres; 0 means the goal cell itself.
    max_expansions : 0 means no limit.
    max_planning_time : seconds for the search, > 0.
    search_threads : threads one ``paper`` plan may use, 1 or 2. With 2, on maps of 2**20 cells
        (1024 x 1024) or more, the heuristic's backward search starts on a second thread while
        the search begins. The cost is the same either way (the path may be another of the same
        cost); set 1 when every core already runs a planner.
    smoothing : ``scipy.interpolate.splprep`` smoothing factor ``s`` (square metres).
    sample_spacing : metres between trajectory samples.
    vehicle : the truck (footprint, turning radius): :class:`VehicleConfig`.
    kinematic : Hybrid A* settings of the ``kinematic`` profile: :class:`KinematicConfig`.
    """

    profile: Profile = Profile.PAPER
    resolution: float = 0.1
    alpha: float = _PLANNER.alpha
    eps: float = _PLANNER.eps
    steer_weight: float = _PLANNER.steer_weight
    max_steer_diff_deg: float = _PLANNER.max_steer_diff_deg
    goal_tolerance: float = _PLANNER.goal_tolerance
    max_expansions: int = _PLANNER.max_expansions
    max_planning_time: float = _PLANNER.max_planning_time
    search_threads: int = _PLANNER.search_threads
    smoothing: float = 1.0
    sample_spacing: float = 0.1
    vehicle: VehicleConfig = dataclasses.field(default_factory=VehicleConfig)
    kinematic: KinematicConfig = dataclasses.field(default_factory=KinematicConfig)

    def __post_init__(self) -> None:
        if not isinstance(self.profile, str) or self.profile not in PROFILES:
            raise InvalidConfigError(
                f"profile must be one of {', '.join(PROFILES)}; got {shown(self.profile)}"
            )
        object.__setattr__(self, "profile", Profile(self.profile))
        _check_numbers(self)
        if not isinstance(self.vehicle, VehicleConfig):
            raise InvalidConfigError(f"vehicle must be a VehicleConfig, got {shown(self.vehicle)}")
        if not isinstance(self.kinematic, KinematicConfig):
            raise InvalidConfigError(
                f"kinematic must be a KinematicConfig, got {shown(self.kinematic)}"
            )
        for name, low, high in (
            ("resolution", MIN_RESOLUTION, MAX_RESOLUTION),
            ("smoothing", 0.0, MAX_SMOOTHING),
            ("sample_spacing", MIN_SAMPLE_SPACING, MAX_SAMPLE_SPACING),
        ):
            value = config_float(name, getattr(self, name))
            if not (
                math.isfinite(value) and low <= value <= high and (name == "smoothing" or value > 0)
            ):
                raise InvalidConfigError(
                    f"{name} must be in [{low:g}, {high:g}], got {shown(value)}"
                )
        self.to_core().validate()  # the C++ rules for the search parameters, in one place

    def to_core(self) -> _core.PlannerConfig:
        """The C++ configuration for these values."""
        core = _core.PlannerConfig()
        core.profile = _CORE_PROFILE[self.profile]
        for name in (
            "alpha",
            "eps",
            "steer_weight",
            "max_steer_diff_deg",
            "goal_tolerance",
            "max_planning_time",
        ):
            _set(core, name, config_float(name, getattr(self, name)))
        for name in ("max_expansions", "search_threads"):
            _set(core, name, int(getattr(self, name)))
        core.vehicle = self.vehicle.to_core()
        core.kinematic = self.kinematic.to_core()
        return core

    def replace(self, **changes: Any) -> PlannerConfig:
        """A copy with some values changed (validated again)."""
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, values: Mapping[str, Any]) -> PlannerConfig:
        """Build from a mapping (``vehicle`` and ``kinematic`` as nested mappings); unknown keys
        are an error, missing ones take defaults."""
        values = dict(_from_mapping(cls, values))
        if "vehicle" in values and not isinstance(values["vehicle"], VehicleConfig):
            values["vehicle"] = VehicleConfig(
                **_from_mapping(VehicleConfig, values["vehicle"], "vehicle.")
            )
        if "kinematic" in values and not isinstance(values["kinematic"], KinematicConfig):
            values["kinematic"] = KinematicConfig(
                **_from_mapping(KinematicConfig, values["kinematic"], "kinematic.")
            )
        return cls(**values)

    @classmethod
    def from_toml(cls, path: str | Path) -> PlannerConfig:
        """Read a TOML file: keys at top level or in a ``[planner]`` table, the truck in a
        ``[vehicle]`` (or ``[planner.vehicle]``) table, Hybrid A* settings in ``[kinematic]``."""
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
        table = dict(table)
        for section in ("vehicle", "kinematic"):
            if section in data and "planner" in data:
                table.setdefault(section, data[section])
        try:
            return cls.from_dict(table)
        except InvalidConfigError as exc:
            raise InvalidConfigError(f"{path}: {exc}") from exc
