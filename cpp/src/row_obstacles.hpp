#pragma once
// Per row of a grid, the nearest obstacle column at or after and at or before every cell, so that
// the footprint's exact tests and the point clearances find a row's nearest obstacle in one look.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>

#include "bevplan/grid_view.hpp"

namespace bevplan {

/// A row's tables are filled the first time the row is read: the exact tests read the rows
/// round a path, and a map's untouched rows cost neither the pass nor the memory's first-touch
/// faults (8 bytes a cell, which on a large map is more than the pass). Safe to read from
/// several threads at once.
class RowObstacles {
 public:
  /// Keeps a view of `grid`, which must outlive the tables.
  explicit RowObstacles(const GridView& grid);

  int rows() const noexcept { return rows_; }
  int cols() const noexcept { return cols_; }
  /// The first obstacle column >= `col` in `row`, or cols() when there is none. Inside the map.
  int next(int row, int col) const noexcept { return filled(row)[col]; }
  /// The last obstacle column <= `col` in `row`, or -1 when there is none. Inside the map.
  int previous(int row, int col) const noexcept { return filled(row)[index(rows_, 0) + col]; }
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
  /// The row's "next" entries, filled first if need be; its "previous" entries lie a table on.
  const std::int32_t* filled(int row) const noexcept {
    if (!ready_[row].load(std::memory_order_acquire)) fill(row);
    return &tables_[index(row, 0)];
  }
  void fill(int row) const noexcept;

  GridView grid_;
  int rows_ = 0, cols_ = 0;
  // "next" for every cell, then "previous"; not zeroed, every entry of a row is written when it
  // is filled.
  std::unique_ptr<std::int32_t[]> tables_;
  std::unique_ptr<std::atomic<bool>[]> ready_;
  mutable std::mutex filling_;
};

}  // namespace bevplan
