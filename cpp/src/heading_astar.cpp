// The paper's search over (row, col, heading): step cost = length + steer_weight * delta +
// potential of the new cell; turns above max_steer_diff_deg are pruned.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <system_error>
#include <vector>

#include "bevplan/errors.hpp"
#include "moves.hpp"
#include "relaxed_cost_to_go.hpp"
#include "search.hpp"
#include "search_common.hpp"

namespace bevplan {

namespace {

using detail::kClosed;
using detail::kNoParent;

/// Maps of at least this many cells start the relaxed search on a helper thread (when
/// search_threads allows): below it the thread costs more than it saves.
constexpr std::int64_t kOverlapCells = std::int64_t{1} << 20;
/// Forward expansions between the forward search's looks at the helper's progress.
constexpr std::int64_t kForwardRound = 16384;
/// The forward search runs ahead of the helper for at most this many expansions a cell of the
/// map, then waits for it to finish. On roads the helper is done long before (after 0.1-0.3
/// expansions a cell); a forward search still running ahead is most likely filling a part of
/// the map that the goal is cut off from, which the helper's flood is about to prove.
constexpr double kRunAheadPerCell = 0.5;
constexpr const char* kDisconnected =
    "goal is not reachable from start: no path of free cells joins them (8-connected moves "
    "that do not cut corners)";

/// The moves a heading may take and what each costs: fixed for one query.
struct MoveTables {
  int max_delta = 0;                                   ///< largest turn allowed, in 45° steps
  unsigned allowed[moves::kCount] = {};                ///< per heading: directions within max_delta
  double cost[moves::kCount + 1][moves::kCount] = {};  ///< length + steering (row 8: the start)
  int three[moves::kCount][3] = {};  ///< per heading: the directions a 45° turn allows, in order
  std::ptrdiff_t offset[moves::kCount] = {};  ///< index offsets of the eight moves

  MoveTables(const PlannerConfig& config, double r, int cols) {
    max_delta = std::min(4, static_cast<int>(std::floor(config.max_steer_diff_deg / 45.0 + 1e-9)));
    for (int d = 0; d < moves::kCount; ++d) {
      int k = 0;
      for (int d2 = 0; d2 < moves::kCount; ++d2) {
        if (moves::heading_delta(d, d2) <= max_delta) allowed[d] |= 1u << d2;
        if (moves::heading_delta(d, d2) <= 1) three[d][k++] = d2;
      }
      offset[d] = moves::kRow[d] * cols + moves::kCol[d];
    }
    for (int d = 0; d <= moves::kCount; ++d)
      for (int d2 = 0; d2 < moves::kCount; ++d2)
        cost[d][d2] = moves::length_cells(d2) * r +
                      (d == kNoParent ? 0.0 : config.steer_weight * moves::heading_delta(d, d2));
  }
};

/// Whether a goal cell is reachable from `start` by moves between free cells (8-connected,
/// without cutting corners), the steering limit aside: a flood fill, for a search that ran dry
/// before its relaxed cost-to-go was known. A limit that stops it leaves the answer open (true:
/// the steering limit is not ruled out).
bool reachable_ignoring_steering(const GridView& grid, Cell start, const detail::GoalTest& at_goal,
                                 const SearchLimits& limits) {
  const int cols = grid.cols();
  std::vector<bool> seen(static_cast<std::size_t>(grid.cell_count()), false);
  std::vector<std::uint32_t> queue{static_cast<std::uint32_t>(start.row * cols + start.col)};
  seen[queue.front()] = true;
  for (std::size_t next = 0; next < queue.size(); ++next) {
    if ((next & 4095) == 4095 && limits.expired()) return true;
    const int row = static_cast<int>(queue[next]) / cols,
              col = static_cast<int>(queue[next]) % cols;
    if (at_goal(row, col)) return true;
    for (unsigned m = moves::free_moves(grid, row, col); m != 0; m &= m - 1) {
      const int d = __builtin_ctz(m);
      const auto cell =
          static_cast<std::uint32_t>((row + moves::kRow[d]) * cols + col + moves::kCol[d]);
      if (seen[cell]) continue;
      seen[cell] = true;
      queue.push_back(cell);
    }
  }
  return false;
}

/// One query of the paper search: an exact A* whose heuristic is the relaxed cost-to-go (the
/// same problem without steering), found by a backward search that resumes when asked.
///
/// On a big map the relaxed search starts on a helper thread while this one begins with a
/// weaker estimate (phase 1): the distance to the goal at the least cost a step can have. Both
/// are consistent, so states expanded with it are final too, and on a road nearly all of them
/// are states the search expands anyway. When the helper has closed the start (checked at the
/// end of each of this thread's rounds, so the switch comes at the same point on every run),
/// the open states are keyed again with the relaxed cost-to-go (phase 2).
class HeadingAStar {
 public:
  HeadingAStar(const GridView& grid, const SafetyField& field, const PlannerConfig& config,
               Cell start, Cell goal, const SearchLimits& limits, HeadingWorkspace& ws)
      : grid_(grid),
        field_(field),
        config_(config),
        start_(start),
        goal_(goal),
        ws_(ws),
        cols_(grid.cols()),
        tables_(config, grid.resolution(), grid.cols()),
        at_goal_(goal, config.goal_tolerance, grid.resolution()),
        length_to_goal_(goal, config.goal_tolerance, grid.resolution()),
        limit_(limits),
        open_((ws.begin(static_cast<std::size_t>(grid.cell_count())), ws.open)),
        dist_(field.distance().ptr<float>(0)),
        heuristic_(grid, field, at_goal_, goal, config.goal_tolerance, start, ws, limits),
        // With no tolerance, each remaining step also pays at least the smallest potential
        // (less a little: the searches keep potentials in float).
        least_potential_(config.goal_tolerance > 0.0 ? 0.0
                                                     : field.min_free_potential() * (1.0 - 1e-6)) {}

  SearchOutcome run();

 private:
  std::uint32_t start_cell() const {
    return static_cast<std::uint32_t>(start_.row * cols_ + start_.col);
  }
  /// A cell's record with its potential filled in.
  HeadingNode& node_of(std::uint32_t cell) {
    HeadingNode& n = ws_.touch_forward(cell);
    if (n.potential < 0) n.potential = field_.potential_of(dist_[cell]);
    return n;
  }
  double phase1_estimate(std::uint32_t cell) const {
    const int row = static_cast<int>(cell) / cols_, col = static_cast<int>(cell) % cols_;
    const int steps = std::max(std::abs(row - goal_.row), std::abs(col - goal_.col));
    return length_to_goal_(row, col) + steps * least_potential_;
  }
  void start_helper();
  bool helper_done();
  void relax(std::uint32_t from, double g, int from_dir, int dir2) __attribute__((always_inline));
  void expand(std::uint32_t cell, int dir, HeadingNode& n);
  void rekey_open_states(std::uint32_t popped);
  void walk_back(std::uint32_t state, SearchOutcome& out) const;
  SearchOutcome timed_out() const;
  SearchOutcome no_path();

  const GridView& grid_;
  const SafetyField& field_;
  const PlannerConfig& config_;
  Cell start_, goal_;
  HeadingWorkspace& ws_;
  int cols_;
  MoveTables tables_;
  detail::GoalTest at_goal_;
  detail::GridHeuristic length_to_goal_;
  detail::LimitCheck limit_;
  detail::OpenList open_;
  const float* dist_;  // continuous: created by the field
  detail::RelaxedCostToGo heuristic_;
  double least_potential_;
  bool phase1_ = false;
  std::optional<detail::BackgroundCostToGo> background_;
  std::int64_t round_end_ = kForwardRound;  // expansions at the end of this thread's round
  std::vector<std::uint32_t> rekeyed_;
};

void HeadingAStar::start_helper() {
  phase1_ = config_.search_threads >= 2 && grid_.cell_count() >= kOverlapCells;
  if (!phase1_) return;
  try {
    background_.emplace(heuristic_, start_cell());
  } catch (const std::system_error&) {  // no thread to be had: plan on this one alone
    phase1_ = false;
  }
}

// At the end of one of this thread's rounds: is the helper done? It is when it finished within
// its own round of the same number, or once this thread has run as far ahead as it may and has
// waited for it. Either way the switch comes at the same expansion on every run.
bool HeadingAStar::helper_done() {
  detail::Rounds& rounds = background_->rounds();
  if (static_cast<double>(limit_.expansions()) >=
      kRunAheadPerCell * static_cast<double>(grid_.cell_count())) {
    rounds.wait_until_finished();
    return true;
  }
  return rounds.finished_by(static_cast<int>(round_end_ / kForwardRound) - 1);
}

// Relaxes the move from `from` along dir2, having arrived with heading `from_dir` (kNoParent at
// the start, where the turn is free).
inline void HeadingAStar::relax(std::uint32_t from, double g, int from_dir, int dir2) {
  const auto cell = static_cast<std::uint32_t>(from + tables_.offset[dir2]);
  HeadingNode& n = node_of(cell);
  const double ng = g + tables_.cost[from_dir][dir2] + n.potential;
  if (ng >= n.g[dir2]) return;  // always for an expanded state: its g reads 0
  n.g[dir2] = static_cast<float>(ng);
  n.came_from[dir2] = static_cast<std::uint8_t>(from_dir);
  const std::uint32_t state = cell * moves::kCount + static_cast<std::uint32_t>(dir2);
  if (phase1_) {
    open_.push(ng + phase1_estimate(cell), state);
    return;
  }
  if (n.cost_to_go < 0) n.cost_to_go = static_cast<float>(heuristic_(cell));
  if (n.cost_to_go == std::numeric_limits<float>::infinity()) return;  // goal not reachable
  open_.push(ng + n.cost_to_go, state);
}

void HeadingAStar::rekey_open_states(std::uint32_t popped) {
  background_->join();
  background_.reset();
  phase1_ = false;
  rekeyed_.clear();
  rekeyed_.push_back(popped);
  while (!open_.empty()) rekeyed_.push_back(open_.pop());
  open_.clear();
  for (const std::uint32_t state : rekeyed_) {
    const int d = static_cast<int>(state % moves::kCount);
    const auto c = state / moves::kCount;
    HeadingNode& m = ws_[c];
    if (m.came_from[d] & kClosed) continue;
    if (m.cost_to_go < 0) m.cost_to_go = static_cast<float>(heuristic_(c));
    if (m.cost_to_go == std::numeric_limits<float>::infinity()) continue;
    open_.push(static_cast<double>(m.g[d]) + m.cost_to_go, state);
  }
}

// Walks back from a goal state: the state's cell, then the cell it came from, until the start;
// the cost is summed again in double on the way (g is kept in float).
void HeadingAStar::walk_back(std::uint32_t state, SearchOutcome& out) const {
  out.status = Status::Success;
  for (;;) {
    const int d = static_cast<int>(state % moves::kCount);
    const auto c = state / moves::kCount;
    const Cell here{static_cast<int>(c) / cols_, static_cast<int>(c) % cols_};
    out.path.push_back(here);
    const Cell prev{here.row - moves::kRow[d], here.col - moves::kCol[d]};
    const int prev_dir = ws_[c].came_from[d] & ~kClosed;
    out.cost += tables_.cost[prev_dir][d] + static_cast<double>(ws_[c].potential);
    if (prev_dir == kNoParent) {
      out.path.push_back(prev);
      break;
    }
    state = static_cast<std::uint32_t>((prev.row * cols_ + prev.col) * moves::kCount + prev_dir);
  }
  std::reverse(out.path.begin(), out.path.end());
}

void HeadingAStar::expand(std::uint32_t cell, int dir, HeadingNode& n) {
  n.came_from[dir] |= kClosed;
  const double g = n.g[dir];
  n.g[dir] = 0.0f;  // expanded: no move can improve it (each costs more than 0)
  // Only the moves the pruning rule allows from this heading, and only those that are free.
  const unsigned allowed = tables_.allowed[dir];
  const unsigned next_moves = n.free_moves & allowed;
  std::uint32_t next;
  if (next_moves == allowed && tables_.max_delta == 1) {
    // The common case, written out: ahead, and one heading either side, all free (a loop whose
    // length varies costs a mispredicted branch an expansion). Same order as the loop.
    const int* three = tables_.three[dir];
    for (int k = 0; k < 3; ++k) __builtin_prefetch(&ws_[cell + tables_.offset[three[k]]]);
    if (open_.peek(next)) __builtin_prefetch(&ws_[next / moves::kCount]);
    relax(cell, g, dir, three[0]);
    relax(cell, g, dir, three[1]);
    relax(cell, g, dir, three[2]);
    return;
  }
  // The records are scattered over the road: ask for them all before the first is needed.
  for (unsigned m = next_moves; m != 0; m &= m - 1)
    __builtin_prefetch(&ws_[cell + tables_.offset[__builtin_ctz(m)]]);
  if (open_.peek(next)) __builtin_prefetch(&ws_[next / moves::kCount]);
  for (unsigned m = next_moves; m != 0; m &= m - 1) relax(cell, g, dir, __builtin_ctz(m));
}

SearchOutcome HeadingAStar::timed_out() const {
  // Cells reached since the relaxed search ran out carry the stand-in 0, not their cost-to-go:
  // a goal popped now might not be the best, so stop as the deadline says.
  SearchOutcome out;
  out.status = Status::Timeout;
  out.message =
      "max_planning_time reached after " + std::to_string(limit_.expansions()) + " expansions";
  out.expansions = limit_.expansions();
  return out;
}

SearchOutcome HeadingAStar::run() {
  SearchOutcome out;
  start_helper();
  // The start has no heading: expand it once, every direction at no steering cost.
  if (limit_.stopped(out)) return out;
  for (unsigned m = moves::free_moves(grid_, start_.row, start_.col); m != 0; m &= m - 1)
    relax(start_cell(), 0.0, kNoParent, __builtin_ctz(m));
  while (!open_.empty()) {
    const std::uint32_t s = open_.pop();
    const int dir = static_cast<int>(s % moves::kCount);
    const auto cell = s / moves::kCount;
    HeadingNode& n = ws_[cell];
    if (n.came_from[dir] & kClosed) continue;  // a stale duplicate
    if (phase1_ && limit_.expansions() >= round_end_) {
      if (!helper_done()) {
        round_end_ += kForwardRound;
      } else {  // phase 2: the helper is done
        rekey_open_states(s);
        continue;
      }
    }
    if (!phase1_ && heuristic_.out_of_time()) return timed_out();
    if (!n.known) {  // each cell is popped for several headings: work these out once
      const int row = static_cast<int>(cell) / cols_, col = static_cast<int>(cell) % cols_;
      n.free_moves = static_cast<std::uint8_t>(moves::free_moves(grid_, row, col));
      n.at_goal = at_goal_(row, col);
      n.known = true;
    }
    if (n.at_goal) {
      walk_back(s, out);
      out.expansions = limit_.expansions();
      return out;
    }
    if (limit_.stopped(out)) return out;
    expand(cell, dir, n);
  }
  return no_path();
}

// Why the search ran dry: the map itself, when no path of free cells joins the start to the
// goal (the relaxed cost-to-go of the start says so, or a flood fill while the helper had not
// finished), else the steering limit.
SearchOutcome HeadingAStar::no_path() {
  SearchOutcome out;
  out.status = Status::NoPath;
  out.expansions = limit_.expansions();
  if (phase1_) {
    background_.reset();  // its search is not needed any more
    phase1_ = false;
    if (!reachable_ignoring_steering(grid_, start_, at_goal_, limit_.limits())) {
      out.message = kDisconnected;
      return out;
    }
  } else if (std::isinf(heuristic_(start_cell()))) {
    out.message = kDisconnected;
    return out;
  }
  out.message = "goal is not reachable from start under the steering limit of " +
                shown(config_.max_steer_diff_deg) + " degrees per step" +
                (tables_.max_delta == 0
                     ? " (headings change in steps of 45 degrees, so a limit below 45 allows no "
                       "turn)"
                     : "");
  return out;
}

}  // namespace

SearchOutcome heading_astar(const GridView& grid, const SafetyField& field,
                            const PlannerConfig& config, Cell start, Cell goal,
                            const SearchLimits& limits, HeadingWorkspace& ws) {
  if (detail::GoalTest(goal, config.goal_tolerance, grid.resolution())(start.row, start.col)) {
    SearchOutcome out;
    out.status = Status::Success;
    out.path.push_back(start);
    return out;
  }
  HeadingAStar search(grid, field, config, start, goal, limits, ws);
  return search.run();
}

}  // namespace bevplan
