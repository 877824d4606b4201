#pragma once
// Per row of a grid, the nearest obstacle column at or after and at or before every cell, so that
// the footprint's exact tests and the point clearances find a row's nearest obstacle in one look.
#include <cstddef>
#include <cstdint>
#include <memory>

#include "bevplan/grid_view.hpp"

namespace bevplan {

class RowObstacles {
 public:
  /// 8 bytes a cell, built in one pass over the grid.
  explicit RowObstacles(const GridView& grid);

  int rows() const noexcept { return rows_; }
  int cols() const noexcept { return cols_; }
  /// The first obstacle column >= `col` in `row`, or cols() when there is none. Inside the map.
  int next(int row, int col) const noexcept { return next_[index(row, col)]; }
  /// The last obstacle column <= `col` in `row`, or -1 when there is none. Inside the map.
  int previous(int row, int col) const noexcept { return previous_[index(row, col)]; }
  /// The exact distance (cells) from the centre of cell (row, col), inside the map, to the
  /// nearest obstacle cell centre: what OpenCV's EDT gives, cells outside the map being free.
  /// +inf on a map without obstacles. A distance of `cap` or more may come back as any value
  /// >= cap (the rows beyond it are not read).
  double distance(int row, int col, double cap) const noexcept;

 private:
  std::size_t index(int row, int col) const noexcept {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(cols_) +
           static_cast<std::size_t>(col);
  }
  int rows_ = 0, cols_ = 0;
  std::unique_ptr<std::int32_t[]> next_, previous_;
};

}  // namespace bevplan
