// Plain 8-connected A* on (row, col): the paper's baseline, and the tests' reference.
#include <algorithm>
#include <cmath>
#include <limits>

#include "grid_astar.hpp"
#include "moves.hpp"
#include "search_common.hpp"

namespace bevplan {

SearchOutcome grid_astar(const GridView& grid, Cell start, Cell goal, double goal_tolerance,
                         const SearchLimits& limits, GridWorkspace& ws) {
  using detail::kClosed;
  using detail::kNoParent;
  const int cols = grid.cols();
  const auto n = static_cast<std::size_t>(grid.cell_count());
  const double r = grid.resolution();
  const detail::GoalTest at_goal(goal, goal_tolerance, r);
  const detail::GridHeuristic heuristic(goal, goal_tolerance, r);
  const double step_m[2] = {r, M_SQRT2 * r};  // straight, diagonal

  ws.begin(n);
  detail::OpenList open(ws.open);

  SearchOutcome out;
  const auto start_index = static_cast<std::uint32_t>(start.row * cols + start.col);
  ws.touch(start_index).g = 0.0f;
  open.push(heuristic(start.row, start.col), start_index);
  detail::LimitCheck limit(limits);

  while (!open.empty()) {
    const std::uint32_t s = open.pop();
    GridNode& node = ws[s];
    if (node.came_from & kClosed) continue;  // a stale duplicate
    const int row = static_cast<int>(s / cols);
    const int col = static_cast<int>(s % cols);
    if (at_goal(row, col)) {
      out.status = Status::Success;
      // The cost is summed again in double along the path: g is kept in float.
      for (Cell c{row, col};;) {
        out.path.push_back(c);
        const int dir = ws[static_cast<std::size_t>(c.row) * cols + c.col].came_from & ~kClosed;
        if (dir == kNoParent) break;
        out.cost += moves::length_cells(dir) * r;
        c = Cell{c.row - moves::kRow[dir], c.col - moves::kCol[dir]};
      }
      std::reverse(out.path.begin(), out.path.end());
      out.expansions = limit.expansions();
      return out;
    }
    if (limit.stopped(out)) return out;
    node.came_from |= kClosed;
    const double g = node.g;
    for (unsigned mask = moves::free_moves(grid, row, col); mask != 0; mask &= mask - 1) {
      const int dir = __builtin_ctz(mask);
      const int nr = row + moves::kRow[dir];
      const int nc = col + moves::kCol[dir];
      const auto ns = static_cast<std::uint32_t>(nr * cols + nc);
      GridNode& next = ws.touch(ns);
      if (next.came_from & kClosed) continue;
      const double ng = g + step_m[dir & 1];
      if (ng < next.g) {
        next.g = static_cast<float>(ng);
        next.came_from = static_cast<std::uint8_t>(dir);
        open.push(ng + heuristic(nr, nc), ns);
      }
    }
  }
  out.status = Status::NoPath;
  out.message = "goal is not reachable from start: every reachable cell was expanded";
  out.expansions = limit.expansions();
  return out;
}

}  // namespace bevplan
