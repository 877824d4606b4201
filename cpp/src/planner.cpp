#include "bevplan/planner.hpp"

#include <chrono>
#include <string>

#include "bevplan/errors.hpp"

namespace bevplan {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string describe(const Cell& c) {
  return "(" + std::to_string(c.row) + ", " + std::to_string(c.col) + ")";
}

}  // namespace

Planner::Planner(const GridView& grid, const PlannerConfig& config)
    : grid_(grid), config_(config) {
  if (grid.data() == nullptr || grid.rows() <= 0 || grid.cols() <= 0)
    throw InvalidMap("planner needs a non-empty grid view");
  config_.validate();
  const auto t0 = std::chrono::steady_clock::now();
  // Built for every profile: the paper search pays it, and clearance metrics read it.
  field_ = SafetyField(grid_, config_.alpha, config_.eps);
  field_time_s_ = seconds_since(t0);
}

void Planner::check_endpoint(const Cell& cell, const char* name) const {
  if (!grid_.contains(cell))
    throw OutOfBounds(std::string(name) + " " + describe(cell) + " is outside the " +
                      std::to_string(grid_.rows()) + " x " + std::to_string(grid_.cols()) +
                      " map");
  if (grid_.occupied(cell))
    throw Occupied(std::string(name) + " " + describe(cell) + " is on an obstacle cell");
}

PlanResult Planner::plan(Cell start, Cell goal) const {
  check_endpoint(start, "start");
  check_endpoint(goal, "goal");
  const auto t0 = std::chrono::steady_clock::now();
  SearchLimits limits;
  limits.max_expansions = config_.max_expansions;
  limits.deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double>(config_.max_planning_time));

  SearchOutcome outcome;
  {
    const std::lock_guard<std::mutex> lock(workspace_mutex_);
    outcome = config_.profile == Profile::AStar
                  ? grid_astar(grid_, start, goal, config_.goal_tolerance, limits, workspace_)
                  : paper_search(grid_, field_, config_, start, goal, limits, workspace_);
  }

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
