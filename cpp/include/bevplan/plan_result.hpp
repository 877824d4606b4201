#pragma once
// What a planning query returns.
#include <Eigen/Core>

#include <cstdint>
#include <string>
#include "bevplan/speed_profile.hpp"

namespace bevplan {

/// Outcome of a query. Bad input is never a status: it throws InvalidInput before searching.
enum class Status {
  Success,    ///< a path was found; cells, points and cost are set
  NoPath,     ///< the search exhausted every reachable state without reaching the goal
  Timeout,    ///< max_expansions or max_planning_time ran out first
  Cancelled,  ///< Planner::cancel() stopped the query
};

const char* to_string(Status status) noexcept;

using CellMatrix = Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor>;
using PointMatrix = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;
using PoseMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct Timings {
  double field_s = 0.0;   ///< building the safety field (once per planner)
  double search_s = 0.0;  ///< this query's search
};

struct PlanResult {
  Status status = Status::NoPath;
  std::string message;  ///< why, for a non-success; empty on success
  CellMatrix cells;     ///< N x 2 (row, col), start first
  PointMatrix points;   ///< N x 2 (x, y) in metres: x = col * r, y = row * r
  PoseMatrix poses;     ///< kinematic: M x 3 (x, y, yaw) samples of the raw path, <= 0.1 m apart
  Eigen::VectorXi directions;  ///< kinematic: +1 forward / -1 reverse per pose
  Eigen::VectorXd curvatures;  ///< kinematic: curvature (1/m) of the motion arriving at each pose
  bool analytic = false;       ///< kinematic: the path ends with a Dubins / Reeds-Shepp shot
  /// kinematic: the raw path in time under the vehicle's limits (stops repeat a pose), and
  /// what it takes: speed_profile.execution_time, speed_profile.stops.
  SpeedProfile speed_profile;
  double cost = 0.0;            ///< total path cost (metres of length plus penalties)
  std::int64_t expansions = 0;  ///< states expanded (astar: the jump points expanded)
  Timings timings;

  bool ok() const noexcept { return status == Status::Success; }
};

}  // namespace bevplan
