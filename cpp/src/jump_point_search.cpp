// Jump point search (Harabor and Grastien 2011; the no-corner-cutting rules of their 2014
// paper): A* on the same 8-connected, uniform-cost grid as grid_astar, with the same optimal
// length, that skips the symmetric paths. From each expanded cell it scans straight and
// diagonal lines and pushes only the "jump points" where an optimal path may have to turn, so a
// straight run of open road costs a few word operations per 64 cells (the grid as bit lines,
// grid_bits.hpp) instead of a heap operation per cell.
//
// Without corner cutting a diagonal move never forces a turn; a straight move along d forces
// one at a cell whose side neighbour is free while the cell behind that neighbour is blocked
// (the diagonal that would have reached the neighbour first is closed).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <utility>

#include "grid_bits.hpp"
#include "moves.hpp"
#include "search.hpp"
#include "search_common.hpp"

namespace bevplan {

namespace {

constexpr int wrap(int dir) { return dir & (moves::kCount - 1); }

/// The line scans over one grid and goal; counts the cells it reads so the deadline can be
/// checked inside a long scan (one diagonal scan of an open map reads millions of cells).
class JumpScanner {
 public:
  JumpScanner(const GridView& grid, const GridBits& bits, Cell goal, double goal_tolerance,
              const SearchLimits& limits)
      : grid_(grid),
        bits_(bits),
        at_goal_(goal, goal_tolerance, grid.resolution()),
        limits_(limits) {}

  bool at_goal(int row, int col) const { return at_goal_(row, col); }
  bool timed_out() const { return timed_out_; }

  /// Steps along straight direction `dir` (even) from (row, col) to the next jump point; 0 when
  /// the line runs into an obstacle or the map edge first. Reads 64 cells per step from the
  /// bit lines: a cell is a jump point if it is a goal cell or has a forced neighbour.
  int straight(int row, int col, int dir) {
    if (timed_out_) return 0;
    const bool horizontal = moves::kRow[dir] == 0;
    const GridLines& lines = horizontal ? bits_.rows : bits_.cols;
    const int line = horizontal ? row : col;
    const int from = horizontal ? col : row;
    int goal_lo, goal_hi;  // goal cells along this line, empty when goal_lo > goal_hi
    at_goal_.span_on_line(line, horizontal, goal_lo, goal_hi);
    if (moves::kRow[dir] + moves::kCol[dir] > 0) {  // towards higher positions: bit 0 first
      for (int start = from + 1; start < lines.length(); start += 64) {
        scanned_ += 64;
        const std::uint64_t free = lines.window(line, start);
        const std::uint64_t events =
            forced(lines, line, start, start - 1) | span_bits(goal_lo - start, goal_hi - start);
        const std::uint64_t blocked = ~free;
        const std::uint64_t reachable = blocked ? (blocked & -blocked) - 1 : ~std::uint64_t{0};
        if (events & reachable) return start + __builtin_ctzll(events & reachable) - from;
        if (blocked) return 0;
      }
      return 0;
    }
    for (int start = from - 64; start + 63 >= 0; start -= 64) {  // bit 63 first
      scanned_ += 64;
      const std::uint64_t free = lines.window(line, start);
      const std::uint64_t events =
          forced(lines, line, start, start + 1) | span_bits(goal_lo - start, goal_hi - start);
      const std::uint64_t blocked = ~free;
      const std::uint64_t reachable =
          blocked ? ~std::uint64_t{0} << 1 << (63 - __builtin_clzll(blocked)) : ~std::uint64_t{0};
      if (events & reachable) return from - (start + 63 - __builtin_clzll(events & reachable));
      if (blocked) return 0;
    }
    return 0;
  }

  /// Steps along diagonal `dir` (odd) from (row, col) to the next jump point (a goal cell, or a
  /// cell from which one of the two straight components finds one); 0 when there is none.
  int diagonal(int row, int col, int dir) {
    if (timed_out_) return 0;
    const int dr = moves::kRow[dir], dc = moves::kCol[dir];
    const int along_a = wrap(dir - 1), along_b = wrap(dir + 1);
    for (int k = 1;; ++k) {
      const int nr = row + dr, nc = col + dc;
      if (!grid_.contains(nr, nc) || grid_.occupied(nr, nc) || grid_.occupied(nr, col) ||
          grid_.occupied(row, nc))
        return 0;
      row = nr;
      col = nc;
      if (at_goal_(row, col) || straight(row, col, along_a) || straight(row, col, along_b))
        return k;
      if (scanned_ >= next_clock_) {
        next_clock_ = scanned_ + kCellsBetweenClockReads;
        if (limits_.expired()) {
          timed_out_ = true;
          return 0;
        }
      }
    }
  }

 private:
  static constexpr std::int64_t kCellsBetweenClockReads = 1 << 16;  // well under a millisecond

  /// Forced neighbours of the window's cells: a side cell free while the side cell one step
  /// back (`behind_start` = the window start shifted against the direction) is blocked.
  static std::uint64_t forced(const GridLines& lines, int line, int start, int behind_start) {
    const std::uint64_t a = lines.window(line - 1, start), b = lines.window(line + 1, start);
    return (a & ~lines.window(line - 1, behind_start)) |
           (b & ~lines.window(line + 1, behind_start));
  }

  /// Bits lo .. hi of a window (clipped to 0 .. 63); 0 when the span misses it.
  static std::uint64_t span_bits(int lo, int hi) {
    lo = std::max(lo, 0);
    hi = std::min(hi, 63);
    if (lo > hi) return 0;
    return (~std::uint64_t{0} >> (63 - hi)) & (~std::uint64_t{0} << lo);
  }

  const GridView& grid_;
  const GridBits& bits_;
  detail::GoalTest at_goal_;
  const SearchLimits& limits_;
  std::int64_t scanned_ = 0;
  std::int64_t next_clock_ = kCellsBetweenClockReads;
  bool timed_out_ = false;
};

/// The directions worth scanning from a cell reached along `arrived` (kNoParent at the start),
/// restricted to the legal moves `legal`: the natural successors plus the forced ones.
unsigned pruned_directions(const GridView& grid, int row, int col, int arrived, unsigned legal) {
  if (arrived == detail::kNoParent) return legal;
  if (moves::is_diagonal(arrived))
    return legal & ((1u << arrived) | (1u << wrap(arrived - 1)) | (1u << wrap(arrived + 1)));
  unsigned dirs = 1u << arrived;
  for (int turn : {2, -2}) {
    const int side = wrap(arrived + turn);
    const int behind = wrap(arrived + (turn > 0 ? 3 : -3));  // the side cell of the previous cell
    const int br = row + moves::kRow[behind], bc = col + moves::kCol[behind];
    if (!grid.contains(br, bc) || grid.occupied(br, bc))
      dirs |= (1u << side) | (1u << wrap(arrived + turn / 2));  // the side and the diagonal to it
  }
  return legal & dirs;
}

}  // namespace

namespace {

/// Cells between writing out a path's cells and reading the clock.
constexpr std::size_t kCellsBetweenPathClockReads = std::size_t{1} << 16;

/// The Timeout of a search whose path of `length` cells the budget cut short.
void path_cut_short(std::size_t length, SearchOutcome& out) {
  out.path = {};
  out.cost = 0.0;
  out.status = Status::Timeout;
  out.message = "max_planning_time ran out while the path of " + std::to_string(length) +
                " cells was written out";
}

/// Back from the goal's jump point to the start, filling in the cells of each straight or
/// diagonal run between jump points. A path of millions of cells takes a while to write out
/// (most of it faulting in the pages it fills), so the budget is read as it is written; a
/// Timeout leaves the path empty.
void walk_back(JumpPointWorkspace& ws, std::uint32_t goal_state, int cols,
               const double (&step_m)[2], const SearchLimits& limits, SearchOutcome& out) {
  using detail::kClosed;
  using detail::kNoParent;
  const auto cell_of = [cols](std::uint32_t i) {
    return Cell{static_cast<int>(i / cols), static_cast<int>(i % cols)};
  };
  std::size_t length = 1;  // measured first: the path is reserved once, never moved
  for (std::uint32_t at = goal_state; (ws[at].came_from & ~kClosed) != kNoParent;
       at = ws[at].parent) {
    const Cell a = cell_of(at), b = cell_of(ws[at].parent);
    length += static_cast<std::size_t>(std::max(std::abs(a.row - b.row), std::abs(a.col - b.col)));
  }
  out.path.reserve(length);
  for (std::uint32_t at = goal_state;;) {
    const int dir = ws[at].came_from & ~kClosed;
    Cell c = cell_of(at);
    if (dir == kNoParent) {
      out.path.push_back(c);
      break;
    }
    const Cell parent = cell_of(ws[at].parent);
    for (; c.row != parent.row || c.col != parent.col;
         c = Cell{c.row - moves::kRow[dir], c.col - moves::kCol[dir]}) {
      out.path.push_back(c);
      out.cost += step_m[dir & 1];
      if (out.path.size() % kCellsBetweenPathClockReads == 0 && limits.expired())
        return path_cut_short(length, out);
    }
    at = ws[at].parent;
  }
  for (std::size_t i = 0, j = length - 1; i < j; ++i, --j) {  // start first
    std::swap(out.path[i], out.path[j]);
    if (i % kCellsBetweenPathClockReads == 0 && limits.expired())
      return path_cut_short(length, out);
  }
  out.status = Status::Success;
}

}  // namespace

SearchOutcome jump_point_search(const GridView& grid, const GridBits& bits, Cell start, Cell goal,
                                double goal_tolerance, const SearchLimits& limits,
                                JumpPointWorkspace& ws) {
  using detail::kClosed;
  using detail::kNoParent;
  const int cols = grid.cols();
  const double r = grid.resolution();
  const detail::GridHeuristic heuristic(goal, goal_tolerance, r);
  const double step_m[2] = {r, M_SQRT2 * r};  // straight, diagonal

  ws.begin(static_cast<std::size_t>(grid.cell_count()));
  detail::OpenList open(ws.open);
  JumpScanner scan(grid, bits, goal, goal_tolerance, limits);
  detail::LimitCheck limit(limits);
  SearchOutcome out;

  const auto start_index = static_cast<std::uint32_t>(start.row * cols + start.col);
  ws.touch(start_index).g = 0.0f;
  open.push(heuristic(start.row, start.col), start_index);

  while (!open.empty()) {
    const std::uint32_t s = open.pop();
    JumpNode& node = ws[s];                  // touched when it was pushed
    if (node.came_from & kClosed) continue;  // a stale duplicate
    if (scan.timed_out()) break;  // a scan was cut short: what is open may not be optimal
    const int row = static_cast<int>(s / cols);
    const int col = static_cast<int>(s % cols);
    if (scan.at_goal(row, col)) {
      walk_back(ws, s, cols, step_m, limits, out);
      out.expansions = limit.expansions();
      return out;
    }
    if (limit.stopped(out)) return out;
    node.came_from |= kClosed;
    const double g = node.g;
    const int arrived = node.came_from & ~kClosed;
    const unsigned legal = moves::free_moves(grid, row, col);
    for (unsigned m = pruned_directions(grid, row, col, arrived, legal); m != 0; m &= m - 1) {
      const int dir = __builtin_ctz(m);
      const int steps =
          moves::is_diagonal(dir) ? scan.diagonal(row, col, dir) : scan.straight(row, col, dir);
      if (steps == 0) continue;
      const int nr = row + steps * moves::kRow[dir];
      const int nc = col + steps * moves::kCol[dir];
      const auto ns = static_cast<std::uint32_t>(nr * cols + nc);
      JumpNode& next = ws.touch(ns);
      if (next.came_from & kClosed) continue;
      const double ng = g + steps * step_m[dir & 1];
      if (ng < next.g) {
        next.g = static_cast<float>(ng);
        next.came_from = static_cast<std::uint8_t>(dir);
        next.parent = s;
        open.push(ng + heuristic(nr, nc), ns);
      }
    }
  }
  out.status = scan.timed_out() ? Status::Timeout : Status::NoPath;
  out.message =
      scan.timed_out()
          ? "max_planning_time reached after " + std::to_string(limit.expansions()) + " expansions"
          : "goal is not reachable from start: every reachable cell was scanned";
  out.expansions = limit.expansions();
  return out;
}

}  // namespace bevplan
