#include "bevplan/grid_view.hpp"

#include <cmath>
#include <string>

#include "bevplan/errors.hpp"

namespace bevplan {

GridView::GridView(const std::uint8_t* data, int rows, int cols, double resolution,
                   std::ptrdiff_t row_stride)
    : data_(data), rows_(rows), cols_(cols), resolution_(resolution),
      row_stride_(row_stride < 0 ? cols : row_stride) {
  if (rows <= 0 || cols <= 0)
    throw InvalidMap("grid is empty: " + std::to_string(rows) + " x " + std::to_string(cols) +
                     " cells; a map needs at least one row and one column");
  if (data == nullptr) throw InvalidMap("grid buffer is null");
  if (std::int64_t{rows} * cols > kMaxCells)
    throw InvalidMap("grid of " + std::to_string(rows) + " x " + std::to_string(cols) +
                     " cells exceeds the limit of " + std::to_string(kMaxCells) + " cells");
  if (row_stride_ < cols)
    throw InvalidMap("row stride " + std::to_string(row_stride_) +
                     " is shorter than a row of " + std::to_string(cols) + " cells");
  if (!std::isfinite(resolution) || resolution <= 0.0)
    throw InvalidMap("resolution must be a positive finite number of metres per cell, got " +
                     std::to_string(resolution));
}

}  // namespace bevplan
