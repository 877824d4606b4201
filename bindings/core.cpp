// bevplan._core: the thin pybind11 layer over the C++ library. It only converts: numpy grids
// are viewed in place, planning runs with the GIL released, C++ errors become Python ones.
#include <pybind11/eigen.h>
#include <pybind11/native_enum.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <string>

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

/// A planner that keeps the numpy array it views alive.
class PyPlanner {
 public:
  PyPlanner(const py::array& grid, double resolution, const bevplan::PlannerConfig& config)
      : array_(checked_grid(grid)),
        planner_(bevplan::GridView(static_cast<const std::uint8_t*>(array_.data()),
                                   static_cast<int>(array_.shape(0)),
                                   static_cast<int>(array_.shape(1)), resolution,
                                   array_.strides(0)),
                 config) {}

  bevplan::PlanResult plan(std::array<int, 2> start, std::array<int, 2> goal) const {
    return planner_.plan({start[0], start[1]}, {goal[0], goal[1]});
  }

  const bevplan::Planner& planner() const { return planner_; }

 private:
  py::array array_;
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

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "bevplan C++ core: safety field and grid searches (private; use the bevplan package)";
  m.attr("__version__") = BEVPLAN_VERSION;

  // Exceptions: the base is registered first so that the more specific ones win.
  auto& invalid_input =
      py::register_exception<bevplan::InvalidInput>(m, "InvalidInputError", PyExc_ValueError);
  py::register_exception<bevplan::InvalidMap>(m, "InvalidMapError", invalid_input);
  py::register_exception<bevplan::InvalidConfig>(m, "InvalidConfigError", invalid_input);
  py::register_exception<bevplan::OutOfBounds>(m, "OutOfBoundsError", invalid_input);
  py::register_exception<bevplan::Occupied>(m, "OccupiedError", invalid_input);

  py::native_enum<bevplan::Status>(m, "Status", "enum.Enum",
                                   "Outcome of a planning query.")
      .value("SUCCESS", bevplan::Status::Success, "A path was found.")
      .value("NO_PATH", bevplan::Status::NoPath,
             "Every reachable state was expanded without reaching the goal.")
      .value("TIMEOUT", bevplan::Status::Timeout,
             "max_expansions or max_planning_time ran out first.")
      .finalize();

  py::native_enum<bevplan::Profile>(m, "Profile", "enum.Enum", "Which search runs.")
      .value("ASTAR", bevplan::Profile::AStar, "Plain 8-connected A*, minimum length.")
      .value("PAPER", bevplan::Profile::Paper,
             "The paper's (row, col, heading) search with steering and potential costs.")
      .finalize();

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
      .def("validate", &bevplan::PlannerConfig::validate,
           "Raise InvalidConfigError naming the first bad value.");

  py::class_<bevplan::PlanResult>(m, "PlanResult", "Raw result of one query.")
      .def_readonly("status", &bevplan::PlanResult::status)
      .def_readonly("message", &bevplan::PlanResult::message)
      .def_readonly("cells", &bevplan::PlanResult::cells)
      .def_readonly("points", &bevplan::PlanResult::points)
      .def_readonly("cost", &bevplan::PlanResult::cost)
      .def_readonly("expansions", &bevplan::PlanResult::expansions)
      .def_property_readonly("field_time",
                             [](const bevplan::PlanResult& r) { return r.timings.field_s; })
      .def_property_readonly("search_time",
                             [](const bevplan::PlanResult& r) { return r.timings.search_s; });

  py::class_<PyPlanner>(m, "Planner", "A map, its safety field and the searches over it.")
      .def(py::init<const py::array&, double, const bevplan::PlannerConfig&>(), py::arg("grid"),
           py::arg("resolution"), py::arg("config"),
           R"doc(Build a planner over ``grid`` without copying it.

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
           py::call_guard<py::gil_scoped_release>(),
           R"doc(Plan from ``start`` to ``goal``, each (row, col). The GIL is released.

Raises
------
OutOfBoundsError, OccupiedError
)doc")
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
      .def_property_readonly("field_time",
                             [](const PyPlanner& p) { return p.planner().field_time_s(); },
                             "Seconds spent building the safety field.");
}
