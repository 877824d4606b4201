#pragma once
// Small crafted maps for the C++ tests, drawn as text: '#' is an obstacle, anything else free.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "bevplan/grid_view.hpp"
#include "moves.hpp"
#include "search.hpp"

namespace bevplan::test {

struct TextMap {
  std::vector<std::uint8_t> cells;
  int rows = 0;
  int cols = 0;
  explicit TextMap(const std::vector<std::string>& lines)
      : rows(static_cast<int>(lines.size())), cols(static_cast<int>(lines.at(0).size())) {
    for (const auto& line : lines)
      for (char ch : line) cells.push_back(ch == '#' ? 1 : 0);
  }
  GridView view(double resolution = 0.1) const { return GridView(cells, rows, cols, resolution); }
};

/// Every cell free, every step one of the 8 moves, and no diagonal step cutting a corner.
inline ::testing::AssertionResult valid_grid_path(const GridView& grid,
                                                  const std::vector<Cell>& path) {
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Cell& c = path[i];
    if (!grid.contains(c) || grid.occupied(c))
      return ::testing::AssertionFailure()
             << "cell " << i << " (" << c.row << "," << c.col << ") not free";
    if (i == 0) continue;
    const Cell& p = path[i - 1];
    int dir = -1;
    for (int d = 0; d < moves::kCount; ++d)
      if (p.row + moves::kRow[d] == c.row && p.col + moves::kCol[d] == c.col) dir = d;
    if (dir < 0) return ::testing::AssertionFailure() << "step " << i << " is not a grid move";
    if (!moves::can_move(grid, p.row, p.col, dir))
      return ::testing::AssertionFailure() << "step " << i << " cuts a corner";
  }
  return ::testing::AssertionSuccess();
}

/// Heading index of the step from a to b.
inline int step_dir(const Cell& a, const Cell& b) {
  for (int d = 0; d < moves::kCount; ++d)
    if (a.row + moves::kRow[d] == b.row && a.col + moves::kCol[d] == b.col) return d;
  return -1;
}

}  // namespace bevplan::test
