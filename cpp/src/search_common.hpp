#pragma once
// Pieces shared by the searches: the goal test, the grid heuristic and the work limits (the open
// list is open_list.hpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "moves.hpp"
#include "open_list.hpp"
#include "search.hpp"

namespace bevplan::detail {

constexpr std::uint8_t kClosed = 0x80;  ///< came_from flag: the state was expanded
constexpr std::uint8_t kNoParent = 8;   ///< came_from value: reached from the start / unset

/// Goal reached: the goal cell itself, or any cell centre within `tolerance` metres of it.
class GoalTest {
 public:
  GoalTest(Cell goal, double tolerance, double resolution)
      : goal_(goal), tol_cells_sq_(tolerance / resolution * (tolerance / resolution)) {}
  bool operator()(int row, int col) const {
    const double dr = row - goal_.row;
    const double dc = col - goal_.col;
    return dr * dr + dc * dc <= tol_cells_sq_ + 1e-9;
  }
  /// Goal cells along a grid line: positions lo .. hi on row `line` (horizontal) or column
  /// `line`; lo > hi when the line misses the disc. The same cells operator() accepts.
  void span_on_line(int line, bool horizontal, int& lo, int& hi) const {
    const double across = line - (horizontal ? goal_.row : goal_.col);
    const double room = tol_cells_sq_ + 1e-9 - across * across;
    lo = 1;
    hi = 0;
    if (room < 0) return;
    // No map is wider than kMaxCells: a wider span is the whole line.
    const int half = static_cast<int>(std::floor(std::min(std::sqrt(room), double{kMaxCells})));
    const int centre = horizontal ? goal_.col : goal_.row;
    lo = centre - half;
    hi = centre + half;
  }

 private:
  Cell goal_;
  double tol_cells_sq_;
};

/// The cost-to-go estimate of the uniform-cost grid searches (grid_astar, jump point search):
/// octile distance to the goal cell, or with a tolerance the straight-line distance to the goal
/// disc. Both are consistent for 8-connected moves of length r and r sqrt 2.
class GridHeuristic {
 public:
  GridHeuristic(Cell goal, double tolerance, double resolution)
      : goal_(goal), tolerance_(tolerance), r_(resolution) {}
  double operator()(int row, int col) const {
    if (tolerance_ > 0.0)
      return std::max(0.0, std::hypot(row - goal_.row, col - goal_.col) * r_ - tolerance_);
    return moves::octile(row - goal_.row, col - goal_.col) * r_;
  }

 private:
  Cell goal_;
  double tolerance_, r_;
};

/// Counts expansions and says when the search must stop, reading the clock every few
/// expansions so that the check costs nothing measurable.
class LimitCheck {
 public:
  /// `clock_every` (a power of two): expansions between clock reads. Cheap grid expansions read
  /// it every 256; a kinematic expansion checks many footprints, so it reads it every time.
  explicit LimitCheck(const SearchLimits& limits, std::int64_t clock_every = 256)
      : limits_(limits),
        clock_mask_(clock_every - 1),
        budget_(limits.max_expansions > 0 ? limits.max_expansions
                                          : std::numeric_limits<std::int64_t>::max()) {}
  /// Call before each expansion; true (with a reason) when no more work is allowed.
  bool exhausted(std::string& reason) {
    if (expansions_ < budget_ && (expansions_ & clock_mask_) != 0) {  // the common case
      ++expansions_;
      return false;
    }
    return check(reason);
  }
  std::int64_t expansions() const { return expansions_; }
  const SearchLimits& limits() const { return limits_; }
  /// exhausted(), and if so `out` says Timeout, why, and the expansions made: a search's
  /// `if (limit.stopped(out)) return out;` before each expansion.
  template <class Outcome>
  bool stopped(Outcome& out) {
    if (!exhausted(out.message)) return false;
    out.status = Status::Timeout;
    out.expansions = expansions_;
    return true;
  }

 private:
  /// The budget and, every clock_every expansions, the clock.
  bool check(std::string& reason) {
    if (expansions_ >= budget_) {
      reason = "max_expansions (" + std::to_string(limits_.max_expansions) + ") reached";
      return true;
    }
    if ((expansions_ & clock_mask_) == 0 && limits_.expired()) {
      reason = "max_planning_time reached after " + std::to_string(expansions_) + " expansions";
      return true;
    }
    ++expansions_;
    return false;
  }

  const SearchLimits& limits_;
  std::int64_t clock_mask_;
  std::int64_t budget_;  // max_expansions, or no limit
  std::int64_t expansions_ = 0;
};

}  // namespace bevplan::detail
