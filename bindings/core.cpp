// bevplan._core: the thin pybind11 layer over the C++ library. It only converts: numpy grids
// are viewed in place, planning runs with the GIL released, C++ errors become Python ones.
#include <pybind11/eigen.h>
#include <pybind11/native_enum.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "bevplan/bevplan.hpp"

namespace py = pybind11;

namespace {

/// Checks that a numpy array can be viewed as a bevplan grid without a copy.
py::array checked_grid(const py::array& grid) {
  if (grid.ndim() != 2)
    throw bevplan::InvalidMap("grid must be a 2-D array, got " + std::to_string(grid.ndim()) +
                              " dimensions");
  const char kind = grid.dtype().kind();
  if (grid.itemsize() != 1 || (kind != 'u' && kind != 'b'))
    throw bevplan::InvalidMap("grid must have dtype bool or uint8, got " +
                              std::string(py::str(grid.dtype())));
  if (grid.shape(0) == 0 || grid.shape(1) == 0)
    throw bevplan::InvalidMap("grid is empty: shape (" + std::to_string(grid.shape(0)) + ", " +
                              std::to_string(grid.shape(1)) + ")");
  if (grid.strides(1) != 1 || grid.strides(0) < grid.shape(1))
    throw bevplan::InvalidMap(
        "grid rows must be contiguous (column stride 1, positive row stride); pass "
        "numpy.ascontiguousarray(grid)");
  return grid;
}

/// The numpy array as a grid view: its extent in bytes and its row stride, as numpy has them.
bevplan::GridView view_of(const py::array& grid, double resolution) {
  const py::array& g = checked_grid(grid);
  const auto rows = static_cast<std::int64_t>(g.shape(0)),
             cols = static_cast<std::int64_t>(g.shape(1));
  const auto stride = static_cast<std::int64_t>(g.strides(0));
  const auto extent = static_cast<std::size_t>((rows - 1) * stride + cols);
  return bevplan::GridView(static_cast<const std::uint8_t*>(g.data()), extent, rows, cols,
                           resolution, stride);
}

/// A planner over a copy of the numpy array (taken by the C++ planner at construction).
class PyPlanner {
 public:
  PyPlanner(const py::array& grid, double resolution, const bevplan::PlannerConfig& config)
      : planner_(view_of(grid, resolution), config) {}

  bevplan::PlanResult plan(std::array<int, 2> start, std::array<int, 2> goal,
                           std::optional<double> max_planning_time) const {
    return planner_.plan({start[0], start[1]}, {goal[0], goal[1]},
                         max_planning_time.value_or(planner_.config().max_planning_time));
  }

  bevplan::PlanResult plan_pose(std::array<double, 3> start, const bevplan::Goal& goal,
                                std::optional<double> max_planning_time) const {
    return planner_.plan_pose({start[0], start[1], start[2]}, goal,
                              max_planning_time.value_or(planner_.config().max_planning_time));
  }

  /// For each of the N - 1 motions between consecutive rows of an N x 3 array: does the grown
  /// footprint collide anywhere along it?
  py::array_t<bool> motion_collides(
      const py::array_t<double, py::array::c_style | py::array::forcecast>& poses) const {
    if (poses.ndim() != 2 || poses.shape(1) != 3)
      throw bevplan::InvalidArray("poses must be an N x 3 array of (x, y, yaw)");
    const auto n = std::max<py::ssize_t>(0, poses.shape(0) - 1);
    py::array_t<bool> out(n);
    auto in = poses.unchecked<2>();
    auto o = out.mutable_unchecked<1>();
    const auto& fp = planner_.footprint();
    {
      py::gil_scoped_release release;
      for (py::ssize_t i = 0; i < n; ++i)
        o(i) = fp.motion_collides({in(i, 0), in(i, 1), in(i, 2)},
                                  {in(i + 1, 0), in(i + 1, 1), in(i + 1, 2)});
    }
    return out;
  }

  /// Applies `check` to every row (x, y, yaw) of an N x 3 array.
  template <typename T, typename Check>
  py::array_t<T> per_pose(
      const py::array_t<double, py::array::c_style | py::array::forcecast>& poses,
      Check check) const {
    if (poses.ndim() != 2 || poses.shape(1) != 3)
      throw bevplan::InvalidArray("poses must be an N x 3 array of (x, y, yaw)");
    const auto n = poses.shape(0);
    py::array_t<T> out(n);
    auto in = poses.unchecked<2>();
    auto o = out.template mutable_unchecked<1>();
    {
      py::gil_scoped_release release;
      for (py::ssize_t i = 0; i < n; ++i) o(i) = check(bevplan::Pose{in(i, 0), in(i, 1), in(i, 2)});
    }
    return out;
  }

  const bevplan::Planner& planner() const { return planner_; }

 private:
  bevplan::Planner planner_;
};

/// A read-only numpy view of one of the planner's float fields, kept alive by `owner`.
py::array field_view(const cv::Mat& mat, const py::object& owner) {
  py::array_t<float> view({mat.rows, mat.cols},
                          {static_cast<py::ssize_t>(mat.step[0]), py::ssize_t{sizeof(float)}},
                          mat.ptr<float>(), owner);
  py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return std::move(view);
}

void bind_errors_and_enums(py::module_& m) {
  // Exceptions: the base is registered first so that the more specific ones win.
  auto& invalid_input =
      py::register_exception<bevplan::InvalidInput>(m, "InvalidInputError", PyExc_ValueError);
  py::register_exception<bevplan::InvalidMap>(m, "InvalidMapError", invalid_input);
  py::register_exception<bevplan::InvalidConfig>(m, "InvalidConfigError", invalid_input);
  py::register_exception<bevplan::OutOfBounds>(m, "OutOfBoundsError", invalid_input);
  py::register_exception<bevplan::Occupied>(m, "OccupiedError", invalid_input);
  py::register_exception<bevplan::InvalidArray>(m, "InvalidArrayError", invalid_input);

  py::native_enum<bevplan::Status>(m, "Status", "enum.Enum", "Outcome of a planning query.")
      .value("SUCCESS", bevplan::Status::Success, "A path was found.")
      .value("NO_PATH", bevplan::Status::NoPath,
             "Every reachable state was expanded without reaching the goal.")
      .value("TIMEOUT", bevplan::Status::Timeout,
             "max_expansions or max_planning_time ran out first.")
      .value("CANCELLED", bevplan::Status::Cancelled, "Planner.cancel() stopped the query.")
      .finalize();

  py::native_enum<bevplan::Profile>(m, "Profile", "enum.Enum", "Which search runs.")
      .value("ASTAR", bevplan::Profile::AStar,
             "The paper's baseline: minimum-length 8-connected path without corner cutting, "
             "found by jump point search.")
      .value("PAPER", bevplan::Profile::Paper,
             "The paper's (row, col, heading) search with steering and potential costs.")
      .value("KINEMATIC", bevplan::Profile::Kinematic,
             "Hybrid A* for the truck: footprint, turning radius, optional reverse.")
      .finalize();
}

void bind_configs(py::module_& m) {
  py::class_<bevplan::VehicleConfig>(m, "VehicleConfig", "The truck's body and steering.")
      .def(py::init<>())
      .def_readwrite("length", &bevplan::VehicleConfig::length)
      .def_readwrite("width", &bevplan::VehicleConfig::width)
      .def_readwrite("wheelbase", &bevplan::VehicleConfig::wheelbase)
      .def_readwrite("rear_overhang", &bevplan::VehicleConfig::rear_overhang)
      .def_readwrite("max_steer_deg", &bevplan::VehicleConfig::max_steer_deg)
      .def_readwrite("max_speed", &bevplan::VehicleConfig::max_speed)
      .def_readwrite("max_reverse_speed", &bevplan::VehicleConfig::max_reverse_speed)
      .def_readwrite("max_acceleration", &bevplan::VehicleConfig::max_acceleration)
      .def_readwrite("max_deceleration", &bevplan::VehicleConfig::max_deceleration)
      .def_readwrite("max_lateral_acceleration", &bevplan::VehicleConfig::max_lateral_acceleration)
      .def_readwrite("max_steering_rate_deg", &bevplan::VehicleConfig::max_steering_rate_deg)
      .def_readwrite("gear_change_time", &bevplan::VehicleConfig::gear_change_time)
      .def("min_turning_radius", &bevplan::VehicleConfig::min_turning_radius)
      .def("validate", &bevplan::VehicleConfig::validate);

  py::class_<bevplan::KinematicConfig>(m, "KinematicConfig", "Hybrid A* settings.")
      .def(py::init<>())
      .def_readwrite("heading_bins", &bevplan::KinematicConfig::heading_bins)
      .def_readwrite("steering_samples", &bevplan::KinematicConfig::steering_samples)
      .def_readwrite("open_space_levels", &bevplan::KinematicConfig::open_space_levels)
      .def_readwrite("steer_fraction", &bevplan::KinematicConfig::steer_fraction)
      .def_readwrite("step_length", &bevplan::KinematicConfig::step_length)
      .def_readwrite("allow_reverse", &bevplan::KinematicConfig::allow_reverse)
      .def_readwrite("reverse_penalty", &bevplan::KinematicConfig::reverse_penalty)
      .def_readwrite("gear_switch_penalty", &bevplan::KinematicConfig::gear_switch_penalty)
      .def_readwrite("min_segment_length", &bevplan::KinematicConfig::min_segment_length)
      .def_readwrite("steer_penalty", &bevplan::KinematicConfig::steer_penalty)
      .def_readwrite("steer_change_penalty", &bevplan::KinematicConfig::steer_change_penalty)
      .def_readwrite("safety_weight", &bevplan::KinematicConfig::safety_weight)
      .def_readwrite("footprint_margin", &bevplan::KinematicConfig::footprint_margin)
      .def_readwrite("goal_position_tolerance", &bevplan::KinematicConfig::goal_position_tolerance)
      .def_readwrite("goal_heading_tolerance_deg",
                     &bevplan::KinematicConfig::goal_heading_tolerance_deg)
      .def_readwrite("heuristic_weight", &bevplan::KinematicConfig::heuristic_weight)
      .def_readwrite("analytic_max_length", &bevplan::KinematicConfig::analytic_max_length)
      .def_readwrite("collision_step", &bevplan::KinematicConfig::collision_step)
      .def_readwrite("stop_penalty", &bevplan::KinematicConfig::stop_penalty)
      .def_readwrite("bin_size", &bevplan::KinematicConfig::bin_size)
      .def("validate", &bevplan::KinematicConfig::validate);
}

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using IntArray = py::array_t<int, py::array::c_style | py::array::forcecast>;

/// N x 3 poses, N directions and (optionally) N curvatures as path samples; `what` names the
/// call in the error.
std::vector<bevplan::PathSample> path_samples(const DoubleArray& poses, const IntArray& directions,
                                              const DoubleArray* curvatures, const char* what) {
  const bool shaped = poses.ndim() == 2 && poses.shape(1) == 3 && directions.ndim() == 1 &&
                      directions.shape(0) == poses.shape(0) &&
                      (curvatures == nullptr ||
                       (curvatures->ndim() == 1 && curvatures->shape(0) == poses.shape(0)));
  if (!shaped)
    throw bevplan::InvalidArray(std::string(what) + " needs N x 3 poses and N directions" +
                                (curvatures != nullptr ? " and N curvatures" : ""));
  std::vector<bevplan::PathSample> path(static_cast<std::size_t>(poses.shape(0)));
  auto p = poses.unchecked<2>();
  auto d = directions.unchecked<1>();
  const double* k = curvatures != nullptr ? curvatures->data() : nullptr;
  for (py::ssize_t i = 0; i < poses.shape(0); ++i) {
    const double curvature = k != nullptr ? k[i] : 0.0;
    path[static_cast<std::size_t>(i)] = {
        {p(i, 0), p(i, 1), p(i, 2)}, static_cast<int>(d(i)), curvature};
  }
  return path;
}

/// shape_problem over numpy arrays: the first reason the samples are not drivable, or None.
std::optional<std::string> shape_problem(const DoubleArray& poses, const DoubleArray& curvatures,
                                         const IntArray& directions,
                                         const bevplan::ShapeLimits& limits) {
  const auto path = path_samples(poses, directions, &curvatures, "shape_problem");
  py::gil_scoped_release release;
  return bevplan::shape_problem(path, limits);
}

/// point_motion_collides over a numpy grid and an N x 2 array of points: a flag for each of
/// the N - 1 motions between consecutive rows (one row: the point alone).
py::array_t<bool> point_motions_collide(const py::array& grid, double resolution,
                                        const DoubleArray& points) {
  const bevplan::GridView view = view_of(grid, resolution);
  if (points.ndim() != 2 || points.shape(1) != 2 || points.shape(0) == 0)
    throw bevplan::InvalidArray("points must be an N x 2 array of (x, y), N >= 1");
  const auto n = std::max<py::ssize_t>(1, points.shape(0) - 1);
  const py::ssize_t last = points.shape(0) - 1;
  py::array_t<bool> out(n);
  auto p = points.unchecked<2>();
  auto o = out.mutable_unchecked<1>();
  {
    const py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n; ++i) {
      const py::ssize_t j = std::min(i + 1, last);
      o(i) = bevplan::point_motion_collides(view, {p(i, 0), p(i, 1)}, {p(j, 0), p(j, 1)});
    }
  }
  return out;
}

/// Timed samples as numpy arrays: N x 3 poses, directions, t, v, steering and the input index
/// of each.
py::tuple timed_arrays(const std::vector<bevplan::TimedSample>& samples) {
  const auto n = static_cast<py::ssize_t>(samples.size());
  py::array_t<double> poses({n, py::ssize_t{3}});
  py::array_t<int> directions(n), source(n);
  py::array_t<double> t(n), v(n), steering(n);
  auto p = poses.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const bevplan::TimedSample& s = samples[static_cast<std::size_t>(i)];
    p(i, 0) = s.pose.x;
    p(i, 1) = s.pose.y;
    p(i, 2) = s.pose.yaw;
    directions.mutable_at(i) = s.direction;
    t.mutable_at(i) = s.t;
    v.mutable_at(i) = s.v;
    steering.mutable_at(i) = s.steering;
    source.mutable_at(i) = static_cast<int>(s.source);
  }
  return py::make_tuple(poses, directions, t, v, steering, source);
}

/// time_parameterize over numpy arrays: N x 3 poses and N directions in; the timed samples
/// (poses, directions, t, v, steering, the input index of each) and the totals out.
py::tuple time_parameterize(const DoubleArray& poses, const IntArray& directions,
                            const bevplan::VehicleConfig& vehicle, double stop_to_steer_above) {
  const auto path = path_samples(poses, directions, nullptr, "time_parameterize");
  vehicle.validate();
  bevplan::SpeedProfile profile;
  {
    py::gil_scoped_release release;
    profile = bevplan::time_parameterize(path, vehicle, {stop_to_steer_above});
  }
  const py::tuple arrays = timed_arrays(profile.samples);
  return py::make_tuple(arrays[0], arrays[1], arrays[2], arrays[3], arrays[4], arrays[5],
                        profile.execution_time, profile.stops);
}

void bind_shape_checks(py::module_& m) {
  py::class_<bevplan::ShapeLimits>(m, "ShapeLimits",
                                   "What the shape of a drivable trajectory keeps within.")
      .def(py::init([](double max_curvature, double max_spacing, double curvature_slack) {
             bevplan::ShapeLimits limits{max_curvature, max_spacing, curvature_slack};
             limits.validate();
             return limits;
           }),
           py::arg("max_curvature"), py::arg("max_spacing") = bevplan::ShapeLimits{}.max_spacing,
           py::arg("curvature_slack") = bevplan::ShapeLimits{}.curvature_slack)
      .def_readwrite("max_curvature", &bevplan::ShapeLimits::max_curvature)
      .def_readwrite("max_spacing", &bevplan::ShapeLimits::max_spacing)
      .def_readwrite("curvature_slack", &bevplan::ShapeLimits::curvature_slack);
  m.def("shape_problem", &shape_problem, py::arg("poses"), py::arg("curvatures"),
        py::arg("directions"), py::arg("limits"),
        "The first reason samples (N x 3 poses, N curvatures, N directions) are not drivable "
        "as a shape (spacing, curvature, sampled curvature, heading jumps), or None.");
  m.def("point_motions_collide", &point_motions_collide, py::arg("grid"), py::arg("resolution"),
        py::arg("points"),
        "For each straight motion between consecutive (x, y) rows (grid-frame metres; one row: "
        "the point alone): does it touch an obstacle cell (a closed square round its centre) or "
        "leave the map?");
}

void bind_goal_and_results(py::module_& m) {
  m.def("time_parameterize", &time_parameterize, py::arg("poses"), py::arg("directions"),
        py::arg("vehicle"),
        py::arg("stop_to_steer_above") = std::numeric_limits<double>::infinity(),
        "The trajectory in time under the vehicle's limits: (poses, directions, t, v, steering, "
        "source index, execution time, stops).");
  py::class_<bevplan::Goal>(m, "Goal",
                            "A goal pose with tolerances and an optional straight approach.")
      .def(py::init<>())
      .def_property(
          "pose",
          [](const bevplan::Goal& g) {
            return std::array<double, 3>{g.pose.x, g.pose.y, g.pose.yaw};
          },
          [](bevplan::Goal& g, std::array<double, 3> p) {
            g.pose = {p[0], p[1], p[2]};
          })
      .def_readwrite("position_tolerance", &bevplan::Goal::position_tolerance)
      .def_readwrite("heading_tolerance_deg", &bevplan::Goal::heading_tolerance_deg)
      .def_readwrite("longitudinal_tolerance", &bevplan::Goal::longitudinal_tolerance)
      .def_readwrite("lateral_tolerance", &bevplan::Goal::lateral_tolerance)
      .def_readwrite("approach_length", &bevplan::Goal::approach_length)
      .def_readwrite("approach_direction", &bevplan::Goal::approach_direction)
      .def("validate", &bevplan::Goal::validate)
      .def("approach_start", [](const bevplan::Goal& g) {
        const bevplan::Pose p = g.approach_start();
        return std::array<double, 3>{p.x, p.y, p.yaw};
      });

  py::class_<bevplan::KinematicSettings>(m, "KinematicSettings",
                                         "The values a kinematic search runs with.")
      .def_readonly("radius", &bevplan::KinematicSettings::radius)
      .def_readonly("step", &bevplan::KinematicSettings::step)
      .def_readonly("bin_size", &bevplan::KinematicSettings::bin_size)
      .def_readonly("min_segment", &bevplan::KinematicSettings::min_segment)
      .def_readonly("gear_penalty", &bevplan::KinematicSettings::gear_penalty)
      .def_readonly("shot_max_length", &bevplan::KinematicSettings::shot_max_length)
      .def("describe", &bevplan::KinematicSettings::describe);
  m.def("derive_settings", &bevplan::derive_settings, py::arg("config"), py::arg("resolution"),
        "The kinematic search's settings with every unset one derived from the vehicle.");

  py::class_<bevplan::PlannerConfig>(m, "PlannerConfig", "C++ planner configuration.")
      .def(py::init<>())
      .def_readwrite("profile", &bevplan::PlannerConfig::profile)
      .def_readwrite("alpha", &bevplan::PlannerConfig::alpha)
      .def_readwrite("eps", &bevplan::PlannerConfig::eps)
      .def_readwrite("steer_weight", &bevplan::PlannerConfig::steer_weight)
      .def_readwrite("max_steer_diff_deg", &bevplan::PlannerConfig::max_steer_diff_deg)
      .def_readwrite("goal_tolerance", &bevplan::PlannerConfig::goal_tolerance)
      .def_readwrite("max_expansions", &bevplan::PlannerConfig::max_expansions)
      .def_readwrite("max_planning_time", &bevplan::PlannerConfig::max_planning_time)
      .def_readwrite("search_threads", &bevplan::PlannerConfig::search_threads)
      .def_readwrite("vehicle", &bevplan::PlannerConfig::vehicle)
      .def_readwrite("kinematic", &bevplan::PlannerConfig::kinematic)
      .def("validate", &bevplan::PlannerConfig::validate,
           "Raise InvalidConfigError naming the first bad value.");

  py::class_<bevplan::PlanResult>(m, "PlanResult", "Raw result of one query.")
      .def_readonly("status", &bevplan::PlanResult::status)
      .def_readonly("message", &bevplan::PlanResult::message)
      .def_readonly("cells", &bevplan::PlanResult::cells)
      .def_readonly("points", &bevplan::PlanResult::points)
      .def_readonly("cost", &bevplan::PlanResult::cost)
      .def_readonly("expansions", &bevplan::PlanResult::expansions)
      .def_readonly("poses", &bevplan::PlanResult::poses)
      .def_readonly("directions", &bevplan::PlanResult::directions)
      .def_readonly("curvatures", &bevplan::PlanResult::curvatures)
      .def_readonly("analytic", &bevplan::PlanResult::analytic)
      .def_property_readonly(
          "execution_time",
          [](const bevplan::PlanResult& r) { return r.speed_profile.execution_time; })
      .def_property_readonly("stops",
                             [](const bevplan::PlanResult& r) { return r.speed_profile.stops; })
      .def_property_readonly("field_time",
                             [](const bevplan::PlanResult& r) { return r.timings.field_s; })
      .def_property_readonly("search_time",
                             [](const bevplan::PlanResult& r) { return r.timings.search_s; });
}

using PlannerClass = py::class_<PyPlanner>;

void bind_footprint(PlannerClass& planner);
void bind_views(PlannerClass& planner);

void bind_planner(py::module_& m) {
  PlannerClass planner(m, "Planner", "A map, its safety field and the searches over it.");
  planner
      .def(py::init<const py::array&, double, const bevplan::PlannerConfig&>(), py::arg("grid"),
           py::arg("resolution"), py::arg("config"),
           R"doc(Build a planner over a copy of ``grid``, taken here.

Parameters
----------
grid : numpy.ndarray
    2-D bool or uint8 array, nonzero = obstacle, rows contiguous.
resolution : float
    Metres per cell.
config : PlannerConfig
    Validated on construction.

Raises
------
InvalidMapError, InvalidConfigError
)doc")
      .def("plan", &PyPlanner::plan, py::arg("start"), py::arg("goal"),
           py::arg("max_planning_time") = py::none(), py::call_guard<py::gil_scoped_release>(),
           R"doc(Plan from ``start`` to ``goal``, each (row, col), within ``max_planning_time``
seconds (None: the configured budget). The GIL is released.

Raises
------
OutOfBoundsError, OccupiedError
)doc")
      .def("plan_pose", &PyPlanner::plan_pose, py::arg("start"), py::arg("goal"),
           py::arg("max_planning_time") = py::none(), py::call_guard<py::gil_scoped_release>(),
           R"doc(Plan between grid-frame poses (x, y, yaw), metres and radians, within
``max_planning_time`` seconds (None: the configured budget). The GIL is released.

Raises
------
OutOfBoundsError, OccupiedError
)doc")
      .def(
          "cancel", [](const PyPlanner& p) { p.planner().cancel(); },
          "Stop every query of this planner running now; they return CANCELLED.");
  bind_footprint(planner);
  bind_views(planner);
}

void bind_footprint(PlannerClass& planner) {
  planner
      .def(
          "footprint_collides",
          [](const PyPlanner& p,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& poses) {
            const auto& fp = p.planner().footprint();
            return p.per_pose<bool>(poses, [&](const bevplan::Pose& q) { return fp.collides(q); });
          },
          py::arg("poses"), "For each (x, y, yaw) row: does the grown footprint collide?")
      .def(
          "footprint_clearance",
          [](const PyPlanner& p,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& poses) {
            const auto& fp = p.planner().footprint();
            return p.per_pose<double>(poses,
                                      [&](const bevplan::Pose& q) { return fp.clearance(q); });
          },
          py::arg("poses"),
          "For each (x, y, yaw) row: metres from the grown body to the nearest obstacle cell "
          "centre.")
      .def(
          "footprint_min_clearance",
          [](const PyPlanner& p,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& poses) {
            const auto& fp = p.planner().footprint();
            std::vector<bevplan::Pose> all;
            p.per_pose<bool>(poses, [&](const bevplan::Pose& q) {
              all.push_back(q);
              return true;
            });
            const py::gil_scoped_release release;
            return fp.min_clearance(all);
          },
          py::arg("poses"), "The smallest footprint_clearance over the (x, y, yaw) rows.")
      .def(
          "footprint_motion_collides", &PyPlanner::motion_collides, py::arg("poses"),
          "For each motion between consecutive (x, y, yaw) rows: does the grown footprint collide?")
      .def(
          "min_clearance_along",
          [](const PyPlanner& p,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& points) {
            if (points.ndim() != 2 || points.shape(1) != 2)
              throw bevplan::InvalidArray("points must be an N x 2 array of (x, y)");
            const Eigen::Map<const bevplan::PointMatrix> view(points.data(), points.shape(0), 2);
            const py::gil_scoped_release release;
            return p.planner().min_clearance_along(view);
          },
          py::arg("points"),
          "The smallest EDT distance (m) along the polyline through the (x, y) rows, "
          "interpolated between cell centres.")
      .def_property_readonly("footprint_reach",
                             [](const PyPlanner& p) { return p.planner().footprint().reach(); });
}

void bind_views(PlannerClass& planner) {
  planner
      .def_property_readonly(
          "grid",
          [](const py::object& self) {
            const bevplan::GridView& g = self.cast<const PyPlanner&>().planner().grid();
            py::array_t<std::uint8_t> view(
                {g.rows(), g.cols()}, {static_cast<py::ssize_t>(g.row_stride()), py::ssize_t{1}},
                g.data(), self);
            py::detail::array_proxy(view.ptr())->flags &=
                ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
            return view;
          },
          "The planner's copy of the occupancy grid (uint8, read-only), taken at construction.")
      .def_property_readonly(
          "distance",
          [](const py::object& self) {
            return field_view(self.cast<const PyPlanner&>().planner().field().distance(), self);
          },
          "Distance (cells) from each cell to the nearest obstacle, float32, read-only.")
      .def_property_readonly(
          "potential",
          [](const py::object& self) {
            return field_view(self.cast<const PyPlanner&>().planner().field().potential(), self);
          },
          "Potential alpha / (d * r + eps) per cell, float32, read-only.")
      .def_property_readonly(
          "field_time", [](const PyPlanner& p) { return p.planner().field_time_s(); },
          "Seconds spent building the safety field.");
}

}  // namespace

void bind_rolling(py::module_& m) {
  py::native_enum<bevplan::RollingEvent>(m, "RollingEvent", "enum.Enum",
                                         "What one RollingPlanner update did.")
      .value("KEPT", bevplan::RollingEvent::Kept, "The current trajectory still holds.")
      .value("REPLANNED", bevplan::RollingEvent::Replanned,
             "A new trajectory, stitched onto the committed part of the old one.")
      .value("STOPPING", bevplan::RollingEvent::Stopping,
             "No valid plan this cycle: braking to rest short of what blocks the way.")
      .value("ARRIVED", bevplan::RollingEvent::Arrived, "At the goal, at rest.")
      .value("FAILED", bevplan::RollingEvent::Failed, "Nothing to drive: no plan yet.")
      .finalize();
  py::class_<bevplan::RollingOptions>(m, "RollingOptions")
      .def(py::init<>())
      .def_readwrite("cycle_budget", &bevplan::RollingOptions::cycle_budget)
      .def_readwrite("commit_time", &bevplan::RollingOptions::commit_time)
      .def_readwrite("off_track_distance", &bevplan::RollingOptions::off_track_distance)
      .def_readwrite("replan_period", &bevplan::RollingOptions::replan_period)
      .def_readwrite("hysteresis", &bevplan::RollingOptions::hysteresis)
      .def_readwrite("sensing_range", &bevplan::RollingOptions::sensing_range)
      .def_readwrite("confirm_updates", &bevplan::RollingOptions::confirm_updates)
      .def_readwrite("start_release", &bevplan::RollingOptions::start_release)
      .def("validate", &bevplan::RollingOptions::validate);
  py::class_<bevplan::RollingStep>(m, "RollingStep")
      .def_readonly("event", &bevplan::RollingStep::event)
      .def_readonly("reason", &bevplan::RollingStep::reason)
      .def_readonly("planning_time", &bevplan::RollingStep::planning_time)
      .def_property_readonly("samples", [](const bevplan::RollingStep& step) {
        return timed_arrays(step.trajectory);
      });
  py::class_<bevplan::RollingPlanner>(m, "RollingPlanner")
      .def(py::init<const bevplan::PlannerConfig&, const bevplan::Goal&,
                    const bevplan::RollingOptions&>(),
           py::arg("config"), py::arg("goal"), py::arg("options"))
      .def(py::init([](const bevplan::PlannerConfig& config, const DoubleArray& poses,
                       const bevplan::Goal& goal, const bevplan::RollingOptions& options) {
             if (poses.ndim() != 2 || poses.shape(1) != 3)
               throw bevplan::InvalidArray("route poses must be an N x 3 array of (x, y, yaw)");
             bevplan::Route route{{}, goal};
             auto p = poses.unchecked<2>();
             for (py::ssize_t i = 0; i < poses.shape(0); ++i)
               route.poses.push_back({p(i, 0), p(i, 1), p(i, 2)});
             return bevplan::RollingPlanner(config, route, options);
           }),
           py::arg("config"), py::arg("route"), py::arg("goal"), py::arg("options"))
      .def(
          "update",
          [](bevplan::RollingPlanner& rolling, const py::array& grid, double resolution,
             std::array<double, 5> state, int direction, double now, std::array<double, 2> origin) {
            const bevplan::GridView view = view_of(grid, resolution);
            const bevplan::VehicleState s{state[0], state[1], state[2],
                                          state[3], state[4], direction};
            const py::gil_scoped_release release;
            return rolling.update(view, s, now, bevplan::Pose{origin[0], origin[1], 0.0});
          },
          py::arg("grid"), py::arg("resolution"), py::arg("state"), py::arg("direction"),
          py::arg("now"), py::arg("origin"),
          "One cycle: the grid, the truck's (x, y, yaw, v, steering) and gear, the time, and "
          "where the grid's frame lies.")
      .def("set_goal", &bevplan::RollingPlanner::set_goal, py::arg("goal"));
}

PYBIND11_MODULE(_core, m) {
  m.doc() = "bevplan C++ core: safety field and grid searches (private; use the bevplan package)";
  m.attr("__version__") = BEVPLAN_VERSION;
  m.attr("MAX_CELLS") = bevplan::kMaxCells;
  m.attr("MAX_ABS_YAW") = bevplan::kMaxAbsYaw;
  m.attr("MIN_RESOLUTION") = bevplan::kMinResolution;
  m.attr("MAX_RESOLUTION") = bevplan::kMaxResolution;

  bind_errors_and_enums(m);
  bind_configs(m);
  bind_goal_and_results(m);
  bind_shape_checks(m);
  bind_planner(m);
  bind_rolling(m);
}
