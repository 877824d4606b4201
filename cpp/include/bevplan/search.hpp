#pragma once
// The two grid searches behind the planner. Each is a free function over a borrowed grid so it
// can be tested alone; the Planner validates input and owns the reusable buffers.
#include <array>
#include <chrono>
#include <cstdint>
#include <limits>
#include <memory>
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

/// Buffers reused across queries (one allocation per planner). A query does not clear them:
/// each cell carries the number of the query that last touched it, and a cell from an older
/// query reads as unvisited, so the work per query follows the states it reaches, not the map.
struct SearchWorkspace {
  // g and came_from are left uninitialised (touch() sets a cell's states before first use), so
  // their pages cost nothing until a search reaches them.
  std::unique_ptr<float[]> g;                 ///< best cost so far per state (float: 4 bytes)
  std::unique_ptr<std::uint8_t[]> came_from;  ///< move into a state; flags in the high bits
  std::vector<std::uint16_t> stamp;           ///< per cell: the query that last touched it
  std::uint16_t query = 0;
  /// The open list's storage: radix-heap buckets of (quantised f, state), kept across queries.
  struct QueueEntry {
    std::uint64_t key;
    std::uint32_t state;
  };
  std::array<std::vector<QueueEntry>, 65> buckets;

  /// Sizes the buffers for `cells` cells of `states_per_cell` states and starts a new query.
  void begin(std::size_t cells, int states_per_cell);
  /// Makes the states of `cell` current for this query (unvisited if last touched earlier).
  void touch(std::size_t cell) {
    if (stamp[cell] == query) return;
    stamp[cell] = query;
    const std::size_t first = cell * static_cast<std::size_t>(per_cell_);
    for (int i = 0; i < per_cell_; ++i) {
      g[first + i] = std::numeric_limits<float>::infinity();
      came_from[first + i] = 8;  // detail::kNoParent
    }
  }

 private:
  int per_cell_ = 1;
};

/// 8-connected A* without corner cutting; step cost = step length in metres.
SearchOutcome grid_astar(const GridView& grid, Cell start, Cell goal, double goal_tolerance,
                         const SearchLimits& limits, SearchWorkspace& ws);

/// The paper's search over (row, col, heading) with steering penalty, pruning and potential.
/// `heuristic_ws` holds the lazily computed relaxed cost-to-go (its own buffers).
SearchOutcome paper_search(const GridView& grid, const SafetyField& field,
                           const PlannerConfig& config, Cell start, Cell goal,
                           const SearchLimits& limits, SearchWorkspace& ws,
                           SearchWorkspace& heuristic_ws);

}  // namespace bevplan
