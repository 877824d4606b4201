#include "row_obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "huge_pages.hpp"

namespace bevplan {

RowObstacles::RowObstacles(const GridView& grid)
    : rows_(grid.rows()),
      cols_(grid.cols()),
      // Not zeroed first: every entry is written below, and zeroing would double the writes.
      next_(new std::int32_t[index(rows_, 0)]),
      previous_(new std::int32_t[index(rows_, 0)]) {
  const std::size_t bytes = index(rows_, 0) * sizeof(std::int32_t);
  detail::advise_huge_pages(next_.get(), bytes);
  detail::advise_huge_pages(previous_.get(), bytes);
  for (int row = 0; row < rows_; ++row) {
    const std::uint8_t* cells = grid.data() + static_cast<std::ptrdiff_t>(row) * grid.row_stride();
    std::int32_t* next = &next_[index(row, 0)];
    std::int32_t* previous = &previous_[index(row, 0)];
    std::int32_t last = -1;
    for (int col = 0; col < cols_; ++col) previous[col] = last = cells[col] != 0 ? col : last;
    last = cols_;
    for (int col = cols_ - 1; col >= 0; --col) next[col] = last = cells[col] != 0 ? col : last;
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
