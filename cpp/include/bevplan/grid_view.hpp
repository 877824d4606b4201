#pragma once
// A read-only view over the caller's occupancy buffer: nothing is copied to plan.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace bevplan {

/// A grid cell: row (down the image) and column.
struct Cell {
  int row = 0;
  int col = 0;
  friend bool operator==(const Cell& a, const Cell& b) { return a.row == b.row && a.col == b.col; }
  friend bool operator!=(const Cell& a, const Cell& b) { return !(a == b); }
};

/// Largest map a planner accepts, in cells (8192 x 8192): the paper search reserves a 64-byte
/// record of 8 states per cell (faulted in only where it searches), and a refusal up front is
/// clearer than a failed allocation half-way through a plan.
constexpr std::int64_t kMaxCells = std::int64_t{1} << 26;
/// Metres per cell a grid may have: from a tenth of a millimetre to a kilometre (beyond, the
/// sizes derived from the resolution, such as heuristic blocks and sample counts, lose meaning).
constexpr double kMinResolution = 1e-4;
constexpr double kMaxResolution = 1e3;

/// Occupancy grid borrowed from the caller: `data[row * row_stride + col]` is nonzero for an
/// obstacle. A Planner copies what it needs at construction; other users (the safety field, the
/// footprint checker) read the buffer while they live.
class GridView {
 public:
  GridView() = default;
  /// `size` is the buffer's length in bytes; `row_stride` < 0 means `cols`. Throws InvalidMap,
  /// before reading anything, for a null buffer, an empty or oversized grid, a row stride shorter
  /// than a row (or overflowing), a buffer shorter than the grid it should hold, or a resolution
  /// that is not a positive finite number.
  GridView(const std::uint8_t* data, std::size_t size, std::int64_t rows, std::int64_t cols,
           double resolution, std::int64_t row_stride = -1);
  /// A contiguous grid in a vector.
  GridView(const std::vector<std::uint8_t>& cells, std::int64_t rows, std::int64_t cols,
           double resolution)
      : GridView(cells.data(), cells.size(), rows, cols, resolution) {}

  int rows() const noexcept { return rows_; }
  int cols() const noexcept { return cols_; }
  double resolution() const noexcept { return resolution_; }
  std::ptrdiff_t row_stride() const noexcept { return row_stride_; }
  const std::uint8_t* data() const noexcept { return data_; }
  std::int64_t cell_count() const noexcept { return std::int64_t{rows_} * cols_; }

  bool contains(int row, int col) const noexcept {
    return row >= 0 && col >= 0 && row < rows_ && col < cols_;
  }
  bool contains(const Cell& c) const noexcept { return contains(c.row, c.col); }
  /// True for an obstacle cell; the cell must be inside the map.
  bool occupied(int row, int col) const noexcept {
    return data_[static_cast<std::ptrdiff_t>(row) * row_stride_ + col] != 0;
  }
  bool occupied(const Cell& c) const noexcept { return occupied(c.row, c.col); }

 private:
  const std::uint8_t* data_ = nullptr;
  int rows_ = 0;
  int cols_ = 0;
  double resolution_ = 0.0;
  std::ptrdiff_t row_stride_ = 0;
};

}  // namespace bevplan
