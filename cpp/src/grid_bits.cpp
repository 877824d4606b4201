#include "grid_bits.hpp"

namespace bevplan {

GridLines::GridLines(int count, int length)
    : count_(count),
      length_(length),
      stride_(static_cast<std::size_t>((length + 63) / 64 + 3)),
      words_(static_cast<std::size_t>(count) * stride_, 0) {}

GridBits::GridBits(const GridView& grid)
    : rows(grid.rows(), grid.cols()), cols(grid.cols(), grid.rows()) {
  for (int r = 0; r < grid.rows(); ++r) {
    const std::uint8_t* line = grid.data() + static_cast<std::ptrdiff_t>(r) * grid.row_stride();
    for (int c = 0; c < grid.cols(); ++c)
      if (line[c] == 0) {
        rows.set_free(r, c);
        cols.set_free(c, r);
      }
  }
}

}  // namespace bevplan
