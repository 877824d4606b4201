// The paper's search over (row, col, heading): step cost = length + steer_weight * delta +
// potential of the new cell; turns above max_steer_diff_deg are pruned.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <system_error>
#include <vector>

#include "bevplan/moves.hpp"
#include "bevplan/search.hpp"
#include "relaxed_cost_to_go.hpp"
#include "search_common.hpp"

namespace bevplan {

namespace {

/// Maps of at least this many cells start the relaxed search on a helper thread (when
/// search_threads allows): below it the thread costs more than it saves.
constexpr std::int64_t kOverlapCells = std::int64_t{1} << 20;
/// Forward expansions between the forward search's looks at the helper's progress.
constexpr std::int64_t kForwardRound = 16384;

}  // namespace

SearchOutcome paper_search(const GridView& grid, const SafetyField& field,
                           const PlannerConfig& config, Cell start, Cell goal,
                           const SearchLimits& limits, PaperWorkspace& ws) {
  using detail::kClosed;
  using detail::kNoParent;
  const int cols = grid.cols();
  const double r = grid.resolution();
  const detail::GoalTest at_goal(goal, config.goal_tolerance, r);
  // Turns allowed by the pruning rule.
  const int max_delta =
      std::min(4, static_cast<int>(std::floor(config.max_steer_diff_deg / 45.0 + 1e-9)));
  unsigned allowed[moves::kCount] = {};  // per heading: the directions within max_delta
  for (int d = 0; d < moves::kCount; ++d)
    for (int d2 = 0; d2 < moves::kCount; ++d2)
      if (moves::heading_delta(d, d2) <= max_delta) allowed[d] |= 1u << d2;
  // Length plus steering of a move along d2 after heading d (index 8: from the start, no turn).
  double move_cost[moves::kCount + 1][moves::kCount];
  for (int d = 0; d <= moves::kCount; ++d)
    for (int d2 = 0; d2 < moves::kCount; ++d2)
      move_cost[d][d2] = moves::length_cells(d2) * r +
                         (d == kNoParent ? 0.0 : config.steer_weight * moves::heading_delta(d, d2));

  SearchOutcome out;
  detail::LimitCheck limit(limits);
  if (at_goal(start.row, start.col)) {
    out.status = Status::Success;
    out.path.push_back(start);
    return out;
  }

  ws.begin(static_cast<std::size_t>(grid.cell_count()));
  detail::OpenList open(ws.open);
  const float* dist = field.distance().ptr<float>(0);  // continuous: created by the field
  detail::RelaxedCostToGo heuristic(grid, field, at_goal, goal, config.goal_tolerance, start, ws,
                                    limits);
  // A cell's record with its potential filled in.
  const auto node_of = [&](std::uint32_t cell) -> PaperNode& {
    PaperNode& n = ws.touch_forward(cell);
    if (n.potential < 0) n.potential = field.potential_of(dist[cell]);
    return n;
  };

  // Per heading, the three directions a turn of at most 45 degrees allows, in increasing order.
  int three_moves[moves::kCount][3];
  for (int d = 0; d < moves::kCount; ++d) {
    int k = 0;
    for (int d2 = 0; d2 < moves::kCount; ++d2)
      if (moves::heading_delta(d, d2) <= 1) three_moves[d][k++] = d2;
  }
  // Index offsets of the eight moves.
  std::ptrdiff_t offset[moves::kCount];
  for (int d = 0; d < moves::kCount; ++d) offset[d] = moves::kRow[d] * cols + moves::kCol[d];

  // On a big map the relaxed search starts on a helper thread while this one begins with a
  // weaker estimate (phase 1): the distance to the goal at the least cost a step can have. Both
  // are consistent, so states expanded with it are final too, and on a road nearly all of them
  // are states the search expands anyway. When the helper has closed the start (checked at the
  // end of each of this thread's rounds, so the switch comes at the same point on every run),
  // the open states are keyed again with the relaxed cost-to-go (phase 2).
  bool phase1 = config.search_threads >= 2 && grid.cell_count() >= kOverlapCells;
  const std::uint32_t start_cell = static_cast<std::uint32_t>(start.row * cols + start.col);
  std::optional<detail::BackgroundCostToGo> background;
  if (phase1) {
    try {
      background.emplace(heuristic, start_cell);
    } catch (const std::system_error&) {  // no thread to be had: plan on this one alone
      phase1 = false;
    }
  }
  const detail::GridHeuristic length_to_goal(goal, config.goal_tolerance, r);
  // With no tolerance, each remaining step also pays at least the smallest potential (less a
  // little: the searches keep potentials in float).
  const double least_potential =
      config.goal_tolerance > 0.0 ? 0.0 : field.min_free_potential() * (1.0 - 1e-6);
  const auto phase1_estimate = [&](std::uint32_t cell) {
    const int row = static_cast<int>(cell) / cols, col = static_cast<int>(cell) % cols;
    const int steps = std::max(std::abs(row - goal.row), std::abs(col - goal.col));
    return length_to_goal(row, col) + steps * least_potential;
  };
  std::int64_t round_end = kForwardRound;  // expansions at the end of this thread's round
  std::vector<std::uint32_t> rekeyed;

  // Relaxes the move from `cell` along dir2, having arrived with heading `from_dir` (kNoParent
  // at the start, where the turn is free).
  const auto relax = [&](std::uint32_t from, double g, int from_dir, int dir2)
      __attribute__((always_inline)) {
    const auto cell = static_cast<std::uint32_t>(from + offset[dir2]);
    PaperNode& n = node_of(cell);
    const double ng = g + move_cost[from_dir][dir2] + n.potential;
    if (ng < n.g[dir2]) {  // never for an expanded state: its g reads 0
      n.g[dir2] = static_cast<float>(ng);
      n.came_from[dir2] = static_cast<std::uint8_t>(from_dir);
      if (phase1) {
        open.push(ng + phase1_estimate(cell),
                  cell * moves::kCount + static_cast<std::uint32_t>(dir2));
        return;
      }
      if (n.cost_to_go < 0) n.cost_to_go = static_cast<float>(heuristic(cell));
      if (n.cost_to_go == std::numeric_limits<float>::infinity()) return;  // goal not reachable
      open.push(ng + n.cost_to_go, cell * moves::kCount + static_cast<std::uint32_t>(dir2));
    }
  };

  // The start has no heading: expand it once, every direction at no steering cost.
  if (limit.stopped(out)) return out;
  for (unsigned m = moves::free_moves(grid, start.row, start.col); m != 0; m &= m - 1)
    relax(start_cell, 0.0, kNoParent, __builtin_ctz(m));

  while (!open.empty()) {
    const std::uint32_t s = open.pop();
    const int dir = static_cast<int>(s % moves::kCount);
    const auto cell = s / moves::kCount;
    PaperNode& n = ws[cell];
    if (n.came_from[dir] & kClosed) continue;  // a stale duplicate
    if (phase1 && limit.expansions() >= round_end) {
      if (!background->rounds().finished_by(static_cast<int>(round_end / kForwardRound) - 1)) {
        round_end += kForwardRound;
      } else {  // phase 2: the helper is done; key the open states with the relaxed cost-to-go
        background->join();
        background.reset();
        phase1 = false;
        rekeyed.clear();
        rekeyed.push_back(s);
        while (!open.empty()) rekeyed.push_back(open.pop());
        open.clear();
        for (const std::uint32_t state : rekeyed) {
          const int d = static_cast<int>(state % moves::kCount);
          const auto c = state / moves::kCount;
          PaperNode& m = ws[c];
          if (m.came_from[d] & kClosed) continue;
          if (m.cost_to_go < 0) m.cost_to_go = static_cast<float>(heuristic(c));
          if (m.cost_to_go == std::numeric_limits<float>::infinity()) continue;
          open.push(static_cast<double>(m.g[d]) + m.cost_to_go, state);
        }
        continue;
      }
    }
    if (!phase1 && heuristic.out_of_time()) {
      // Cells reached since then carry the stand-in 0, not their cost-to-go: a goal popped now
      // might not be the best, so stop as the deadline says.
      out.status = Status::Timeout;
      out.message =
          "max_planning_time reached after " + std::to_string(limit.expansions()) + " expansions";
      out.expansions = limit.expansions();
      return out;
    }
    if (!n.known) {  // each cell is popped for several headings: work these out once
      const int row = static_cast<int>(cell) / cols;
      const int col = static_cast<int>(cell) % cols;
      n.free_moves = static_cast<std::uint8_t>(moves::free_moves(grid, row, col));
      n.at_goal = at_goal(row, col);
      n.known = true;
    }
    if (n.at_goal) {
      out.status = Status::Success;
      // Walk back: the state's cell, then the cell it came from, until the start; the cost is
      // summed again in double on the way (g is kept in float).
      std::uint32_t state = s;
      for (;;) {
        const int d = static_cast<int>(state % moves::kCount);
        const auto c = state / moves::kCount;
        const Cell here{static_cast<int>(c) / cols, static_cast<int>(c) % cols};
        out.path.push_back(here);
        const Cell prev{here.row - moves::kRow[d], here.col - moves::kCol[d]};
        const int prev_dir = ws[c].came_from[d] & ~kClosed;
        out.cost += move_cost[prev_dir][d] + static_cast<double>(ws[c].potential);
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
    if (limit.stopped(out)) return out;
    n.came_from[dir] |= kClosed;
    const double g = n.g[dir];
    n.g[dir] = 0.0f;  // expanded: no move can improve it (each costs more than 0)
    // Only the moves the pruning rule allows from this heading, and only those that are free.
    const unsigned next_moves = n.free_moves & allowed[dir];
    std::uint32_t next;
    if (next_moves == allowed[dir] && max_delta == 1) {
      // The common case, written out: ahead, and one heading either side, all free (a loop
      // whose length varies costs a mispredicted branch an expansion). Same order as the loop.
      const int* three = three_moves[dir];
      for (int k = 0; k < 3; ++k) __builtin_prefetch(&ws[cell + offset[three[k]]]);
      if (open.peek(next)) __builtin_prefetch(&ws[next / moves::kCount]);
      relax(cell, g, dir, three[0]);
      relax(cell, g, dir, three[1]);
      relax(cell, g, dir, three[2]);
      continue;
    }
    // The records are scattered over the road: ask for them all before the first is needed.
    for (unsigned m = next_moves; m != 0; m &= m - 1)
      __builtin_prefetch(&ws[cell + offset[__builtin_ctz(m)]]);
    if (open.peek(next)) __builtin_prefetch(&ws[next / moves::kCount]);
    for (unsigned m = next_moves; m != 0; m &= m - 1) relax(cell, g, dir, __builtin_ctz(m));
  }
  out.status = Status::NoPath;
  out.message = "goal is not reachable from start under the steering limit of " +
                std::to_string(config.max_steer_diff_deg) + " degrees per step";
  out.expansions = limit.expansions();
  return out;
}

}  // namespace bevplan
