#pragma once
// Pieces shared by the grid searches: the open list, the goal test and the work limits.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "bevplan/search.hpp"

namespace bevplan::detail {

constexpr std::uint8_t kClosed = 0x80;   ///< came_from flag: the state was expanded
constexpr std::uint8_t kNoParent = 8;    ///< came_from value: reached from the start / unset

/// Binary min-heap on f over the workspace's node buffer; ties go to the larger g (deeper
/// node), which reaches the goal with fewer expansions and keeps the order deterministic.
class OpenList {
 public:
  using Node = SearchWorkspace::Node;
  explicit OpenList(std::vector<Node>& storage) : heap_(storage) { heap_.clear(); }
  bool empty() const { return heap_.empty(); }
  void push(const Node& node) {
    heap_.push_back(node);
    std::push_heap(heap_.begin(), heap_.end(), worse);
  }
  Node pop() {
    std::pop_heap(heap_.begin(), heap_.end(), worse);
    const Node node = heap_.back();
    heap_.pop_back();
    return node;
  }

 private:
  static bool worse(const Node& a, const Node& b) {
    if (a.f != b.f) return a.f > b.f;
    if (a.g != b.g) return a.g < b.g;
    return a.state > b.state;
  }
  std::vector<Node>& heap_;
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

 private:
  Cell goal_;
  double tol_cells_sq_;
};

/// Counts expansions and says when the search must stop; the clock is read every 256
/// expansions so the check costs nothing measurable.
class LimitCheck {
 public:
  explicit LimitCheck(const SearchLimits& limits) : limits_(limits) {}
  /// Call before each expansion; true (with a reason) when no more work is allowed.
  bool exhausted(std::string& reason) {
    if (limits_.max_expansions > 0 && expansions_ >= limits_.max_expansions) {
      reason = "max_expansions (" + std::to_string(limits_.max_expansions) + ") reached";
      return true;
    }
    if ((expansions_ & 255) == 0 && std::chrono::steady_clock::now() >= limits_.deadline) {
      reason = "max_planning_time reached after " + std::to_string(expansions_) + " expansions";
      return true;
    }
    ++expansions_;
    return false;
  }
  std::int64_t expansions() const { return expansions_; }

 private:
  const SearchLimits& limits_;
  std::int64_t expansions_ = 0;
};

}  // namespace bevplan::detail
