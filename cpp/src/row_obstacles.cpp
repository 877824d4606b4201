#include "row_obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bevplan {

RowObstacles::RowObstacles(const GridView& grid)
    : rows_(grid.rows()), cols_(grid.cols()), next_(index(rows_, 0)), previous_(next_.size()) {
  for (int row = 0; row < rows_; ++row) {
    std::int32_t* next = &next_[index(row, 0)];
    std::int32_t* previous = &previous_[index(row, 0)];
    std::int32_t last = -1;
    for (int col = 0; col < cols_; ++col)
      previous[col] = last = grid.occupied(row, col) ? col : last;
    last = cols_;
    for (int col = cols_ - 1; col >= 0; --col)
      next[col] = last = grid.occupied(row, col) ? col : last;
  }
}

double RowObstacles::distance(int row, int col, double cap) const noexcept {
  double best = cap * cap;
  const auto look = [&](int r, double dy) {
    const int after = next(r, col), before = previous(r, col);
    if (after < cols_) best = std::min(best, (after - col) * (after - col) + dy * dy);
    if (before >= 0) best = std::min(best, (col - before) * (col - before) + dy * dy);
  };
  // Rows farther than the best distance so far cannot hold a nearer obstacle.
  for (int dy = 0; static_cast<double>(dy) * dy < best; ++dy) {
    const bool above = row - dy >= 0, below = row + dy < rows_;
    if (!above && !below) break;
    if (above) look(row - dy, dy);
    if (below && dy > 0) look(row + dy, dy);
  }
  return std::sqrt(best);
}

}  // namespace bevplan
