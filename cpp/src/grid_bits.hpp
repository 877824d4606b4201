#pragma once
// The free cells of a grid as bits, by rows and by columns, so that jump point search can scan
// 64 cells of a line in a few word operations.
#include <cstdint>
#include <vector>

#include "bevplan/grid_view.hpp"

namespace bevplan {

/// One set of lines (the rows, or the columns) of a grid as bit strings: bit p of line l is set
/// when cell p along that line is free. Each line is padded with blocked bits on both sides, so
/// a window may start up to 64 cells before the line or run past its end.
class GridLines {
 public:
  GridLines() = default;
  GridLines(int count, int length);

  int count() const noexcept { return count_; }
  int length() const noexcept { return length_; }
  void set_free(int line, int pos) {
    const int q = pos + 64;
    words_[static_cast<std::size_t>(line) * stride_ + (q >> 6)] |= std::uint64_t{1} << (q & 63);
  }
  /// Bits for cells start .. start + 63 of `line` (bit i: cell start + i); cells off the line,
  /// and every cell of a line outside 0 .. count - 1, read as blocked. start >= -64.
  std::uint64_t window(int line, int start) const noexcept {
    if (line < 0 || line >= count_) return 0;
    const int q = start + 64;
    const std::uint64_t* w = words_.data() + static_cast<std::size_t>(line) * stride_ + (q >> 6);
    const int b = q & 63;
    return b == 0 ? w[0] : (w[0] >> b) | (w[1] << (64 - b));
  }

 private:
  int count_ = 0;
  int length_ = 0;
  std::size_t stride_ = 0;  // words per line: one blocked word before, two after
  std::vector<std::uint64_t> words_;
};

/// The free cells of a grid by rows (lines along columns) and by columns (lines along rows).
struct GridBits {
  GridLines rows;
  GridLines cols;
  GridBits() = default;
  explicit GridBits(const GridView& grid);
};

}  // namespace bevplan
