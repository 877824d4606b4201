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

/// The cost-to-goal of the relaxed problem (the same moves and potential, no steering cost, no
/// pruning), found lazily by a backward A* from the goal towards the start that is resumed
/// whenever the forward search asks for a cell it has not closed yet ("reverse resumable A*").
/// It knows the road: the forward search expands a narrow band round the best path instead of
/// the whole road.
///
/// Costs are counted in whole quanta of r / 1024, each move's length and potential rounded
/// down. In integers the search is exact whatever the order of its additions, so the answer is
/// a true lower bound and consistent (each move costs at least its rounded-down quanta), and
/// about 0.1 % of a step below the exact relaxed cost; and integer keys let the open list work
/// in one bucket per key. Its state per cell lives in the forward search's records
/// (PaperNode::relaxed_g), so both searches fault in the pages of one table.
class RelaxedCostToGo {
 public:
  RelaxedCostToGo(const GridView& grid, const SafetyField& field,
                  const detail::GoalTest& at_goal, Cell goal, double goal_tolerance, Cell start,
                  PaperWorkspace& ws, const SearchLimits& limits)
      : grid_(grid), field_(field), dist_(field.distance().ptr<float>(0)),
        quantum_(grid.resolution() / 1024.0), per_quantum_((1.0 - 1e-12) / quantum_),
        cells_(static_cast<std::uint32_t>(grid.cell_count())), start_(start), ws_(ws),
        open_(ws.relaxed_open),
        limits_(limits) {
    const double r = grid.resolution();
    const std::uint64_t min_pot = quanta(field.min_free_potential());
    straight_ = quanta(r);
    diagonal_ = quanta(r * M_SQRT2);
    // The least any straight or diagonal move costs, potential included.
    least_straight_ = straight_ + min_pot;
    least_diagonal_ = diagonal_ + min_pot;
    // Every goal cell (more than one with a tolerance) starts the backward search at cost 0.
    const int reach = static_cast<int>(std::ceil(goal_tolerance / r));
    for (int row = goal.row - reach; row <= goal.row + reach; ++row)
      for (int col = goal.col - reach; col <= goal.col + reach; ++col) {
        if (!grid.contains(row, col) || grid.occupied(row, col) || !at_goal(row, col)) continue;
        const auto cell = static_cast<std::uint32_t>(row * grid.cols() + col);
        ws_.touch(cell).relaxed_g = 0;
        open_.push_key(towards_start(row, col), cell);
      }
  }

  /// Cost-to-go of `cell` (row-major index); +inf when the goal cannot be reached from it.
  double operator()(std::uint32_t cell) {
    const PaperNode& node = ws_.touch(cell);
    while (!node.relaxed_closed) {
      if (open_.empty()) return std::numeric_limits<double>::infinity();
      if (out_of_time_) return 0.0;  // a lower bound; the forward search stops at its next pop
      expand_next();
    }
    return static_cast<double>(node.relaxed_g) * quantum_;
  }

  bool out_of_time() const { return out_of_time_; }

 private:
  /// Whole quanta in `cost`, rounded down (the factor below 1 keeps a cost that is a whole
  /// number of quanta from rounding up).
  std::uint64_t quanta(double cost) const {
    return static_cast<std::uint64_t>(std::floor(cost * per_quantum_));
  }
  /// Octile distance to the start with the least move costs: consistent, in quanta.
  std::uint64_t towards_start(int row, int col) const {
    const auto dr = static_cast<std::uint64_t>(std::abs(row - start_.row));
    const auto dc = static_cast<std::uint64_t>(std::abs(col - start_.col));
    const std::uint64_t lo = std::min(dr, dc), hi = std::max(dr, dc);
    return lo * least_diagonal_ + (hi - lo) * least_straight_;
  }

  void expand_next() {
    const std::uint32_t b = open_.pop();
    PaperNode& here = ws_[b];
    if (here.relaxed_closed) return;
    here.relaxed_closed = true;
    std::uint32_t next;
    const auto cols_u = static_cast<std::uint32_t>(grid_.cols());
    if (open_.peek(next) && next > cols_u && next + cols_u + 1 < cells_) {
      // The next cell's neighbours (a record a line: the first of each row of three) and its
      // distance: scattered over the map, so asked for one expansion ahead. All nine records
      // measured no faster.
      for (int dr = -1; dr <= 1; ++dr) __builtin_prefetch(&ws_[next + dr * grid_.cols() - 1]);
      __builtin_prefetch(dist_ + next);
    }
    if ((++expanded_ & 1023) == 0 && std::chrono::steady_clock::now() >= limits_.deadline) {
      // Out of time: stop refining. The forward search sees the deadline too and stops.
      out_of_time_ = true;
    }
    const int cols = grid_.cols();
    const int row = static_cast<int>(b / cols), col = static_cast<int>(b % cols);
    // The potential is kept in the record: the forward search, which reaches these cells
    // later, finds it there.
    if (here.potential < 0) here.potential = field_.potential_of(dist_[b]);
    const std::uint64_t enter_b = quanta(here.potential);
    const std::uint64_t g = here.relaxed_g;
    // The forward moves a -> b are the moves b -> a reversed: same length, same corners.
    const auto relax = [&](int back) __attribute__((always_inline)) {
      const int arow = row + moves::kRow[back], acol = col + moves::kCol[back];
      const auto a = static_cast<std::uint32_t>(arow * cols + acol);
      PaperNode& there = ws_.touch(a);
      const std::uint64_t ng = g + (moves::is_diagonal(back) ? diagonal_ : straight_) + enter_b;
      if (ng < there.relaxed_g && !there.relaxed_closed) {
        there.relaxed_g = ng;
        open_.push_key(ng + towards_start(arow, acol), a);
      }
    };
    const unsigned free = moves::free_moves(grid_, row, col);
    if (free == 0xffu) {  // inside the road, the usual case: a loop of fixed length
      for (int back = 0; back < moves::kCount; ++back) relax(back);
      return;
    }
    for (unsigned m = free; m != 0; m &= m - 1) relax(__builtin_ctz(m));
  }

  const GridView& grid_;
  const SafetyField& field_;
  const float* dist_;  // continuous: created by the field
  double quantum_, per_quantum_;
  std::uint32_t cells_;
  std::uint64_t straight_ = 0, diagonal_ = 0, least_straight_ = 0, least_diagonal_ = 0;
  Cell start_;
  PaperWorkspace& ws_;  // shared with the forward search, which begins the query
  detail::OpenList open_;
  const SearchLimits& limits_;
  std::int64_t expanded_ = 0;
  bool out_of_time_ = false;
};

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
  const int max_delta = std::min(
      4, static_cast<int>(std::floor(config.max_steer_diff_deg / 45.0 + 1e-9)));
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
  RelaxedCostToGo heuristic(grid, field, at_goal, goal, config.goal_tolerance, start, ws,
                            limits);
  // A cell's record with its potential filled in.
  const auto node_of = [&](std::uint32_t cell) -> PaperNode& {
    PaperNode& n = ws.touch(cell);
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
      if (n.cost_to_go < 0) n.cost_to_go = static_cast<float>(heuristic(cell));
      if (n.cost_to_go == std::numeric_limits<float>::infinity()) return;  // goal not reachable
      open.push(ng + n.cost_to_go, cell * moves::kCount + static_cast<std::uint32_t>(dir2));
    }
  };

  // The start has no heading: expand it once, every direction at no steering cost.
  if (limit.stopped(out)) return out;
  const auto start_cell = static_cast<std::uint32_t>(start.row * cols + start.col);
  for (unsigned m = moves::free_moves(grid, start.row, start.col); m != 0; m &= m - 1)
    relax(start_cell, 0.0, kNoParent, __builtin_ctz(m));

  while (!open.empty()) {
    const std::uint32_t s = open.pop();
    const int dir = static_cast<int>(s % moves::kCount);
    const auto cell = s / moves::kCount;
    PaperNode& n = ws[cell];
    if (n.came_from[dir] & kClosed) continue;  // a stale duplicate
    if (heuristic.out_of_time()) {
      // Cells reached since then carry the stand-in 0, not their cost-to-go: a goal popped now
      // might not be the best, so stop as the deadline says.
      out.status = Status::Timeout;
      out.message = "max_planning_time reached after " + std::to_string(limit.expansions()) +
                    " expansions";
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
