#pragma once
// Plain 8-connected A* without corner cutting: the reference the tests hold jump point search
// (the `astar` profile) to.
#include <limits>

#include "search.hpp"

namespace bevplan {

/// A cell of plain A* (grid_astar).
struct GridNode {
  float g;                 ///< best cost so far
  std::uint16_t stamp;     ///< the query that last touched the cell
  std::uint8_t came_from;  ///< move into the cell; flags in the high bits
  std::uint8_t fault_in;   ///< see NodeTable::touch
  static GridNode fresh() { return {std::numeric_limits<float>::infinity(), 0, 8, 0}; }
};
using GridWorkspace = NodeTable<GridNode>;

/// 8-connected A* without corner cutting; step cost = step length in metres. Expands every cell
/// it settles: the plain reference for jump_point_search.
SearchOutcome grid_astar(const GridView& grid, Cell start, Cell goal, double goal_tolerance,
                         const SearchLimits& limits, GridWorkspace& ws);

}  // namespace bevplan
