#include "bevplan/grid_view.hpp"

#include <cmath>
#include <string>

#include "bevplan/errors.hpp"

namespace bevplan {

GridView::GridView(const std::uint8_t* data, std::size_t size, std::int64_t rows, std::int64_t cols,
                   double resolution, std::int64_t row_stride) {
  const auto cells = [](std::int64_t r, std::int64_t c) {
    return std::to_string(r) + " x " + std::to_string(c) + " cells";
  };
  if (rows <= 0 || cols <= 0)
    throw InvalidMap("grid is empty: " + cells(rows, cols) +
                     "; a map needs at least one row and one column");
  if (rows > kMaxCells || cols > kMaxCells || rows * cols > kMaxCells)
    throw InvalidMap("grid of " + cells(rows, cols) + " exceeds the limit of " +
                     std::to_string(kMaxCells) + " cells");
  if (data == nullptr) throw InvalidMap("grid buffer is null");
  const std::int64_t stride = row_stride < 0 ? cols : row_stride;
  if (stride < cols)
    throw InvalidMap("row stride " + std::to_string(stride) + " is shorter than a row of " +
                     std::to_string(cols) + " cells");
  // The last cell is at (rows - 1) * stride + cols - 1; both factors are bounded, so compute in
  // unsigned 64 bits after checking the stride against the buffer.
  if (static_cast<std::uint64_t>(stride) > size ||
      static_cast<std::uint64_t>(rows - 1) * static_cast<std::uint64_t>(stride) +
              static_cast<std::uint64_t>(cols) >
          size)
    throw InvalidMap("a buffer of " + std::to_string(size) + " bytes is too short for " +
                     cells(rows, cols) + " with a row stride of " + std::to_string(stride));
  if (!(resolution >= kMinResolution && resolution <= kMaxResolution))
    throw InvalidMap("resolution must be in [" + shown(kMinResolution) + ", " +
                     shown(kMaxResolution) + "] metres per cell, got " + shown(resolution));
  data_ = data;
  rows_ = static_cast<int>(rows);
  cols_ = static_cast<int>(cols);
  resolution_ = resolution;
  row_stride_ = static_cast<std::ptrdiff_t>(stride);
}

}  // namespace bevplan
