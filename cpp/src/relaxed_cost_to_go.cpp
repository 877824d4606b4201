#include "relaxed_cost_to_go.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace bevplan::detail {

RelaxedCostToGo::RelaxedCostToGo(const GridView& grid, const SafetyField& field,
                                 const GoalTest& at_goal, Cell goal, double goal_tolerance,
                                 Cell start, HeadingWorkspace& ws, const SearchLimits& limits)
    : grid_(grid),
      field_(field),
      dist_(field.distance().ptr<float>(0)),
      quantum_(grid.resolution() / 1024.0),
      per_quantum_((1.0 - 1e-12) / quantum_),
      cells_(static_cast<std::uint32_t>(grid.cell_count())),
      start_(start),
      ws_(ws),
      open_(ws.relaxed_open),
      limits_(limits) {
  const double r = grid.resolution();
  const std::uint64_t min_pot = quanta(field.min_free_potential());
  straight_ = quanta(r);
  diagonal_ = quanta(r * M_SQRT2);
  // The least any straight or diagonal move costs, potential included.
  least_straight_ = straight_ + min_pot;
  least_diagonal_ = diagonal_ + min_pot;
  // Every goal cell (more than one with a tolerance) starts the backward search at cost 0. A
  // tolerance wider than the map reaches no further than the map; on a large map this loop is
  // long enough to need the clock too.
  const double reach =
      std::ceil(std::min(goal_tolerance / r, static_cast<double>(grid.rows()) + grid.cols()));
  const int row_lo = std::max(0, goal.row - static_cast<int>(reach));
  const int row_hi = std::min(grid.rows() - 1, goal.row + static_cast<int>(reach));
  const int col_lo = std::max(0, goal.col - static_cast<int>(reach));
  const int col_hi = std::min(grid.cols() - 1, goal.col + static_cast<int>(reach));
  for (int row = row_lo; row <= row_hi && !out_of_time_; ++row) {
    if ((row & 63) == 0 && limits_.expired()) out_of_time_ = true;
    for (int col = col_lo; col <= col_hi; ++col) {
      if (grid.occupied(row, col) || !at_goal(row, col)) continue;
      const auto cell = static_cast<std::uint32_t>(row * grid.cols() + col);
      ws_.touch_relaxed(cell).relaxed_g = 0;
      open_.push_key(towards_start(row, col), cell);
    }
  }
}

void RelaxedCostToGo::close_through(std::uint32_t cell, Rounds& rounds,
                                    const std::atomic<bool>& stop) {
  const HeadingNode& node = ws_.touch_relaxed(cell);
  for (;;) {
    for (std::int64_t i = 0; i < kRound; ++i) {
      if (node.relaxed_closed || open_.empty() || out_of_time_ ||
          stop.load(std::memory_order_relaxed)) {
        rounds.finish();
        return;
      }
      expand_next();
    }
    rounds.complete();
  }
}

}  // namespace bevplan::detail
