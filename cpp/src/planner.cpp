#include "bevplan/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "bevplan/errors.hpp"
#include "bevplan/kinematic_search.hpp"

namespace bevplan {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string describe(const Cell& c) {
  return "(" + std::to_string(c.row) + ", " + std::to_string(c.col) + ")";
}

std::vector<std::uint8_t> copy_rows(const GridView& grid) {
  if (grid.data() == nullptr || grid.rows() <= 0 || grid.cols() <= 0)
    throw InvalidMap("planner needs a non-empty grid view");
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(grid.cell_count()));
  for (int row = 0; row < grid.rows(); ++row)
    std::copy_n(grid.data() + static_cast<std::ptrdiff_t>(row) * grid.row_stride(), grid.cols(),
                cells.begin() + static_cast<std::ptrdiff_t>(row) * grid.cols());
  return cells;
}

/// A query stopped by Planner::cancel() stops as if out of time; it is reported as cancelled.
PlanResult cancelled_or(PlanResult result, const SearchLimits& limits) {
  if (result.status == Status::Timeout && limits.cancelled()) {
    result.status = Status::Cancelled;
    result.message = "cancelled by Planner::cancel()";
  }
  return result;
}

}  // namespace

Planner::Planner(const GridView& grid, const PlannerConfig& config)
    : cells_(copy_rows(grid)),
      grid_(cells_, grid.rows(), grid.cols(), grid.resolution()),
      config_(config) {
  config_.validate();
  const auto t0 = std::chrono::steady_clock::now();
  // Built for every profile: the paper search pays it, and clearance metrics read it.
  field_ = SafetyField(grid_, config_.alpha, config_.eps);
  // The map set-up of the other profiles counts in the field time too.
  if (config_.profile == Profile::AStar) bits_ = GridBits(grid_);
  if (config_.profile == Profile::Kinematic) {
    footprint();
    // Coarse blocks of about half a metre: fine enough for a truck-sized body.
    const int block = std::max(1, static_cast<int>(std::lround(0.5 / grid_.resolution())));
    // Every point of the body, the rear axle centre included, lies at least this far inside it.
    const VehicleConfig& v = config_.vehicle;
    const double inradius = std::min({v.width / 2, v.rear_overhang, v.length - v.rear_overhang});
    heuristics_.to_goal = ObstacleHeuristic(
        grid_, field_, block, config_.alpha, config_.eps, config_.kinematic.safety_weight,
        inradius + config_.kinematic.footprint_margin, inradius);
    heuristics_.to_start = heuristics_.to_goal;
  }
  field_time_s_ = seconds_since(t0);
}

const FootprintChecker& Planner::footprint() const {
  // Its per-row obstacle counts cost 4 bytes a cell: the grid profiles build it only if asked.
  std::call_once(footprint_once_, [this] {
    footprint_ = std::make_unique<FootprintChecker>(grid_, field_, config_.vehicle,
                                                    config_.kinematic.footprint_margin);
  });
  return *footprint_;
}

SearchLimits Planner::limits_from_now() const {
  SearchLimits limits;
  limits.max_expansions = config_.max_expansions;
  // A budget beyond kUnlimitedTime is no limit: the clock's nanoseconds would overflow.
  if (config_.max_planning_time < kUnlimitedTime)
    limits.deadline = std::chrono::steady_clock::now() +
                      std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                          std::chrono::duration<double>(config_.max_planning_time));
  limits.cancel = &cancel_epoch_;
  limits.cancel_epoch = cancel_epoch_.load();
  return limits;
}

void Planner::cancel() const noexcept { cancel_epoch_.fetch_add(1); }

Cell Planner::cell_of(const Pose& pose, const char* name) const {
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.yaw))
    throw OutOfBounds(std::string(name) + " pose is not finite");
  const double r = grid_.resolution();
  const double row = std::round(pose.y / r), col = std::round(pose.x / r);
  if (row < 0 || col < 0 || row >= grid_.rows() || col >= grid_.cols())
    throw OutOfBounds(std::string(name) + " (" + std::to_string(pose.x) + ", " +
                      std::to_string(pose.y) + ") m is outside the " +
                      std::to_string(grid_.cols() * r) + " x " + std::to_string(grid_.rows() * r) +
                      " m map");
  return Cell{static_cast<int>(row), static_cast<int>(col)};
}

void Planner::check_pose(const Pose& pose, const char* name) const {
  check_endpoint(cell_of(pose, name), name);
  if (footprint().collides(pose))
    throw Occupied(std::string(name) +
                   " pose: the vehicle footprint (grown by footprint_margin) "
                   "covers an obstacle or leaves the map");
}

PlanResult Planner::plan_pose(const Pose& start, const Goal& goal) const {
  goal.validate();
  const Cell start_cell = cell_of(start, "start");
  const Cell goal_cell = cell_of(goal.pose, "goal");
  if (config_.profile != Profile::Kinematic) {
    if (goal.approach_length > 0)
      throw InvalidConfig("goal.approach_length needs the kinematic profile");
    return plan(start_cell, goal_cell);
  }
  check_pose(start, "start");
  check_pose(goal.pose, "goal");
  const KinematicConfig& k = config_.kinematic;
  const ResolvedGoal resolved{
      goal, goal.position_tolerance.value_or(k.goal_position_tolerance),
      goal.heading_tolerance_deg.value_or(k.goal_heading_tolerance_deg) * M_PI / 180.0};
  const auto t0 = std::chrono::steady_clock::now();
  const SearchLimits limits = limits_from_now();  // waiting for a turn counts too
  KinematicOutcome outcome;
  {
    const std::lock_guard<std::mutex> lock(workspace_mutex_);
    outcome = kinematic_search(grid_, footprint(), heuristics_, config_, start, resolved, limits);
  }
  return cancelled_or(finish(std::move(outcome), t0), limits);
}

PlanResult Planner::finish(KinematicOutcome&& outcome,
                           std::chrono::steady_clock::time_point t0) const {
  PlanResult result;
  result.status = outcome.status;
  result.message = std::move(outcome.message);
  result.cost = outcome.cost;
  result.expansions = outcome.expansions;
  result.analytic = outcome.analytic;
  const auto n = static_cast<Eigen::Index>(outcome.samples.size());
  result.poses.resize(n, 3);
  result.directions.resize(n);
  result.curvatures.resize(n);
  result.points.resize(n, 2);
  std::vector<Cell> cells;
  const double r = grid_.resolution();
  for (Eigen::Index i = 0; i < n; ++i) {
    const PathSample& s = outcome.samples[static_cast<std::size_t>(i)];
    result.poses.row(i) << s.pose.x, s.pose.y, s.pose.yaw;
    result.points.row(i) << s.pose.x, s.pose.y;
    result.directions(i) = s.direction;
    result.curvatures(i) = s.curvature;
    const Cell c{static_cast<int>(std::lround(s.pose.y / r)),
                 static_cast<int>(std::lround(s.pose.x / r))};
    if (cells.empty() || cells.back() != c) cells.push_back(c);
  }
  result.cells.resize(static_cast<Eigen::Index>(cells.size()), 2);
  for (std::size_t i = 0; i < cells.size(); ++i)
    result.cells.row(static_cast<Eigen::Index>(i)) << cells[i].row, cells[i].col;
  result.timings.field_s = field_time_s_;
  result.timings.search_s = seconds_since(t0);
  return result;
}

void Planner::check_endpoint(const Cell& cell, const char* name) const {
  if (!grid_.contains(cell))
    throw OutOfBounds(std::string(name) + " " + describe(cell) + " is outside the " +
                      std::to_string(grid_.rows()) + " x " + std::to_string(grid_.cols()) + " map");
  if (grid_.occupied(cell))
    throw Occupied(std::string(name) + " " + describe(cell) + " is on an obstacle cell");
}

PlanResult Planner::plan(Cell start, Cell goal) const {
  if (config_.profile == Profile::Kinematic)
    throw InvalidConfig("the kinematic profile plans between poses (x, y, yaw): use plan_pose");
  check_endpoint(start, "start");
  check_endpoint(goal, "goal");
  const auto t0 = std::chrono::steady_clock::now();
  const SearchLimits limits = limits_from_now();
  SearchOutcome outcome;
  {
    const std::lock_guard<std::mutex> lock(workspace_mutex_);
    outcome = config_.profile == Profile::AStar
                  ? jump_point_search(grid_, bits_, start, goal, config_.goal_tolerance, limits,
                                      jump_workspace_)
                  : paper_search(grid_, field_, config_, start, goal, limits, paper_workspace_);
  }
  return cancelled_or(finish(std::move(outcome), t0), limits);
}

PlanResult Planner::finish(SearchOutcome&& outcome,
                           std::chrono::steady_clock::time_point t0) const {
  PlanResult result;
  result.status = outcome.status;
  result.message = std::move(outcome.message);
  result.cost = outcome.cost;
  result.expansions = outcome.expansions;
  const auto n = static_cast<Eigen::Index>(outcome.path.size());
  result.cells.resize(n, 2);
  result.points.resize(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Cell& c = outcome.path[static_cast<std::size_t>(i)];
    result.cells.row(i) << c.row, c.col;
    result.points.row(i) << c.col * grid_.resolution(), c.row * grid_.resolution();
  }
  result.timings.field_s = field_time_s_;
  result.timings.search_s = seconds_since(t0);
  return result;
}

}  // namespace bevplan
