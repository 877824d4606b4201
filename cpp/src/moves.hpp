#pragma once
// The eight grid moves, indexed as the paper's headings: 0..7 = E, SE, S, SW, W, NW, N, NE.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "bevplan/grid_view.hpp"

namespace bevplan::moves {

constexpr int kCount = 8;
constexpr std::array<int, kCount> kRow = {0, 1, 1, 1, 0, -1, -1, -1};
constexpr std::array<int, kCount> kCol = {1, 1, 0, -1, -1, -1, 0, 1};

inline bool is_diagonal(int dir) { return (dir & 1) != 0; }

/// Length of a move in cells (1 or sqrt 2).
inline double length_cells(int dir) { return is_diagonal(dir) ? M_SQRT2 : 1.0; }

/// Circular distance between two heading indices, 0..4.
inline int heading_delta(int a, int b) {
  const int d = std::abs(a - b);
  return d < kCount - d ? d : kCount - d;
}

/// True when the move from (row, col) along `dir` lands on a free cell inside the map without
/// cutting a corner: a diagonal move needs both orthogonally adjacent cells free.
inline bool can_move(const GridView& grid, int row, int col, int dir) {
  const int nr = row + kRow[dir];
  const int nc = col + kCol[dir];
  if (!grid.contains(nr, nc) || grid.occupied(nr, nc)) return false;
  if (is_diagonal(dir)) return !grid.occupied(nr, col) && !grid.occupied(row, nc);
  return true;
}

/// Bit d set when the move along d is allowed from (row, col) (the rule of can_move), for all
/// eight moves at once: each neighbour is read once, without bounds checks inside the map.
inline unsigned free_moves(const GridView& grid, int row, int col) {
  bool open[kCount];
  if (row > 0 && col > 0 && row + 1 < grid.rows() && col + 1 < grid.cols()) {
    const std::ptrdiff_t stride = grid.row_stride();
    const std::uint8_t* here = grid.data() + row * stride + col;
    for (int d = 0; d < kCount; ++d) open[d] = here[kRow[d] * stride + kCol[d]] == 0;
  } else {
    for (int d = 0; d < kCount; ++d) {
      const int nr = row + kRow[d], nc = col + kCol[d];
      open[d] = grid.contains(nr, nc) && !grid.occupied(nr, nc);
    }
  }
  unsigned mask = 0;
  for (int d = 0; d < kCount; d += 2) mask |= open[d] ? 1u << d : 0u;  // straight moves
  for (int d = 1; d < kCount; d += 2)  // diagonals need both orthogonal neighbours free
    mask |= (open[d] && open[d - 1] && open[(d + 1) % kCount]) ? 1u << d : 0u;
  return mask;
}

/// Octile distance in cells: the shortest 8-connected path length on an empty grid.
inline double octile(int dr, int dc) {
  dr = std::abs(dr);
  dc = std::abs(dc);
  const int lo = dr < dc ? dr : dc;
  const int hi = dr < dc ? dc : dr;
  return (hi - lo) + M_SQRT2 * lo;
}

}  // namespace bevplan::moves
