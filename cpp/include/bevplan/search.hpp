#pragma once
// The two grid searches behind the planner. Each is a free function over a borrowed grid so it
// can be tested alone; the Planner validates input and owns the reusable buffers.
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "bevplan/config.hpp"
#include "bevplan/grid_view.hpp"
#include "bevplan/plan_result.hpp"
#include "bevplan/safety_field.hpp"

namespace bevplan {

/// When a search must give up.
struct SearchLimits {
  std::int64_t max_expansions = 0;  ///< 0 = no limit
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
};

/// Raw search outcome: the path as cells, start first.
struct SearchOutcome {
  Status status = Status::NoPath;
  std::string message;
  std::vector<Cell> path;
  double cost = 0.0;
  std::int64_t expansions = 0;
};

/// Buffers reused across queries (one allocation per planner, grown on demand).
struct SearchWorkspace {
  std::vector<double> g;
  std::vector<std::uint8_t> came_from;  ///< direction of the move into a state; flags in high bits
  struct Node {
    double f;
    double g;
    std::uint32_t state;
  };
  std::vector<Node> open;
};

/// 8-connected A* without corner cutting; step cost = step length in metres.
SearchOutcome grid_astar(const GridView& grid, Cell start, Cell goal, double goal_tolerance,
                         const SearchLimits& limits, SearchWorkspace& ws);

/// The paper's search over (row, col, heading) with steering penalty, pruning and potential.
SearchOutcome paper_search(const GridView& grid, const SafetyField& field,
                           const PlannerConfig& config, Cell start, Cell goal,
                           const SearchLimits& limits, SearchWorkspace& ws);

}  // namespace bevplan
