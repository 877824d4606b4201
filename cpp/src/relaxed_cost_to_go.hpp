#pragma once
// The heuristic of heading_astar (the `paper` profile): the relaxed problem's cost-to-go, found
// by a resumable backward search, and the means to start that search on a helper thread.
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>

#include "moves.hpp"
#include "search.hpp"
#include "search_common.hpp"

namespace bevplan::detail {

/// How far the helper thread's relaxed search has got, in rounds of RelaxedCostToGo::kRound
/// pops: the forward search waits on it only at the ends of its own rounds.
class Rounds {
 public:
  void complete() {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++completed_;
    changed_.notify_one();
  }
  /// The search is done (its goal cell closed, or it cannot go on) in the current round.
  void finish() {
    const std::lock_guard<std::mutex> lock(mutex_);
    finished_ = completed_;
    changed_.notify_one();
  }
  /// Waits until round `round` is over; true when the search finished by then.
  bool finished_by(int round) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return finished_ >= 0 || completed_ > round; });
    return finished_ >= 0 && finished_ <= round;
  }
  /// Waits until the search is done, however many rounds it takes.
  void wait_until_finished() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return finished_ >= 0; });
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  int completed_ = 0;
  int finished_ = -1;
};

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
/// (HeadingNode::relaxed_g), so both searches fault in the pages of one table.
class RelaxedCostToGo {
 public:
  RelaxedCostToGo(const GridView& grid, const SafetyField& field, const GoalTest& at_goal,
                  Cell goal, double goal_tolerance, Cell start, HeadingWorkspace& ws,
                  const SearchLimits& limits);

  /// Cost-to-go of `cell` (row-major index); +inf when the goal cannot be reached from it.
  double operator()(std::uint32_t cell) {
    const HeadingNode& node = ws_.touch_relaxed(cell);
    while (!node.relaxed_closed) {
      if (open_.empty()) return std::numeric_limits<double>::infinity();
      if (out_of_time_) return 0.0;  // a lower bound; the forward search stops at its next pop
      expand_next();
    }
    return static_cast<double>(node.relaxed_g) * quantum_;
  }

  bool out_of_time() const { return out_of_time_; }

  /// Runs the search until `cell` is closed (or it runs dry, out of time or is told to stop),
  /// telling `rounds` after every kRound pops: the helper thread's work while the forward
  /// search begins without it. How far it gets each round depends on nothing but the map and
  /// the query, so the round it finishes in is the same on every run.
  void close_through(std::uint32_t cell, Rounds& rounds, const std::atomic<bool>& stop);
  static constexpr std::int64_t kRound = 8192;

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
    HeadingNode& here = ws_[b];
    if (here.relaxed_closed) return;
    here.relaxed_closed = true;
    std::uint32_t next;
    const auto cols_u = static_cast<std::uint32_t>(grid_.cols());
    if (open_.peek(next) && next > cols_u && next + cols_u + 1 < cells_) {
      // The next cell's neighbours (a record a line: the first of each row of three) and its
      // distance: scattered over the map, so asked for one expansion ahead. One line a row
      // covers the three records of that row.
      for (int dr = -1; dr <= 1; ++dr) __builtin_prefetch(&ws_[next + dr * grid_.cols() - 1]);
      __builtin_prefetch(dist_ + next);
    }
    if ((++expanded_ & 1023) == 0 && limits_.expired()) {
      // Out of time: stop refining. The forward search sees the deadline too and stops.
      out_of_time_ = true;
    }
    const int cols = grid_.cols();
    const int row = static_cast<int>(b / cols), col = static_cast<int>(b % cols);
    const std::uint64_t enter_b = quanta(field_.potential_of(dist_[b]));
    const std::uint64_t g = here.relaxed_g;
    // The forward moves a -> b are the moves b -> a reversed: same length, same corners.
    const auto relax = [&](int back) __attribute__((always_inline)) {
      const int arow = row + moves::kRow[back], acol = col + moves::kCol[back];
      const auto a = static_cast<std::uint32_t>(arow * cols + acol);
      HeadingNode& there = ws_.touch_relaxed(a);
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
  HeadingWorkspace& ws_;  // shared with the forward search, which begins the query
  OpenList open_;
  const SearchLimits& limits_;
  std::int64_t expanded_ = 0;
  bool out_of_time_ = false;
};

/// The relaxed search on a helper thread, from construction until the forward search needs it
/// (or returns): the destructor stops it and joins. An exception on the helper thread is kept
/// and thrown by join().
class BackgroundCostToGo {
 public:
  BackgroundCostToGo(RelaxedCostToGo& search, std::uint32_t start_cell)
      : thread_([this, &search, start_cell] {
          try {
            search.close_through(start_cell, rounds_, stop_);
          } catch (...) {
            error_ = std::current_exception();
            rounds_.finish();
          }
        }) {}
  ~BackgroundCostToGo() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  Rounds& rounds() { return rounds_; }
  void join() {
    thread_.join();
    if (error_) std::rethrow_exception(error_);
  }

 private:
  Rounds rounds_;
  std::atomic<bool> stop_{false};
  std::exception_ptr error_;
  std::thread thread_;  // last: it starts once the members above exist
};

}  // namespace bevplan::detail
