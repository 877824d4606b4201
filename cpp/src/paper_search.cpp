// The paper's search over (row, col, heading): step cost = length + steer_weight * delta +
// potential of the new cell; turns above max_steer_diff_deg are pruned.
#include <algorithm>
#include <cmath>
#include <limits>

#include "bevplan/moves.hpp"
#include "bevplan/search.hpp"
#include "search_common.hpp"

namespace bevplan {

namespace {

/// Lower bound on the cost to the goal, consistent under every move: each step covers at most
/// its own length of octile distance and at most one Chebyshev cell, and pays at least the
/// smallest potential of any free cell.
struct PaperHeuristic {
  Cell goal;
  double r;
  double min_potential;
  double tolerance;
  double operator()(int row, int col) const {
    const int dr = std::abs(row - goal.row);
    const int dc = std::abs(col - goal.col);
    if (tolerance > 0.0) return std::max(0.0, std::hypot(dr, dc) * r - tolerance);
    return moves::octile(dr, dc) * r + std::max(dr, dc) * min_potential;
  }
};

}  // namespace

SearchOutcome paper_search(const GridView& grid, const SafetyField& field,
                           const PlannerConfig& config, Cell start, Cell goal,
                           const SearchLimits& limits, SearchWorkspace& ws) {
  using detail::kClosed;
  using detail::kNoParent;
  const int cols = grid.cols();
  const double r = grid.resolution();
  const std::size_t n_states = static_cast<std::size_t>(grid.cell_count()) * moves::kCount;
  const detail::GoalTest at_goal(goal, config.goal_tolerance, r);
  const PaperHeuristic heuristic{goal, r, field.min_free_potential(), config.goal_tolerance};
  // Turns allowed by the pruning rule, and what each costs.
  const int max_delta = std::min(
      4, static_cast<int>(std::floor(config.max_steer_diff_deg / 45.0 + 1e-9)));
  const cv::Mat& potential = field.potential();

  SearchOutcome out;
  detail::LimitCheck limit(limits);
  if (at_goal(start.row, start.col)) {
    out.status = Status::Success;
    out.path.push_back(start);
    return out;
  }

  ws.g.assign(n_states, std::numeric_limits<double>::infinity());
  ws.came_from.assign(n_states, kNoParent);
  detail::OpenList open(ws.open);

  // Relaxes the move from cell (row, col) along dir2, having arrived with heading `from_dir`
  // (kNoParent at the start, where the turn is free).
  const auto relax = [&](int row, int col, double g, int from_dir, int dir2) {
    const int delta = from_dir == kNoParent ? 0 : moves::heading_delta(from_dir, dir2);
    if (delta > max_delta || !moves::can_move(grid, row, col, dir2)) return;
    const int nr = row + moves::kRow[dir2];
    const int nc = col + moves::kCol[dir2];
    const auto ns = static_cast<std::uint32_t>((nr * cols + nc) * moves::kCount + dir2);
    if (ws.came_from[ns] & kClosed) return;
    const double ng = g + moves::length_cells(dir2) * r + config.steer_weight * delta +
                      static_cast<double>(potential.at<float>(nr, nc));
    if (ng < ws.g[ns]) {
      ws.g[ns] = ng;
      ws.came_from[ns] = static_cast<std::uint8_t>(from_dir);
      open.push({ng + heuristic(nr, nc), ng, ns});
    }
  };

  // The start has no heading: expand it once, every direction at no steering cost.
  if (limit.exhausted(out.message)) {
    out.status = Status::Timeout;
    return out;
  }
  for (int dir2 = 0; dir2 < moves::kCount; ++dir2) relax(start.row, start.col, 0.0, kNoParent, dir2);

  while (!open.empty()) {
    const auto node = open.pop();
    const std::uint32_t s = node.state;
    if (ws.came_from[s] & kClosed) continue;  // a stale duplicate
    const int dir = static_cast<int>(s % moves::kCount);
    const int cell = static_cast<int>(s / moves::kCount);
    const int row = cell / cols;
    const int col = cell % cols;
    if (at_goal(row, col)) {
      out.status = Status::Success;
      out.cost = ws.g[s];
      // Walk back: the state's cell, then the cell it came from, until the start.
      std::uint32_t state = s;
      for (;;) {
        const int d = static_cast<int>(state % moves::kCount);
        const int c = static_cast<int>(state / moves::kCount);
        const Cell here{c / cols, c % cols};
        out.path.push_back(here);
        const Cell prev{here.row - moves::kRow[d], here.col - moves::kCol[d]};
        const int prev_dir = ws.came_from[state] & ~kClosed;
        if (prev_dir == kNoParent) {
          out.path.push_back(prev);
          break;
        }
        state = static_cast<std::uint32_t>((prev.row * cols + prev.col) * moves::kCount + prev_dir);
      }
      std::reverse(out.path.begin(), out.path.end());
      out.expansions = limit.expansions();
      return out;
    }
    if (limit.exhausted(out.message)) {
      out.status = Status::Timeout;
      out.expansions = limit.expansions();
      return out;
    }
    ws.came_from[s] |= kClosed;
    for (int dir2 = 0; dir2 < moves::kCount; ++dir2) relax(row, col, node.g, dir, dir2);
  }
  out.status = Status::NoPath;
  out.message = "goal is not reachable from start under the steering limit of " +
                std::to_string(config.max_steer_diff_deg) + " degrees per step";
  out.expansions = limit.expansions();
  return out;
}

}  // namespace bevplan
