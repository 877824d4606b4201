#pragma once
// Pieces shared by the grid searches: the open list, the goal test and the work limits.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "bevplan/moves.hpp"
#include "bevplan/search.hpp"

namespace bevplan::detail {

constexpr std::uint8_t kClosed = 0x80;   ///< came_from flag: the state was expanded
constexpr std::uint8_t kNoParent = 8;    ///< came_from value: reached from the start / unset

/// Monotone priority queue on f for the grid searches: a radix heap (Ahuja, Mehlhorn, Orlin and
/// Tarjan 1990) keyed by the bits of f as a float. Those bits order non-negative floats as
/// their values, so a key is 4 bytes and an entry 8; float is also the precision the searches
/// keep g in, so the key loses little the costs have not already lost. With a consistent
/// heuristic the popped f never decreases, which is all a radix heap needs; it moves each entry
/// only O(log) times and touches memory in bucket order, which beats a binary heap's scattered
/// sifting on big maps. Equal keys come out last-in first-out: the deepest node, which reaches
/// the goal with fewer expansions; the order is deterministic.
class OpenList {
 public:
  /// Uses (and empties) the given buckets, so their memory is reused across queries.
  explicit OpenList(OpenListStorage& storage) : buckets_(storage.buckets) {
    for (auto& b : buckets_) b.clear();
  }
  bool empty() const { return size_ == 0; }
  void push(double f, std::uint32_t state) {
    const float value = static_cast<float>(f);
    std::uint32_t key;
    std::memcpy(&key, &value, sizeof key);
    key >>= kDropBits;
    if (key < last_) key = last_;  // rounding can undercut the last key by a hair
    buckets_[bucket_of(key)].push_back({key, state});
    ++size_;
  }
  /// The state pop() will most likely return next (to prefetch its record), or none.
  bool peek(std::uint32_t& state) const {
    if (buckets_[0].empty()) return false;
    state = buckets_[0].back().state;
    return true;
  }
  /// The state with the smallest f.
  std::uint32_t pop() {
    if (buckets_[0].empty()) refill();
    const Entry e = buckets_[0].back();
    buckets_[0].pop_back();
    --size_;
    return e.state;
  }

 private:
  using Entry = OpenListStorage::Entry;
  // Keys drop the 4 lowest bits: f to 16 float ulps (1e-6 relative), the precision the float g
  // values keep after a few thousand steps anyway. Fewer distinct keys mean fewer radix levels
  // (the paper search runs 20 % faster) and more last-in first-out ties; every cost still equals
  // the double-precision references to 1e-8 (dropping 8 bits was visibly off: 6e-6).
  static constexpr int kDropBits = 4;
  int bucket_of(std::uint32_t key) const {
    return key == last_ ? 0 : 32 - __builtin_clz(key ^ last_);
  }
  /// Moves the smallest non-empty bucket down so that bucket 0 holds the minimum key.
  void refill() {
    int i = 1;
    while (buckets_[i].empty()) ++i;
    std::uint32_t smallest = buckets_[i].front().key;
    for (const Entry& e : buckets_[i]) smallest = std::min(smallest, e.key);
    last_ = smallest;
    std::vector<Entry> moving;
    moving.swap(buckets_[i]);
    for (const Entry& e : moving) buckets_[bucket_of(e.key)].push_back(e);
    moving.clear();
    moving.swap(buckets_[i]);  // keep the capacity for the next refill
  }

  std::array<std::vector<Entry>, 33>& buckets_;
  std::uint32_t last_ = 0;
  std::size_t size_ = 0;
};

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
    const int half = static_cast<int>(std::floor(std::sqrt(room)));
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
      : limits_(limits), clock_mask_(clock_every - 1) {}
  /// Call before each expansion; true (with a reason) when no more work is allowed.
  bool exhausted(std::string& reason) {
    if (limits_.max_expansions > 0 && expansions_ >= limits_.max_expansions) {
      reason = "max_expansions (" + std::to_string(limits_.max_expansions) + ") reached";
      return true;
    }
    if ((expansions_ & clock_mask_) == 0 && std::chrono::steady_clock::now() >= limits_.deadline) {
      reason = "max_planning_time reached after " + std::to_string(expansions_) + " expansions";
      return true;
    }
    ++expansions_;
    return false;
  }
  std::int64_t expansions() const { return expansions_; }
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
  const SearchLimits& limits_;
  std::int64_t clock_mask_;
  std::int64_t expansions_ = 0;
};

}  // namespace bevplan::detail
