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
#include "bevplan/grid_bits.hpp"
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

/// The open list's storage, kept across queries: radix-heap buckets of (quantised f, state).
struct OpenListStorage {
  struct Entry {
    std::uint64_t key;
    std::uint32_t state;
  };
  std::array<std::vector<Entry>, 65> buckets;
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
  OpenListStorage open;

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

/// Jump point search's buffers: everything it keeps about a cell in one 12-byte record, because
/// its jump points lie far apart and each record would otherwise cost a cache miss per array.
struct JumpPointWorkspace {
  struct Node {
    float g;                 ///< best cost so far
    std::uint32_t parent;    ///< the jump point the run into this cell started from
    std::uint16_t stamp;     ///< the query that last touched the cell
    std::uint8_t came_from;  ///< direction of that run; flags in the high bits
  };
  struct Free {
    void operator()(Node* p) const noexcept;
  };
  /// calloc'd: the zero pages (stamp 0 = never touched) are only faulted in as a search reaches
  /// them, so a short query on a big map costs no more than it touches.
  std::unique_ptr<Node[], Free> nodes;
  std::size_t cells = 0;
  std::uint16_t query = 0;
  OpenListStorage open;

  /// Sizes the buffers for `cell_count` cells and starts a new query.
  void begin(std::size_t cell_count);
  /// The record of `cell`, reset to unvisited if an older query last touched it.
  Node& touch(std::size_t cell) {
    Node& n = nodes[cell];
    if (n.stamp != query) n = Node{std::numeric_limits<float>::infinity(), 0, query, 8};
    return n;
  }
};

/// 8-connected A* without corner cutting; step cost = step length in metres. Expands every cell
/// it settles: the plain reference for jump_point_search.
SearchOutcome grid_astar(const GridView& grid, Cell start, Cell goal, double goal_tolerance,
                         const SearchLimits& limits, SearchWorkspace& ws);

/// The `astar` profile's search: the same problem and optimal length as grid_astar, solved by
/// jump point search (expansions count the jump points expanded). The path may be a different
/// one of equal length.
/// `bits` must be GridBits(grid).
SearchOutcome jump_point_search(const GridView& grid, const GridBits& bits, Cell start, Cell goal,
                                double goal_tolerance, const SearchLimits& limits,
                                JumpPointWorkspace& ws);

/// The paper's search over (row, col, heading) with steering penalty, pruning and potential.
/// `heuristic_ws` holds the lazily computed relaxed cost-to-go (its own buffers).
SearchOutcome paper_search(const GridView& grid, const SafetyField& field,
                           const PlannerConfig& config, Cell start, Cell goal,
                           const SearchLimits& limits, SearchWorkspace& ws,
                           SearchWorkspace& heuristic_ws);

}  // namespace bevplan
