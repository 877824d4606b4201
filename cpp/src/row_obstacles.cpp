#include "row_obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bevplan {

RowObstacles::RowObstacles(const GridView& grid)
    : grid_(grid),
      rows_(grid.rows()),
      cols_(grid.cols()),
      tables_(new std::int32_t[2 * index(rows_, 0)]),
      ready_(new std::atomic<bool>[static_cast<std::size_t>(rows_)]()) {}

void RowObstacles::fill(int row) const noexcept {
  const std::lock_guard<std::mutex> lock(filling_);
  if (ready_[row].load(std::memory_order_relaxed)) return;  // another thread filled it
  const std::uint8_t* cells = grid_.data() + static_cast<std::ptrdiff_t>(row) * grid_.row_stride();
  // The entries are written once, here, before the flag: readers see them through it.
  std::int32_t* next = &tables_[index(row, 0)];
  std::int32_t* previous = next + index(rows_, 0);
  std::int32_t last = -1;
  for (int col = 0; col < cols_; ++col) previous[col] = last = cells[col] != 0 ? col : last;
  last = cols_;
  for (int col = cols_ - 1; col >= 0; --col) next[col] = last = cells[col] != 0 ? col : last;
  ready_[row].store(true, std::memory_order_release);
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
